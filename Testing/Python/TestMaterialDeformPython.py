"""pvpython: the filter from a selection, with the property names of the user contract."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

mesh = Sphere(ThetaResolution=64, PhiResolution=64)
rest = T.fetch(mesh)
X0 = np.array(rest.Points, dtype=float)
check = T.check

# --- the example of the contract: two far-apart ids give two anchors
sel = IDSelectionSource(IDs=[0, 17, 0, 4242], FieldType='CELL')
d = simple.MaterialDeform(Input=mesh, Selection=sel)
d.AnchorRotations = [0, 0, 1, 90, 1, 0, 0, -45]
d.AnchorScales = [1.0, 2.0]
d.AnchorTranslations = [0, 0, 0, 0, 0.5, 0]
d.PinnedAnchors = [0]
d.OutputWeights = 1
out = T.fetch(d)
X = np.array(out.Points, dtype=float)
anchor = np.array(out.CellData["AnchorId"])
check(out.GetNumberOfPoints() == rest.GetNumberOfPoints(), "same point count")
check(out.GetNumberOfCells() == rest.GetNumberOfCells(), "same cell count")
check(anchor[17] == 0 and anchor[4242] == 1 and (anchor >= 0).sum() == 2, "ids 17 and 4242 are anchors 0 and 1")
d.UpdatePropertyInformation()
check(d.GetPropertyValue("NumberOfAnchors") == 2, "NumberOfAnchors = 2")

# Pinned anchor 0 goes to c + t + R (x - c) exactly.
polys = rest.VTKObject.GetPolys()
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
conn = vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3)
pts0 = conn[17]
c = X0[pts0].mean(axis=0)
R = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], dtype=float)
expected = c + (X0[pts0] - c) @ R.T
check(np.abs(X[pts0] - expected).max() < 1e-6, "pinned anchor 0 at c + t + T (x - c)")

# Blend weights: barycentric, one-hot on anchors.
W = np.array(out.CellData["BlendWeights"])
check(W.shape == (rest.GetNumberOfCells(), 2), "BlendWeights has 2 components")
check(np.abs(W.sum(axis=1) - 1).max() < 1e-9 and W.min() > -1e-12, "weights barycentric")
check(np.allclose(W[17], [1, 0]) and np.allclose(W[4242], [0, 1]), "weights one-hot on anchors")
check(np.isfinite(X).all(), "no NaN in the output")

# --- identity transforms reproduce the input
d.AnchorRotations = []
d.AnchorScales = []
d.AnchorTranslations = []
Xi = np.array(T.fetch(d).Points, dtype=float)
check(np.abs(Xi - X0).max() <= 1e-6 * np.abs(X0).max(), "identity transforms reproduce the input")

# --- same rotation and scale on every anchor, nothing pinned: rigid up to translation
d.PinnedAnchors = []
d.AnchorRotations = [1, 1, 0, 30, 1, 1, 0, 30]
d.AnchorScales = [1.5, 1.5]
Xr = np.array(T.fetch(d).Points, dtype=float)
axis = np.array([1, 1, 0]) / np.sqrt(2)
th = np.radians(30)
K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
Rr = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
Y = 1.5 * X0 @ Rr.T
shift = (Xr - Y).mean(axis=0)
check(np.abs(Xr - Y - shift).max() < 1e-5, "common rotation+scale gives the rigidly transformed mesh")
# The lowest-numbered anchor's centroid stays in place.
check(np.abs(Xr[pts0].mean(axis=0) - c).max() < 1e-6, "anchor 0 centroid stays in place (no pins)")

# --- numbering by node order: AppendSelections(4242 first, then 17), as Ctrl-add in the GUI
s1 = IDSelectionSource(IDs=[0, 4242], FieldType='CELL')
s2 = IDSelectionSource(IDs=[0, 17], FieldType='CELL')
both = AppendSelections(Input=[s1, s2], Expression="s0|s1", SelectionNames=["s0", "s1"])
d2 = simple.MaterialDeform(Input=mesh, Selection=both)
a2 = np.array(T.fetch(d2).CellData["AnchorId"])
check(a2[4242] == 0 and a2[17] == 1, "anchors numbered by selection node order")

# --- one node, several patches: numbered by increasing smallest cell id
s3 = IDSelectionSource(IDs=[0, 5000, 0, 5001, 0, 300, 0, 301], FieldType='CELL')
d3 = simple.MaterialDeform(Input=mesh, Selection=s3)
a3 = np.array(T.fetch(d3).CellData["AnchorId"])
check(a3[300] == a3[301] == 0 and a3[5000] == a3[5001] == 1, "patches in one node numbered by smallest cell id")

# --- point selection: faces whose three points are all selected
tri = conn[1000]
s4 = IDSelectionSource(IDs=[0, int(tri[0]), 0, int(tri[1]), 0, int(tri[2])], FieldType='POINT')
d4 = simple.MaterialDeform(Input=mesh, Selection=s4)
a4 = np.array(T.fetch(d4).CellData["AnchorId"])
check(a4[1000] == 0 and (a4 >= 0).sum() == 1, "point selection selects the face with all three points")

# --- anchors from an integer cell array when no selection is connected
calc = T.add_array(mesh, 'MyAnchors', 'CELLS',
                   "np.where(np.arange(n) == 17, 0, np.where(np.arange(n) == 4242, 1, -1))", "int32")
d5 = simple.MaterialDeform(Input=calc)
d5.AnchorIdArray = 'MyAnchors'
d5.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 45]
d5.PinnedAnchors = [0]
a5 = np.array(T.fetch(d5).CellData["AnchorId"])
check(a5[17] == 0 and a5[4242] == 1 and (a5 >= 0).sum() == 2, "AnchorIdArray gives the anchors")

# --- a frustum selection (what "Select Cells Through" makes): a box around the +x pole
# 8 corners, each (x, y, z, w): near face then far face, a box x in [0.45, 0.6], |y|,|z| < 0.1
box = []
for x in (0.6, 0.45):
    for y, z in ((-0.1, -0.1), (-0.1, 0.1), (0.1, -0.1), (0.1, 0.1)):
        box += [x, y, z, 1.0]
fr = FrustumSelectionSource(Frustum=box, FieldType='CELL')
d6 = simple.MaterialDeform(Input=mesh, Selection=fr)
a6 = np.array(T.fetch(d6).CellData["AnchorId"])
centers = X0[conn].mean(axis=1)
inside = (centers[:, 0] > 0.45) & (np.abs(centers[:, 1]) < 0.1) & (np.abs(centers[:, 2]) < 0.1)
check((a6 == 0).sum() > 0 and np.all(a6[inside] == 0), f"frustum selection gives one anchor ({(a6 == 0).sum()} cells)")

# --- a threshold selection on a cell array: two caps of the sphere in one node, two anchors
zc = T.add_array(mesh, 'Height', 'CELLS', "np.abs(X[C].mean(axis=1)[:, 2])")
th = ThresholdSelectionSource(ArrayName='Height', Thresholds=[0.45, 1.0], FieldType='CELL')
d7 = simple.MaterialDeform(Input=zc, Selection=th)
d7.UpdatePipeline()
d7.UpdatePropertyInformation()
a7 = np.array(T.fetch(d7).CellData["AnchorId"])
check(d7.GetPropertyValue("NumberOfAnchors") == 2, "threshold selection of two caps gives two anchors")
z0, z1 = centers[a7 == 0][:, 2], centers[a7 == 1][:, 2]
check(len(z0) > 0 and len(z1) > 0 and (np.all(z0 > 0) and np.all(z1 < 0) or np.all(z0 < 0) and np.all(z1 > 0)),
      "caps are separate anchors")

T.finish()
