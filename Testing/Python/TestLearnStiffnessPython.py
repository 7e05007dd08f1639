"""LearnStiffness through the proxy: both ways of giving poses (several connections, one
temporal source: .vtp file series and .pvd), the issue's results on a synthetic articulated
finger (joints low, rigid segments exactly 1, stretched faces low shear, rigid/scaled poses
learn nothing, deforming with the learned fields concentrates the rotation at the joints),
the per-face-edge layout MaterialDeform reads, both outputs, the anisotropic fields."""
import numpy as np

import LearnStiffnessTesting as L
import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402

check = T.check
messages = T.Messages()


def fetch(proxy, port=0):
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy, idx=port))


def arrays(out):
    return {f"{assoc}:{name}": np.array(data[name]) for assoc, data in (("cell", out.CellData), ("point", out.PointData))
            for name in data.keys()}


work = L.scratch_dir("learn")
V, F = L.tube()
band = L.band_faces(V, F)
anchor = np.full(len(F), -1, dtype=np.int32)
anchor[(V[F][:, :, 0] <= 0.3 + 1e-9).all(axis=1)] = 0
anchor[(V[F][:, :, 0] >= 2.7 - 1e-9).all(axis=1)] = 1
rest_file = L.write_vtp(f"{work}/finger_rest.vtp", V, F, {"AnchorId": anchor})
poses = L.finger_poses(V, 9, 2024)
pose_files = L.write_series(work, "finger_pose", poses, F)
rest = XMLPolyDataReader(FileName=[rest_file])

# ---- 1. several connections on the Poses port
readers = [XMLPolyDataReader(FileName=[f]) for f in pose_files]
learn = simple.LearnStiffness(Input=rest, Poses=readers)
messages.watch(learn)
out = fetch(learn)
text = messages.take()
learn.UpdatePropertyInformation()
check(learn.GetPropertyValue("NumberOfPosesLearned") == 9, "nine connections: 9 poses learned")
check("ERR" not in text and "Error" not in text, "no messages" + ("" if not text else f": {text[:300]}"))
A = arrays(out)
check(A["cell:BendingStiffness"].shape == (len(F), 3), "cell BendingStiffness: 3 components per face")
check(A["cell:ShearStiffness"].shape == (len(F),), "cell ShearStiffness: 1 component")
check(A["point:BendingStiffness"].shape == (len(V),), "point BendingStiffness: 1 component")
check("cell:AnchorId" in A, "the reference's own arrays are passed through")
check(out.GetCellData().GetArray("BendingStiffness").GetDataType() == 11, "stiffness arrays are double")

# Per dual edge, rule 1: mean of the two faces' slots (docs/method.md, Stiffness rules).
f0, s0, f1, s1, ea, eb = L.dual_edges(F)
B = A["cell:BendingStiffness"]
phi = 0.5 * (B[f0, s0] + B[f1, s1])
joint = band[f0] | band[f1]
print(f"finger: {joint.sum()} joint edges: max {phi[joint].max():.4f}, mean {phi[joint].mean():.4f}; "
      f"{(~joint).sum()} segment edges: min {phi[~joint].min()!r}")
