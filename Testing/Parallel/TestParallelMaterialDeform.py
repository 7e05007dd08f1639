"""MPI: MaterialDeform on a distributed sphere with an ID selection made in parallel
((process, local cell id) pairs), point and cell stiffness arrays and a pinned anchor, against
the serial result (1e-9 relative); a rotation change re-uses the factorizations; each rank's
output holds the cells of its input piece."""
import sys

import numpy as np

import ParallelTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

mesh = Sphere(ThetaResolution=48, PhiResolution=32, Radius=0.5)
arrays = ProgrammableFilter(Input=mesh)
arrays.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
X = vtk_to_numpy(inp.GetPoints().GetData()).astype(float)
o = dsa.WrapDataObject(out)
o.Points = X  # double precision, so that the comparison is not limited by float rounding
C = vtk_to_numpy(inp.GetPolys().GetConnectivityArray()).reshape(-1, 3)
c = X[C].mean(axis=1)
o.CellData.append(1.0 + 5.0 * (c[:, 2] > 0.1), "Shear")
o.PointData.append(1.0 + 20.0 * np.exp(-X[:, 0] ** 2 / 0.02), "Bend")
"""

# Two patches, picked by geometry: cells whose centroid is within 0.07 of A or B.
A = 0.5 * np.array([np.cos(np.radians(60)), np.sin(np.radians(60)), 0.0])
B = 0.5 * np.array([np.cos(np.radians(240)), np.sin(np.radians(240)), 0.0])
tagged = T.fetch(T.rank_tag(arrays))
cent = T.centroids(tagged)
patch = [i for i in range(len(cent)) if np.min([np.linalg.norm(cent[i] - A), np.linalg.norm(cent[i] - B)]) < 0.07]
if T.SERIAL:
    ids = [v for i in patch for v in (0, i)]
else:
    rank = np.asarray(tagged.CellData["Rank"]).astype(int)
    first = {r: int(np.argmax(rank == r)) for r in set(rank.tolist())}
    ids = [v for i in patch for v in (int(rank[i]), i - first[int(rank[i])])]
    print("patch cells by rank:", np.bincount(rank[patch], minlength=T.number_of_ranks()))
selection = IDSelectionSource(IDs=ids, FieldType='CELL')



def configured(inp, sel):
    """MaterialDeform of inp with the test's stiffness arrays, rotations, scales and pin."""
    f = T.parallel_solver(simple.MaterialDeform(Input=inp, Selection=sel))
    f.ShearStiffness = ['CELLS', 'Shear']
    f.BendingStiffness = ['POINTS', 'Bend']
    f.AnchorRotations = [0, 0, 1, 60, 1, 0, 0, -30]
    f.AnchorScales = [1.0, 1.3]
    f.PinnedAnchors = [0]
    f.OutputWeights = 1
    return f


d = configured(arrays, selection)
out1 = T.fetch(d)
X1 = np.array(out1.Points, dtype=float)
anchor = np.array(out1.CellData["AnchorId"])
W = np.array(out1.CellData["BlendWeights"])
d.AnchorRotations = [0, 1, 0, 45, 0, 0, 1, 90]
out2 = T.fetch(d)
X2 = np.array(out2.Points, dtype=float)
d.UpdatePropertyInformation()
factorizations = d.GetPropertyValue("FactorizationCount")
anchors = d.GetPropertyValue("NumberOfAnchors")
# Drag and drop: anchor 1 to a target, its rotation searched (a re-preparation: new pin set).
d.DragAnchor = 1
d.TargetPosition = [-0.1, -0.55, 0.15]
X3 = np.array(T.fetch(d).Points, dtype=float)
d.DragAnchor = -1
rest = np.array(tagged.Points, dtype=float)

if T.SERIAL:
    np.savez(T.serial_output_path(), rest=rest, X1=X1, X2=X2, X3=X3, cent=cent, anchor=anchor, W=W)
    sys.exit(0)

