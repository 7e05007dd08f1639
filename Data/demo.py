"""Demo: a tapering tentacle curled from its tip, uniform material vs stiffness that follows
the girth (the paper's Fig. 1). Usage:

    pvpython --force-offscreen-rendering Data/demo.py <MaterialDeformation.so> <output dir>

Writes <dir>/tentacle_rest.vtp, tentacle_uniform.vtp, tentacle_material.vtp (binary XML)
and <dir>/demo.png (uniform on the left, material-aware on the right).
"""
import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.numpy_interface import dataset_adapter as dsa

plugin, outdir = sys.argv[1], sys.argv[2]
os.makedirs(outdir, exist_ok=True)
# Absolute: ParaView 5.13 (Debian 13) does not load a plugin given by a relative path; 5.11 does.
LoadPlugin(os.path.abspath(plugin), remote=False, ns=globals())

# ---- a capped tube along +x whose radius tapers from 1 at the base to 0.12 at the tip
tentacle = ProgrammableSource(OutputDataSetType='vtkPolyData')
tentacle.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
length, around, along = 12.0, 24, 120
x = np.linspace(0, length, along + 1)
radius = 1.0 - 0.88 * x / length
t = 2 * np.pi * np.arange(around) / around
P = np.stack([np.repeat(x, around), np.outer(radius, np.cos(t)).ravel(), np.outer(radius, np.sin(t)).ravel()], 1)
P = np.vstack([P, [[0, 0, 0], [length, 0, 0]]])
ring = lambda i, j: i * around + j % around
tris = []
for i in range(along):
    for j in range(around):
        tris += [[ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)], [ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)]]
base, tip = len(P) - 2, len(P) - 1
for j in range(around):
    tris += [[base, ring(0, j + 1), ring(0, j)], [tip, ring(along, j), ring(along, j + 1)]]
tris = np.array(tris)
out = self.GetPolyDataOutput()
pts = vtkPoints(); pts.SetData(numpy_to_vtk(P, deep=1)); out.SetPoints(pts)
cells = vtkCellArray()
cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(tris) + 1, 3), deep=1),
              numpy_to_vtkIdTypeArray(tris.ravel().astype(np.int64), deep=1))
out.SetPolys(cells)
girth = np.concatenate([np.repeat(radius, around), [radius[0], radius[-1]]])
o = dsa.WrapDataObject(out)
o.PointData.append(girth, 'Girth')
# Bending and shear stiffness grow with the cross-section's bending rigidity (~ r^3).
o.PointData.append((girth / girth.max()) ** 3 + 1e-3, 'Stiffness')
"""
tentacle.UpdatePipeline()
rest = dsa.WrapDataObject(sm.Fetch(tentacle))
X = np.array(rest.Points)
cells = dsa.WrapDataObject(sm.Fetch(tentacle)).VTKObject.GetPolys()
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
tri = vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 3)
centroid_x = X[tri][:, :, 0].mean(axis=1)
base_ids = np.flatnonzero(centroid_x < 0.15)   # base cap and first ring: anchor 0 (smallest ids)
tip_ids = np.flatnonzero(centroid_x > 11.85)   # tip ring and cap: anchor 1
ids = []
for c in np.concatenate([base_ids, tip_ids]):
    ids += [0, int(c)]
selection = IDSelectionSource(IDs=ids, FieldType='CELL')


def deform(material):
    d = MaterialDeform(Input=tentacle, Selection=selection)
    d.PinnedAnchors = [0]
    d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 330]   # curl the tip by 330 degrees about z
    if material:
        d.BendingStiffness = ['POINTS', 'Stiffness']
        d.ShearStiffness = ['POINTS', 'Stiffness']
    d.UpdatePipeline()
    return d


uniform, material = deform(False), deform(True)
SaveData(os.path.join(outdir, 'tentacle_rest.vtp'), proxy=tentacle, DataMode='Binary')
SaveData(os.path.join(outdir, 'tentacle_uniform.vtp'), proxy=uniform, DataMode='Binary')
SaveData(os.path.join(outdir, 'tentacle_material.vtp'), proxy=material, DataMode='Binary')

# ---- picture: uniform (left) vs material-aware (right), coloured by girth
view = CreateView('RenderView')
view.ViewSize = [1400, 600]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
shift = Transform(Input=material)
shift.Transform.Translate = [14.0, 0.0, 0.0]
lut = GetColorTransferFunction('Girth')
lut.ApplyPreset('Viridis (matplotlib)', True)
for proxy in (uniform, shift):
    rep = Show(proxy, view)
    ColorBy(rep, ('POINTS', 'Girth'))
    rep.LookupTable = lut
    rep.Specular = 0.3
for text, x in (("uniform material", 0.18), ("stiffness follows girth", 0.62)):
    label = Text(Text=text)
    lrep = Show(label, view)
    lrep.Color = [0, 0, 0]
    lrep.FontSize = 22
    lrep.WindowLocation = 'Any Location'
    lrep.Position = [x, 0.9]
view.CameraPosition = [13, 2, 60]
view.CameraFocalPoint = [13, 2, 0]
view.CameraViewUp = [0, 1, 0]
view.ResetCamera()
view.GetActiveCamera().Zoom(1.7)
Render(view)
SaveScreenshot(os.path.join(outdir, 'demo.png'), view, ImageResolution=[1400, 600])


# ---- report what happened, in numbers
def tip_turn(proxy):
    Y = np.array(dsa.WrapDataObject(sm.Fetch(proxy)).Points)
    rings = [Y[i * 24:(i + 1) * 24].mean(axis=0) for i in range(121)]
    d = np.diff(np.array(rings), axis=0)
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return np.degrees(ang[60] - ang[0]), np.degrees(ang[-1] - ang[60])


tip_share = {}
for name, proxy in (("uniform", uniform), ("material", material)):
    first, second = tip_turn(proxy)
    tip_share[name] = second / (first + second)
    print(f"{name:9s}: centerline turns {first:6.1f} deg in the base half, {second:6.1f} deg in the tip half")
print("wrote", os.path.join(outdir, 'demo.png'), "and the .vtp files in", outdir)
# The point of the picture: stiffness that follows the girth moves the curl toward the thin tip.
if not tip_share["material"] > tip_share["uniform"] + 0.1:
    sys.exit(f"FAIL: the tip half's share of the curl is {tip_share['material']:.2f} with the material, "
             f"{tip_share['uniform']:.2f} uniform; expected the material's to be larger by 0.1")