check(phi[~joint].min() == 1.0, "rigid segments learn bending exactly 1")
check(phi[joint].max() < phi[~joint].min(), "every joint edge below every segment edge (AUC = 1)")
ring = joint & (V[ea, 0] == V[eb, 0]) & ((np.abs(V[ea, 0] - 1.0) < 0.11) | (np.abs(V[ea, 0] - 2.0) < 0.11))
print(f"finger: {ring.sum()} knuckle ring edges (the ones the rotation turns across): mean {phi[ring].mean():.4f}")
check(ring.sum() == 6 * L.N_AROUND and phi[ring].mean() < 0.5, "knuckle ring edges: mean bending < 0.5")
check(B.min() >= 0.01 and B.max() <= 1.0, "bending in [Epsilon, 1]")
S = A["cell:ShearStiffness"]
print(f"finger shear: knuckle faces max {S[band].max():.4f}, others min {S[~band].min()!r}")
check(S[~band].min() == 1.0 and S[band].max() < 1.0, "shear: rigid faces 1, knuckle faces (stretched) below")
# The per-face-edge layout: on every interior edge both slots hold the edge's value exactly, so
# MaterialDeform's rule 1 reads back exactly the learned value.
check(np.array_equal(B[f0, s0], B[f1, s1]), "both faces' slots of a shared edge are equal (exact round trip)")
# Point data: mean of the incident dual edges.
acc, cnt = np.zeros(len(V)), np.zeros(len(V))
np.add.at(acc, ea, phi)
np.add.at(acc, eb, phi)
np.add.at(cnt, ea, 1)
np.add.at(cnt, eb, 1)
expect_points = np.where(cnt > 0, acc / np.maximum(cnt, 1), 1.0)
check(np.allclose(A["point:BendingStiffness"], expect_points, rtol=0, atol=1e-15), "point bending = mean of incident edges")

# Port 1: the mesh edges as lines, one per edge, BendingStiffness = the learned edge value.
edges = fetch(learn, 1)
lines = dsa.vtkDataArrayToVTKArray(edges.VTKObject.GetLines().GetConnectivityArray()).reshape(-1, 2)
values = np.array(edges.CellData["BendingStiffness"])
n_edges = len(np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0))
check(edges.GetNumberOfCells() == n_edges and len(values) == n_edges, f"port 1: {n_edges} edge lines")
key = {(int(a), int(b)): v for (a, b), v in zip(lines, values)}
check(all(key[(int(a), int(b))] == p for a, b, p in zip(ea, eb, phi)), "port 1 values equal the per-edge values exactly")

# ---- 2. one temporal source: a .vtp file series, then a .pvd collection
series = OpenDataFile(pose_files)
check(len(series.TimestepValues) == 9, f"the .vtp list is a time series ({series.TimestepValues})")
learn_t = simple.LearnStiffness(Input=rest, Poses=[series])
At = arrays(fetch(learn_t))
learn_t.UpdatePropertyInformation()
check(learn_t.GetPropertyValue("NumberOfPosesLearned") == 9, "file series: 9 time steps visited")
check(all(np.array_equal(At[k], A[k]) for k in A), "file series gives the same fields as nine connections")
pvd = L.write_pvd(f"{work}/finger.pvd", pose_files, [0.5 * (i + 1) for i in range(9)])
collection = PVDReader(FileName=pvd)
learn_p = simple.LearnStiffness(Input=rest, Poses=[collection])
Ap = arrays(fetch(learn_p))
learn_p.UpdatePropertyInformation()
check(learn_p.GetPropertyValue("NumberOfPosesLearned") == 9, "pvd: 9 time steps visited")
check(all(np.array_equal(Ap[k], A[k]) for k in A), "pvd gives the same fields")
# Its output has no time: the animation time does not re-run it or change it.
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP  # noqa: E402
info = learn_t.GetClientSideObject().GetOutputInformation(0)
check(not info.Has(SDDP.TIME_STEPS()) and not info.Has(SDDP.TIME_RANGE()), "the output has no time steps")
learn_t.UpdatePipeline(2.0)
check(all(np.array_equal(arrays(fetch(learn_t))[k], A[k]) for k in A), "same fields at another animation time")