ranks = T.number_of_ranks()
check = T.check
check(ranks == T.RANKS, f"{T.RANKS} ranks (got {ranks})")
ref = T.run_serial_reference(__file__)
pm = T.match(T.keys(rest), T.keys(ref["rest"]))
cm = T.match(T.keys(cent), T.keys(ref["cent"]))
check(len(set(pm.tolist())) == len(ref["rest"]), "every serial point is on some rank")
e1 = T.relative_difference(X1, ref["X1"][pm])
e2 = T.relative_difference(X2, ref["X2"][pm])
ew = T.relative_difference(W, ref["W"][cm])
print(f"max relative difference parallel vs serial: deform {e1:.3e}, update {e2:.3e}, weights {ew:.3e}")
check(e1 < 1e-9, "deformed points equal the serial ones (1e-9 relative)")
check(e2 < 1e-9, "after a rotation change too (1e-9 relative)")
check(ew < 1e-9, "BlendWeights equal the serial ones")
e3 = T.relative_difference(X3, ref["X3"][pm])
print(f"drag: max relative difference parallel vs serial {e3:.3e}")
check(e3 < 1e-9 and T.relative_difference(X3, X2) > 1e-3, "a drag equals the serial one (1e-9 relative)")
check(np.array_equal(anchor, ref["anchor"][cm]), "AnchorId equals the serial one (same numbering)")
check(anchors == 2 and (anchor >= 0).sum() == len(patch), "2 anchors from the parallel selection")
check(factorizations == 1, f"the rotation change re-used the factorizations (count {factorizations})")
T.check_solver_in_use(d)
inp_cells = T.cells_per_rank(arrays, ranks)
out_cells = T.cells_per_rank(d, ranks)
print("cells per rank: input", inp_cells.tolist(), "output", out_cells.tolist())
check(np.array_equal(inp_cells, out_cells) and (inp_cells > 0).all(),
      "each rank's output has its input piece's cells")
ci, oi = T.connectivity(tagged), T.connectivity(out2)
check(np.array_equal(ci[0], oi[0]) and np.array_equal(ci[1], oi[1]), "same cells, same local connectivity")

# With ghost cells (GhostCellsGenerator: each piece also holds a layer of its neighbour's cells):
# ghosts stay out of the solve, keep their place in each rank's output, and get the owner's
# values; the result is still the serial one (the first configuration above). On 3 ranks,
# vtkGenerateGlobalIds leaves the sphere's seam copies apart and a ghost copy of a seam cell
# uses one copy, its owner the other: the owner must still be found (a regression test).
ghosts = GhostCellsGenerator(Input=arrays)
gt = T.fetch(T.rank_tag(ghosts))
ghost_flag = np.array(gt.CellData["vtkGhostType"]) if "vtkGhostType" in gt.CellData.keys() else np.zeros(0)
gc = T.centroids(gt)
grank = np.asarray(gt.CellData["Rank"]).astype(int)
gfirst = {r: int(np.argmax(grank == r)) for r in set(grank.tolist())}
gpatch = [i for i in range(len(gc)) if (ghost_flag[i] & 1) == 0 and
          np.min([np.linalg.norm(gc[i] - A), np.linalg.norm(gc[i] - B)]) < 0.07]
gids = [v for i in gpatch for v in (int(grank[i]), i - gfirst[int(grank[i])])]
dg = configured(ghosts, IDSelectionSource(IDs=gids, FieldType='CELL'))
og = T.fetch(dg)
gpm = T.match(T.keys(gt.Points), T.keys(ref["rest"]))
gcm = T.match(T.keys(gc), T.keys(ref["cent"]))
eg = T.relative_difference(np.array(og.Points, dtype=float), ref["X1"][gpm])
egw = T.relative_difference(np.array(og.CellData["BlendWeights"]), ref["W"][gcm])
g_in, g_out = T.cells_per_rank(ghosts, ranks), T.cells_per_rank(dg, ranks)
print(f"ghost cells: {int((ghost_flag & 1).sum())}; max relative difference {eg:.3e}, weights {egw:.3e}; "
      f"cells per rank: input {g_in.tolist()} output {g_out.tolist()}")
check(int((ghost_flag & 1).sum()) > 0, "the ghost input has ghost cells")
check(eg < 1e-9 and egw < 1e-9, "with ghost cells: points (ghosts too) and weights equal the serial ones")
check(np.array_equal(np.array(og.CellData["AnchorId"]), ref["anchor"][gcm]), "ghost cells get their owner's AnchorId")
check(np.array_equal(g_in, g_out), "each rank keeps its ghost cells")
T.check_solver_in_use(dg)
T.finish()
