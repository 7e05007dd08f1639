"""MPI: AnisotropicDeform on a distributed bent ellipsoid with a *point* ID selection made in parallel
((process, local point id) pairs; a patch straddles the boundary between the ranks' pieces and
only one copy of a shared point is selected), per-axis bending arrays and the principal-axes
frame of the whole mesh, against the serial result (1e-9 relative)."""
import sys

import numpy as np

import ParallelTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

mesh = Sphere(ThetaResolution=40, PhiResolution=30, Radius=0.5)
arrays = ProgrammableFilter(Input=mesh)
arrays.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
X = vtk_to_numpy(inp.GetPoints().GetData()).astype(float) * np.array([1.0, 0.8, 0.6])
X[:, 0] += 0.3 * X[:, 1] ** 2 + 0.4 * X[:, 2] ** 3  # no symmetry plane: unambiguous principal axes
o = dsa.WrapDataObject(out)
o.Points = X
C = vtk_to_numpy(inp.GetPolys().GetConnectivityArray()).reshape(-1, 3)
c = X[C].mean(axis=1)
o.PointData.append(np.column_stack([1 + 10 * (X[:, 2] > 0), 1 + 5 * np.abs(X[:, 1]), 2 + X[:, 0]]), "BendXYZ")
o.CellData.append(1.0 + 30.0 * (np.abs(c[:, 2]) < 0.15), "BendX")
"""
A = np.array([0.5, 0.0, 0.0])  # on the seam between the two pieces
B = 0.5 * np.array([np.cos(np.radians(150)), 0.8 * np.sin(np.radians(150)), 0.0])
tagged = T.fetch(T.rank_tag(arrays))
X = np.array(tagged.Points, dtype=float)
near = [p for p in range(len(X)) if np.min([np.linalg.norm(X[p] - A), np.linalg.norm(X[p] - B)]) < 0.11]
if T.SERIAL:
    ids = [v for p in near for v in (0, p)]
else:
    rank = np.asarray(tagged.PointData["Rank"]).astype(int)
    first = {r: int(np.argmax(rank == r)) for r in set(rank.tolist())}
    seen, ids = set(), []
    for p in near:  # one copy of each point: the first rank that has it
        key = tuple(np.round(X[p], 9))
        if key not in seen:
            seen.add(key)
            ids += [int(rank[p]), p - first[int(rank[p])]]
    print("selected point copies by rank:", np.bincount(ids[0::2], minlength=T.number_of_ranks()))
selection = IDSelectionSource(IDs=ids, FieldType='POINT')

d = T.parallel_solver(simple.AnisotropicDeform(Input=arrays, Selection=selection))
d.BendingStiffnessXYZ = ['POINTS', 'BendXYZ']
d.BendingStiffnessX = ['CELLS', 'BendX']
d.AxesFromPrincipalAxes = 1
d.AnchorRotations = [0, 0, 1, 70, 1, 1, 0, -40]
d.PinnedAnchors = [0]
d.OutputWeights = 1
out = T.fetch(d)
X1 = np.array(out.Points, dtype=float)
anchor = np.array(out.CellData["AnchorId"])
W = np.array(out.CellData["BlendWeights"])
cent = T.centroids(tagged)
d.UpdatePropertyInformation()
frame = np.array(d.GetPropertyValue("UsedAxesFrame"))

if T.SERIAL:
    np.savez(T.serial_output_path(), rest=X, X1=X1, cent=cent, anchor=anchor, W=W, frame=frame)
    sys.exit(0)

check = T.check
ranks = T.number_of_ranks()
check(ranks == T.RANKS, f"{T.RANKS} ranks (got {ranks})")
ref = T.run_serial_reference(__file__)
pm = T.match(T.keys(X), T.keys(ref["rest"]))
cm = T.match(T.keys(cent), T.keys(ref["cent"]))
e1 = T.relative_difference(X1, ref["X1"][pm])
ew = T.relative_difference(W, ref["W"][cm])
ef = T.relative_difference(frame, ref["frame"])
print(f"max relative difference parallel vs serial: points {e1:.3e}, weights {ew:.3e}, frame {ef:.3e}")
check(e1 < 1e-9, "deformed points equal the serial ones (1e-9 relative)")
check(ew < 1e-9, "BlendWeights equal the serial ones")
check(ef < 1e-9, "the principal-axes frame of the whole mesh")
check(np.array_equal(anchor, ref["anchor"][cm]) and anchor.max() == 1, "AnchorId equals the serial one (2 anchors)")
inp_cells = T.cells_per_rank(arrays, ranks)
out_cells = T.cells_per_rank(d, ranks)
print("cells per rank: input", inp_cells.tolist(), "output", out_cells.tolist())
check(np.array_equal(inp_cells, out_cells) and (inp_cells > 0).all(),
      "each rank's output has its input piece's cells")
T.check_solver_in_use(d)
T.finish()