# ---- 3. learning then deforming: rotation concentrates at the learned joints
def share_at_joints(deform):
    X = np.array(fetch(deform).Points, dtype=float)
    Q = L.face_rotations(V, X, F)
    angle = np.arctan2(Q[:, 1, 0], Q[:, 0, 0])
    side = np.arange(len(F)) < 2 * L.N_AROUND * L.N_ALONG
    seg = np.minimum(L.N_ALONG - 1, np.floor(V[F].min(axis=1)[:, 0] * 10 + 1e-6).astype(int))
    mean = np.array([angle[side & (seg == k)].mean() for k in range(L.N_ALONG)])
    step = np.abs(np.diff(mean))
    at = np.array([(7 <= k <= 11) or (17 <= k <= 21) for k in range(L.N_ALONG - 1)])
    return step[at].sum() / step.sum(), step[at].mean() / step[~at].mean()


def deform(source, learned):
    d = simple.MaterialDeform(Input=source)
    d.AnchorIdArray = "AnchorId"
    d.PinnedAnchors = [0]
    d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 90]
    # Uniform material: no arrays (the domain would otherwise pick one by default).
    d.BendingStiffness = ["CELLS", "BendingStiffness" if learned else "None"]
    d.ShearStiffness = ["CELLS", "ShearStiffness" if learned else "None"]
    messages.watch(d)
    return d


d_learned = deform(learn, True)
share, ratio = share_at_joints(d_learned)
text = messages.take()
check("rror" not in text, "MaterialDeform reads the learned arrays without complaint" + (f": {text[:300]}" if text else ""))
u_share, u_ratio = share_at_joints(deform(rest, False))
text = messages.take()
check("rror" not in text, "MaterialDeform with uniform material" + (f": {text[:300]}" if text else ""))
print(f"deform with learned stiffness: {share:.3f} of the rotation change at the knuckles (uniform {u_share:.3f}); "
      f"rotation per step there / elsewhere {ratio:.2f} (uniform {u_ratio:.2f})")
check(share > 0.6 and u_share < 0.45, "learned fields: > 60 % of the rotation at the knuckles (34 % of the steps)")
check(ratio > 3.0 and u_ratio < 1.6, "learned fields: > 3x the rotation per step at the knuckles")

# MaterialDeform reads exactly the learned per-edge values: its blend weights (step 1) equal an
# independent dense solve of the phi-weighted dual-graph Laplacian with the learned phi, and
# differ from the same solve with phi perturbed by 1e-3 relative.
def blend_weights(phi_edges):
    free = anchor < 0
    k = 2
    Lap = np.zeros((len(F), len(F)))
    keep = ~((anchor[f0] >= 0) & (anchor[f1] >= 0))
    for i, j, w in zip(f0[keep], f1[keep], phi_edges[keep]):
        Lap[i, i] += w
        Lap[j, j] += w
        Lap[i, j] -= w
        Lap[j, i] -= w
    fixed = np.zeros((len(F), k))
    fixed[anchor >= 0, anchor[anchor >= 0]] = 1.0
    W = fixed.copy()
    W[free] = np.linalg.solve(Lap[np.ix_(free, free)], -Lap[np.ix_(free, ~free)] @ fixed[~free])
    return W


d_weights = deform(learn, True)
d_weights.OutputWeights = 1
Wd = np.array(fetch(d_weights).CellData["BlendWeights"])
err = np.abs(Wd - blend_weights(phi)).max()
err_perturbed = np.abs(Wd - blend_weights(phi * (1 + 1e-3 * np.cos(np.arange(len(phi)))))).max()
print(f"MaterialDeform blend weights vs a dense solve with the learned phi: {err:.2e} "
      f"(with phi perturbed by 1e-3: {err_perturbed:.2e})")
check(err < 1e-10 and err_perturbed > 100 * err, "MaterialDeform's step 1 uses exactly the learned per-edge values")

# ---- 4. rigid and uniformly scaled poses learn no bending (exactly 1 everywhere)
rng = np.random.default_rng(5)
rigid = []
for s in range(4):
    g = rng.normal(size=3)
    R = L.rotation(g / np.linalg.norm(g), rng.uniform(-np.pi, np.pi))
    rigid.append((V @ R.T) * (1.0 if s % 2 else 0.5 + s) + [0.3 * s, -2.0 * s, 7.5])
