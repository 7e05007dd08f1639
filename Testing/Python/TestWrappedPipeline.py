"""The Python-wrapped VTK classes (package `materialdeformation`) in a plain VTK pipeline give the
same points as the proxies (paraview.simple, plugin loaded from argv[1]) to 1e-12 relative, and
the wrapped module uses the plugin's own filters library (one copy in the process)."""
import os
import sys

import numpy as np

from materialdeformation import vtkAnisotropicDeform, vtkLearnStiffness, vtkMaterialDeform, vtkPaintStiffness
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkSelectionNode
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkFiltersSources import vtkSelectionSource, vtkSphereSource

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


for cls in (vtkMaterialDeform, vtkAnisotropicDeform, vtkLearnStiffness, vtkPaintStiffness):
    check(isinstance(cls(), vtkAlgorithm) and cls().GetClassName() == cls.__name__, f"{cls.__name__} is a vtkAlgorithm")


def cell_selection(*ids):
    source = vtkSelectionSource()
    source.SetContentType(vtkSelectionNode.INDICES)
    source.SetFieldType(vtkSelectionNode.CELL)
    for i in ids:
        source.AddID(-1, i)
    return source


# --- plain VTK: paint a stiff spot, then deform from two anchors (the README's pvpython example)
sphere = vtkSphereSource()
sphere.SetThetaResolution(64)
sphere.SetPhiResolution(64)
sphere.Update()
mesh = sphere.GetOutput()

paint = vtkPaintStiffness()
paint.SetInputData(mesh)
paint_selection = cell_selection(2000)
paint.SetInputConnection(1, paint_selection.GetOutputPort())
paint.SetValue(20.0)
paint.SetFalloff(0.3)

deform = vtkMaterialDeform()
deform.SetInputConnection(paint.GetOutputPort())
deform_selection = cell_selection(17, 4242)  # kept: a port does not keep its source alive
deform.SetInputConnection(1, deform_selection.GetOutputPort())
deform.SetAnchorRotation(0, 0, 0, 1, 90)
deform.SetAnchorRotation(1, 1, 0, 0, -45)
deform.SetAnchorScale(0, 1.0)
deform.SetAnchorScale(1, 2.0)
deform.SetAnchorTranslation(1, 0, 0.5, 0)
deform.AddPinnedAnchor(0)
deform.SetInputArrayToProcess(0, 0, 0, 1, "Stiffness")  # shear: cell array
deform.SetInputArrayToProcess(1, 0, 0, 1, "Stiffness")  # bending: cell array
deform.Update()
out = deform.GetOutput()
X_vtk = vtk_to_numpy(out.GetPoints().GetData()).astype(float)
X0 = vtk_to_numpy(mesh.GetPoints().GetData()).astype(float)
check(out.GetNumberOfPoints() == mesh.GetNumberOfPoints() and out.GetNumberOfCells() == mesh.GetNumberOfCells(),
      "VTK pipeline: same point and cell counts as the sphere")
check(np.isfinite(X_vtk).all() and np.abs(X_vtk - X0).max() > 0.1, "VTK pipeline: finite points, the mesh moved")
anchor = vtk_to_numpy(out.GetCellData().GetArray("AnchorId"))
check(anchor[17] == 0 and anchor[4242] == 1 and (anchor >= 0).sum() == 2, "VTK pipeline: cells 17, 4242 are anchors 0, 1")

# --- the same through the proxies
from paraview.simple import *  # noqa: E402,F401,F403
import paraview.simple as simple  # noqa: E402

LoadPlugin(sys.argv[1], remote=False)
pmesh = Sphere(ThetaResolution=64, PhiResolution=64)
material = simple.PaintStiffness(Input=pmesh, Selection=IDSelectionSource(IDs=[0, 2000], FieldType='CELL'),
                                 Value=20.0, Falloff=0.3)
d = simple.MaterialDeform(Input=material, Selection=IDSelectionSource(IDs=[0, 17, 0, 4242], FieldType='CELL'))
d.AnchorRotations = [0, 0, 1, 90, 1, 0, 0, -45]
d.AnchorScales = [1.0, 2.0]
d.AnchorTranslations = [0, 0, 0, 0, 0.5, 0]
d.PinnedAnchors = [0]
d.ShearStiffness = ['CELLS', 'Stiffness']
d.BendingStiffness = ['CELLS', 'Stiffness']
X_proxy = vtk_to_numpy(servermanager.Fetch(d).GetPoints().GetData()).astype(float)
check(X_proxy.shape == X_vtk.shape, "proxy: same number of points")
diff = np.abs(X_vtk - X_proxy).max() / np.abs(X_proxy).max()
print(f"max |X_vtk - X_proxy| / max |X_proxy| = {diff:.3e}")
check(diff <= 1e-12, "wrapped classes and proxies agree to 1e-12 relative")

# --- one filters library in the process, the plugin's (the extension's RPATH finds it there)
with open("/proc/self/maps") as f:
    libs = {line.split()[-1] for line in f if "libvtkMaterialDeformFilters" in line}
plugin_dir = os.path.dirname(os.path.realpath(sys.argv[1]))
print("filters library:", sorted(libs))
check(len(libs) == 1 and os.path.dirname(os.path.realpath(libs.pop())) == plugin_dir,
      "the wrapped module and the plugin share the filters library of the plugin's directory")

if failures:
    print("WRAPPED-PIPELINE-FAILED:", failures)
    sys.exit(1)
print("WRAPPED-PIPELINE-OK")
