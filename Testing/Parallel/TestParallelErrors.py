"""MPI: errors fail the filter on every rank without a hang (ctest TIMEOUT): a bad stiffness
value in one cell of rank 1's piece (2 ranks; rank 2's with 3) (rank 0 names the global cell; every rank's output is
empty), recovery when it is fixed, an array present on one rank's piece only, and
LearnStiffness with poses split differently from the reference."""
import os
import sys
import tempfile

import numpy as np

import ParallelTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.util.misc import calldata_type  # noqa: E402
from vtkmodules.util.vtkConstants import VTK_STRING  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import LearnStiffnessTesting as L  # noqa: E402

check = T.check
ranks = T.number_of_ranks()
check(ranks == T.RANKS, f"{T.RANKS} ranks (got {ranks})")
texts = []


@calldata_type(VTK_STRING)
def collect(obj, event, text):
    texts.append(text)


def watch(proxy):
    proxy.GetClientSideObject().AddObserver("ErrorEvent", collect)  # rank 0's filter
    return proxy


mesh = Sphere(ThetaResolution=32, PhiResolution=24, Radius=0.5)
script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelCore import vtkMultiProcessController
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
if inp.GetNumberOfCells() and MODE != "missing" or rank == 0:
    X = vtk_to_numpy(inp.GetPoints().GetData()).astype(float)
    C = vtk_to_numpy(inp.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    c = X[C].mean(axis=1)
    B = 0.5 * np.array([np.cos(np.radians(240)), np.sin(np.radians(240)), 0.0])
    shear = np.ones(len(c))
    if MODE == "bad":
        d = np.linalg.norm(c - B, axis=1)
        if d.min() < 0.05:
            shear[np.argmin(d)] = -1.0
    dsa.WrapDataObject(out).CellData.append(shear, "Shear")
"""
arrays = ProgrammableFilter(Input=mesh)
arrays.Script = 'MODE = "bad"\n' + script
tagged = T.fetch(T.rank_tag(arrays))
bad = np.where(np.array(tagged.CellData["Shear"]) < 0)[0]
check(len(bad) == 1 and int(np.array(tagged.CellData["Rank"])[bad[0]]) >= 1, "the bad value is in another rank's piece than 0")
selection = IDSelectionSource(IDs=[0, 3, 1, 5], FieldType='CELL')
d = T.parallel_solver(watch(simple.MaterialDeform(Input=arrays, Selection=selection)))
d.ShearStiffness = ['CELLS', 'Shear']
d.AnchorRotations = [0, 0, 1, 45]
out = T.fetch(d)
print("error:", texts[-1] if texts else "(none)")
check(out.GetNumberOfCells() == 0, "bad value on rank 1: no output")
check(any("has the value -1 at cell" in t for t in texts), "rank 0 names the bad cell")
check(T.cells_per_rank(d, ranks).sum() == 0, "every rank's output is empty")

# Fixed: the same filter works again on every rank.
texts.clear()
arrays.Script = 'MODE = "good"\n' + script
out = T.fetch(d)
per_rank = T.cells_per_rank(d, ranks)
check(out.GetNumberOfCells() == tagged.GetNumberOfCells() and (per_rank > 0).all() and not texts,
      f"fixed: output on every rank again {per_rank.tolist()}")
T.check_solver_in_use(d)

# An array on rank 0's piece only.
texts.clear()
arrays.Script = 'MODE = "missing"\n' + script
out = T.fetch(d)
print("error:", texts[-1] if texts else "(none)")
check(out.GetNumberOfCells() == 0 and any("rank 1 has no cell array 'Shear'" in t for t in texts),
      "array missing on rank 1's piece: error naming it, no output")

# LearnStiffness: reference in two pieces, poses not split (one .vtp per step: all on rank 0).
texts.clear()
work = tempfile.mkdtemp(prefix="learn-mpi-err-", dir=os.environ.get("LEARN_TEST_DIR") or None)
V, F = L.tube()
piece = (V[F][:, :, 0].mean(axis=1) > 1.45).astype(int)
ref_pvtp, _ = T.write_pieces(work, "rest", V, F, piece)
files = L.write_series(work, "pose", L.finger_poses(V, 3, 5), F)
L.write_pvd(os.path.join(work, "poses.pvd"), files, [0, 1, 2])
learn = watch(simple.LearnStiffness(Input=XMLPartitionedPolydataReader(FileName=[ref_pvtp]),
                                    Poses=[PVDReader(FileName=os.path.join(work, "poses.pvd"))]))
out = T.fetch(learn)
print("error:", texts[-1] if texts else "(none)")
check(out.GetNumberOfCells() == 0 and any("split into the same pieces" in t for t in texts),
      "poses split unlike the reference: error, no output")
T.finish()