rigid_files = L.write_series(work, "rigid", rigid, F)
learn_r = simple.LearnStiffness(Input=rest, Poses=[XMLPolyDataReader(FileName=[f]) for f in rigid_files])
learn_r.Anisotropic = 1
Ar = arrays(fetch(learn_r))
ones = all(np.all(Ar[k] == 1.0) for k in ("cell:BendingStiffness", "point:BendingStiffness", "cell:BendingStiffnessX",
                                          "cell:BendingStiffnessY", "cell:BendingStiffnessZ"))
check(ones, "rigid/uniformly scaled poses: every bending value is exactly 1 (cells, points, X/Y/Z)")
check(np.all(np.array(fetch(learn_r, 1).CellData["BendingStiffness"]) == 1.0), "... and on the edge lines")

# ---- 5. shear: a strip whose middle third is stretched (pose 1) and sheared (pose 2)
Vs, Fs = L.strip()
mid = np.clip(Vs[:, 0] - 1.0, 0.0, 1.0)
stretch, shear = Vs.copy(), Vs.copy()
stretch[:, 0] += 0.4 * mid
shear[:, 1] += 0.5 * mid
strip_files = L.write_series(work, "strip", [stretch, shear], Fs)
strip_rest = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/strip_rest.vtp", Vs, Fs)])
Ss = arrays(fetch(simple.LearnStiffness(Input=strip_rest, Poses=[OpenDataFile(strip_files)])))["cell:ShearStiffness"]
cx = Vs[Fs][:, :, 0].mean(axis=1)
inside = (cx > 1.0) & (cx < 2.0)
print(f"strip shear: middle third max {Ss[inside].max():.4f}, elsewhere min {Ss[~inside].min()!r}")
check(Ss[~inside].min() == 1.0 and Ss[inside].max() < 0.05, "stretched/sheared faces learn low shear, others 1")

# ---- 6. anisotropic: joint 0 bends about z only, joint 1 about y only
z_files = L.write_series(work, "zpose", L.finger_poses(V, 5, 77, joint_axes=[(0, 0, 1), (0, 1, 0)]), F)
learn_z = simple.LearnStiffness(Input=rest, Poses=[OpenDataFile(z_files)])
learn_z.Anisotropic = 1
Az = arrays(fetch(learn_z))
check(all(Az[f"cell:BendingStiffness{a}"].shape == (len(F), 3) for a in "XYZ"), "BendingStiffnessX/Y/Z: 3 components")
cx = V[F][:, :, 0]  # per face, its points' rest x
in_joint = [((cx > j - L.HALF_WIDTH) & (cx < j + L.HALF_WIDTH)).any(axis=1) for j in L.JOINTS]
lo = {(k, a): Az[f"cell:BendingStiffness{a}"][in_joint[k]].min() for k in range(2) for a in "YZ"}
print("anisotropic: joint 0 (about z) min Z %.4f, min Y %.4f; joint 1 (about y) min Y %.4f, min Z %.4f"
      % (lo[0, "Z"], lo[0, "Y"], lo[1, "Y"], lo[1, "Z"]))
check(lo[0, "Z"] < 0.05 and lo[1, "Y"] < 0.05, "each axis field learns the joint that turns about it")
check(lo[0, "Y"] > 0.8 and lo[1, "Z"] > 0.8, "... and stays stiff at the joint that does not")
check(all(np.isclose(Az[f"cell:BendingStiffness{a}"].min(), 0.01) for a in "YZ"),
      "each axis scaled by its own clamped max (min exactly epsilon)")
edges_z = fetch(learn_z, 1)
check(all(f"BendingStiffness{a}" in edges_z.CellData.keys() for a in "XYZ"), "edge lines carry X/Y/Z too")
check("cell:BendingStiffnessX" not in A, "Anisotropic off: no axis fields")
T.finish()
