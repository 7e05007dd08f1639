"""MPI: LearnStiffness on a distributed temporal input (a .pvd series of .pvtp files, two
pieces each, read in parallel: each rank reads its piece of the reference and of every pose)
against the serial result on the whole mesh (1e-9 relative): cell fields (shear, per face edge
bending, the anisotropic X/Y/Z fields), the point field and the edges output; each rank's output
holds the cells of its reference piece."""
import os
import sys
import tempfile

import numpy as np

import ParallelTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import LearnStiffnessTesting as L  # noqa: E402

if T.SERIAL:
    work = os.environ["MD_MPI_LEARN_DIR"]
else:
    work = tempfile.mkdtemp(prefix="learn-mpi-", dir=os.environ.get("LEARN_TEST_DIR") or None)
    os.environ["MD_MPI_LEARN_DIR"] = work  # for the serial child
    V, F = L.tube()
    piece = (V[F][:, :, 0].mean(axis=1) > 1.45).astype(int)  # split across the second knuckle's side
    poses = L.finger_poses(V, 6, 7)
    ref_pvtp, ref_full = T.write_pieces(work, "rest", V, F, piece)
    pvtps, fulls = [], []
    for i, P in enumerate(poses):
        a, b = T.write_pieces(work, f"pose{i}", P, F, piece)
        pvtps.append(a)
        fulls.append(b)
    L.write_pvd(os.path.join(work, "poses.pvd"), pvtps, list(range(len(poses))))
    L.write_pvd(os.path.join(work, "poses_full.pvd"), fulls, list(range(len(poses))))

if T.SERIAL:
    reference = XMLPolyDataReader(FileName=[os.path.join(work, "rest_full.vtp")])
    poses = PVDReader(FileName=os.path.join(work, "poses_full.pvd"))
else:
    reference = XMLPartitionedPolydataReader(FileName=[os.path.join(work, "rest.pvtp")])
    poses = PVDReader(FileName=os.path.join(work, "poses.pvd"))
learn = simple.LearnStiffness(Input=reference, Poses=[poses])
learn.Anisotropic = 1
# The other mode: one connection per pose (three of them), also read in pieces.
if T.SERIAL:
    connected = [XMLPolyDataReader(FileName=[os.path.join(work, f"pose{i}_full.vtp")]) for i in range(3)]
else:
    connected = [XMLPartitionedPolydataReader(FileName=[os.path.join(work, f"pose{i}.pvtp")]) for i in range(3)]
learn3 = simple.LearnStiffness(Input=reference, Poses=connected)


def fetch(proxy, port=0):
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy, idx=port))


out = fetch(learn)
edges = fetch(learn, 1)
learn.UpdatePropertyInformation()
learned = learn.GetPropertyValue("NumberOfPosesLearned") if learn.GetProperty("NumberOfPosesLearned") else -1
rest = np.array(out.Points, dtype=float)
cent = T.centroids(out) if out.GetNumberOfCells() else np.zeros((0, 3))
out3 = fetch(learn3)
shear3 = np.array(out3.CellData["ShearStiffness"])
bend3 = np.array(out3.CellData["BendingStiffness"])
cent3 = T.centroids(out3) if out3.GetNumberOfCells() else np.zeros((0, 3))
fields = {name: np.array(out.CellData[name]) for name in
          ("ShearStiffness", "BendingStiffness", "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ")}
point_bending = np.array(out.PointData["BendingStiffness"])
EX = np.array(edges.Points, dtype=float)
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
lines = vtk_to_numpy(edges.VTKObject.GetLines().GetConnectivityArray()).reshape(-1, 2)
mid = 0.5 * (EX[lines[:, 0]] + EX[lines[:, 1]])
edge_values = np.array(edges.CellData["BendingStiffness"])

if T.SERIAL:
    np.savez(T.serial_output_path(), rest=rest, cent=cent, point_bending=point_bending, mid=mid,
             edge_values=edge_values, learned=learned, shear3=shear3, bend3=bend3, cent3=cent3, **fields)
    sys.exit(0)

ranks = T.number_of_ranks()
check = T.check
check(ranks == 2, f"2 ranks (got {ranks})")
ref = T.run_serial_reference(__file__)
pm = T.match(T.keys(rest), T.keys(ref["rest"]))
cm = T.match(T.keys(cent), T.keys(ref["cent"]))
em = T.match(T.keys(mid), T.keys(ref["mid"]))
worst = 0.0
for name, values in fields.items():
    e = T.relative_difference(values, ref[name][cm])
    worst = np.max([worst, e])
    print(f"{name}: max relative difference {e:.3e}")
ep = T.relative_difference(point_bending, ref["point_bending"][pm])
ee = T.relative_difference(edge_values, ref["edge_values"][em])
print(f"point BendingStiffness {ep:.3e}, edges {ee:.3e}")
check(worst < 1e-9, "learned cell fields equal the serial ones (1e-9 relative)")
check(ep < 1e-9, "point BendingStiffness equals the serial one")
check(ee < 1e-9, "edge values equal the serial ones")
check(len(set(em.tolist())) == len(ref["mid"]), "every serial edge is on some rank")
check(fields["BendingStiffness"].min() < 0.5, "the knuckles learned low bending (the poses did bend)")
check(learned == 6 and int(ref["learned"]) == 6, f"6 poses learned (parallel {learned}, serial {ref['learned']})")
cm3 = T.match(T.keys(cent3), T.keys(ref["cent3"]))
e3 = np.max([T.relative_difference(shear3, ref["shear3"][cm3]), T.relative_difference(bend3, ref["bend3"][cm3])])
print(f"3 pose connections: max relative difference {e3:.3e}")
check(e3 < 1e-9 and bend3.min() < 0.9, "one connection per pose: equal to the serial result")
inp_cells = T.cells_per_rank(reference, ranks)
out_cells = T.cells_per_rank(learn, ranks)
print("cells per rank: reference", inp_cells.tolist(), "output", out_cells.tolist())
check(np.array_equal(inp_cells, out_cells) and (inp_cells > 0).all(),
      "each rank's output has its reference piece's cells")
T.finish()
