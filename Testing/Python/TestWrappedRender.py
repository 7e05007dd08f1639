"""A VTK regression image test of the Python-wrapped classes (no ParaView proxies): a cigar with a
painted stiff band, bent from its tips (both pinned, one turned), rendered with plain VTK and
compared with Testing/Data/Baseline/TestWrappedRender.png (vtkmodules.test.Testing). Also checks
measured properties of the deformation. Arguments: baseline image, directory for the test image."""
import sys

import numpy as np

from materialdeformation import vtkMaterialDeform, vtkPaintStiffness
from vtkmodules.test import Testing
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkSelectionNode
from vtkmodules.vtkCommonCore import vtkLookupTable
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersGeneral import vtkTransformPolyDataFilter
from vtkmodules.vtkFiltersSources import vtkSelectionSource, vtkSphereSource
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer, vtkRenderWindow
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the render window's implementation)

baseline, temp_dir = sys.argv[1], sys.argv[2]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def cell_selection(*ids):
    source = vtkSelectionSource()
    source.SetContentType(vtkSelectionNode.INDICES)
    source.SetFieldType(vtkSelectionNode.CELL)
    for i in ids:
        source.AddID(-1, i)
    return source


# A cigar (sphere stretched 4x along x), anchored and pinned at both tips, the right tip turned
# 90 degrees about y: the body bends, least in the painted stiff band around the middle.
sphere = vtkSphereSource()
sphere.SetThetaResolution(64)
sphere.SetPhiResolution(32)
stretch = vtkTransform()
stretch.Scale(4, 1, 1)
cigar = vtkTransformPolyDataFilter()
cigar.SetInputConnection(sphere.GetOutputPort())
cigar.SetTransform(stretch)
cigar.Update()
rest = cigar.GetOutput()
X0 = vtk_to_numpy(rest.GetPoints().GetData()).astype(float)
tri = vtk_to_numpy(rest.GetPolys().GetConnectivityArray()).reshape(-1, 3)
cx = X0[tri].mean(axis=1)[:, 0]
left, right = int(np.argmin(cx)), int(np.argmax(cx))
middle = int(np.argmin(np.abs(cx)))

paint = vtkPaintStiffness()
paint.SetInputConnection(cigar.GetOutputPort())
paint_selection = cell_selection(middle)
paint.SetInputConnection(1, paint_selection.GetOutputPort())
paint.SetValue(50.0)
paint.SetFalloff(0.8)
deform = vtkMaterialDeform()
deform.SetInputConnection(paint.GetOutputPort())
deform_selection = cell_selection(left, right)  # kept: a port does not keep its source alive
deform.SetInputConnection(1, deform_selection.GetOutputPort())
# Anchors are numbered by their smallest cell id.
a_left, a_right = (0, 1) if left < right else (1, 0)
deform.SetAnchorRotation(a_right, 0, 1, 0, 90)
deform.AddPinnedAnchor(a_left)
deform.AddPinnedAnchor(a_right)
deform.SetInputArrayToProcess(0, 0, 0, 1, "Stiffness")
deform.SetInputArrayToProcess(1, 0, 0, 1, "Stiffness")
deform.Update()

# Measured: both tips are pinned: the left one stays exactly in place, the right one is exactly
# turned 90 degrees about y around its centroid; the output is finite; stiffness 1 to 50.
out = deform.GetOutput()
X = vtk_to_numpy(out.GetPoints().GetData()).astype(float)
anchor = vtk_to_numpy(out.GetCellData().GetArray("AnchorId"))
check(anchor[left] == a_left and anchor[right] == a_right, "tip anchors numbered by smallest cell id")
check(np.abs(X[tri[left]] - X0[tri[left]]).max() < 1e-9, "pinned left tip in place")


c = X0[tri[right]].mean(axis=0)
R = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # 90 degrees about y
check(np.abs(X[tri[right]] - (c + (X0[tri[right]] - c) @ R.T)).max() < 1e-9, "pinned right tip turned 90 degrees about y")
check(np.isfinite(X).all() and np.abs(X - X0).max() > 0.5, f"finite output, bent (largest displacement {np.abs(X - X0).max():.2f})")
stiff = vtk_to_numpy(out.GetCellData().GetArray("Stiffness"))
check(abs(stiff.max() - 50.0) < 1e-12 and abs(stiff.min() - 1.0) < 1e-12, "painted stiffness from 1 to 50")

lut = vtkLookupTable()
lut.SetHueRange(0.667, 0.0)  # blue: soft, red: stiff
lut.Build()
mapper = vtkPolyDataMapper()
mapper.SetInputConnection(deform.GetOutputPort())
mapper.SetScalarModeToUseCellFieldData()
mapper.SelectColorArray("Stiffness")
mapper.SetScalarRange(1.0, 50.0)
mapper.SetLookupTable(lut)
actor = vtkActor()
actor.SetMapper(mapper)
renderer = vtkRenderer()
renderer.AddActor(actor)
renderer.SetBackground(0.32, 0.34, 0.43)
window = vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetSize(500, 300)
window.AddRenderer(renderer)
renderer.ResetCamera()
renderer.GetActiveCamera().Elevation(-90)  # look along y: the bend is in the xz plane
renderer.GetActiveCamera().OrthogonalizeViewUp()
renderer.ResetCamera()
window.Render()

Testing.VTK_TEMP_DIR = temp_dir
try:
    Testing.compareImage(window, baseline)  # raises RuntimeError: missing baseline or too different
    check(True, "image matches " + baseline)
except RuntimeError as error:
    check(False, f"image test: {error}")

if failures:
    print("WRAPPED-RENDER-FAILED:", failures)
    sys.exit(1)
print("WRAPPED-RENDER-OK")
