"""MaterialDeform on real meshes: MergePoints, FreeComponents and degenerate-only points.

1. Textured OBJ: a torus written twice, indexed (`f a b c`) and textured (`f a/ta b/tb c/tc`
   with per-patch texture coordinates: ParaView's OBJ reader then gives every face corner its
   own point). Both deformed alike (two anchors picked by coordinates as cell-id selections, the
   lower pinned, the upper rotated 30 degrees): every textured point ends where the indexed mesh's
   point at the same rest location does, coincident points end together; MergePoints off lets
   them spread apart.
2. spot.obj (../shared/data/crane, a textured OBJ, 17,568 points for 5,856 faces; skipped with
   exit code 125 when absent), in a subprocess: coincident points stay together, the mesh moves,
   the filter prints at most 10 lines (and, with MergePoints off, its summarised warnings are
   counted: the count can fail).
3. A tube split into 4 patches (each with its own copies of the seam points, a .vtp) deforms like
   the welded tube; MergePoints off opens the seams; copies 1e-8 diag apart still merge, and do
   not with MergeTolerance 0; two vertices 1e-8 diag apart away from the open ends do not merge.
4. FreeComponents: a small sphere 0.1 away from a bent tube's middle follows it rigidly (the rule
   q' + s R (x - q) checked against a numpy re-computation), KeepAtRest leaves it at rest and the
   tube's points bit-identical; an update (a new angle) re-uses the factorizations and the
   sphere follows again.
5. A point used only by a zero-area triangle (a, p, b), p the midpoint of the edge (a, b): no NaN,
   one warning, p at the midpoint of the deformed a and b (MergePoints on and off).
6. A triangle soup of a sphere (.vtp) deforms like the indexed sphere.
7. Warnings are summarised: 5 in one execution print 4 and one "More warnings" line.

Tolerances are fractions of the rest mesh's bounding-box diagonal. ParaView's OBJ reader stores a
split (textured) mesh's points as float and an indexed mesh's as double, and MaterialDeform
writes double points by default (OutputPointsPrecision): the textured OBJ's output is compared at
1e-9, and so are the same points converted to double first.

A ProgrammableFilter run in the builtin session puts numpy's names (any, all, abs, diagonal...)
into this script's globals: builtins are called through `builtins`, helpers have other names.
"""
import builtins
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter  # noqa: E402

check = T.check
messages = T.Messages()
HERE = os.path.dirname(os.path.abspath(__file__))
base = os.environ.get("LEARN_TEST_DIR") or tempfile.gettempdir()
work = tempfile.mkdtemp(prefix="real_meshes_md_", dir=base)
print(f"scratch directory: {work}")


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def points_of(out):
    return np.array(out.Points, dtype=float)


def triangles_of(out):
    return vtk_to_numpy(out.VTKObject.GetPolys().GetConnectivityArray()).reshape(-1, 3).astype(np.int64)


def bbox_diagonal(X):
    return float(np.linalg.norm(X.max(axis=0) - X.min(axis=0)))


def coincident_groups(X):
    """Group index of every point: points with exactly equal coordinates share one."""
    _, inverse = np.unique(X, axis=0, return_inverse=True)
    return inverse.ravel()


def group_spread(Y, groups):
    """Largest bounding-box diagonal of a group's points in Y (0 when every group's points coincide)."""
    k = groups.max() + 1
    lo = np.full((k, 3), np.inf)
    hi = np.full((k, 3), -np.inf)
    np.minimum.at(lo, groups, Y)
    np.maximum.at(hi, groups, Y)
    return float(np.linalg.norm(hi - lo, axis=1).max())


def write_vtp(path, X, F, cell_arrays=None):
    """A .vtp of points X (double) and triangles F, with int cell arrays."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(X, dtype=np.float64), deep=True))
    pd.SetPoints(pts)
    cells = vtkCellArray()
    offsets = numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64), deep=True)
    connectivity = numpy_to_vtkIdTypeArray(np.ascontiguousarray(F, dtype=np.int64).ravel(), deep=True)
    cells.SetData(offsets, connectivity)
    pd.SetPolys(cells)
    for name, values in (cell_arrays or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.int32), deep=True)
        a.SetName(name)
        pd.GetCellData().AddArray(a)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(pd)
    writer.SetDataModeToBinary()
    if not writer.Write():
        raise RuntimeError(f"could not write {path}")
    return path


def id_selection(cells):
    return IDSelectionSource(IDs=[v for c in cells for v in (0, int(c))], FieldType='CELL')


def deform(source, selection=None, **properties):
    d = simple.MaterialDeform(Input=source, Selection=selection) if selection is not None else \
        simple.MaterialDeform(Input=source)
    for key, value in properties.items():
        setattr(d, key, value)
    messages.watch(d)
    return d


def run(d):
    """Output (wrapped) and the messages of this execution."""
    messages.take()
    out = T.fetch(d)
    return out, messages.take()


def anchors_of(d):
    d.UpdatePropertyInformation()
    return d.GetPropertyValue("NumberOfAnchors")


def torus(nu=48, nv=16, R=1.0, r=0.3):
    """A torus standing in the x-z plane (axis y): vertex (i, j) = i * nv + j, float32-exact."""
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    phi, theta = 2 * np.pi * i.ravel() / nu, 2 * np.pi * j.ravel() / nv
    ring = np.stack([np.cos(phi), np.zeros_like(phi), np.sin(phi)], axis=1)
    X = R * ring + r * (np.cos(theta)[:, None] * ring + np.sin(theta)[:, None] * np.array([0.0, 1.0, 0.0]))
    X = X.astype(np.float32).astype(np.float64)
    F, UV = [], []  # UV: per face corner, the (unwrapped) grid corner of its texture coordinate
    for a in range(nu):
        for b in range(nv):
            corners = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)]
            for tri in ((0, 1, 2), (0, 2, 3)):
                F.append([(corners[t][0] % nu) * nv + corners[t][1] % nv for t in tri])
                UV.append([corners[t] for t in tri])
    return X, np.array(F, dtype=np.int64), UV


def tube(na=24, nz=32, radius=0.5, length=4.0):
    """An open tube along z: vertex (i, j) = i * na + j, ring i at z = i * length / nz; the facet
    between angles j and j + 1 faces angle (j + 1/2) 2 pi / na - pi / na, so facet 0 faces +x."""
    i, j = np.meshgrid(np.arange(nz + 1), np.arange(na), indexing="ij")
    angle = 2 * np.pi * j.ravel() / na - np.pi / na
    X = np.stack([radius * np.cos(angle), radius * np.sin(angle), i.ravel() * length / nz], axis=1)
    F, quad = [], []
    for a in range(nz):
        for b in range(na):
            p00, p01 = a * na + b, a * na + (b + 1) % na
            p10, p11 = (a + 1) * na + b, (a + 1) * na + (b + 1) % na
            F += [[p00, p01, p11], [p00, p11, p10]]
            quad += [(a, b), (a, b)]
    return X, np.array(F, dtype=np.int64), np.array(quad)


def closest_on_triangles(x, A, B, C):
    """Barycentric coordinates of the points of triangles (A, B, C) (m by 3 each) closest to x
    (Ericson 5.1.5, vectorized; triangles of positive area)."""
    ab, ac, ap = B - A, C - A, x - A
    bp, cp = x - B, x - C
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        v, w = vb / (va + vb + vc), vc / (va + vb + vc)
        bary = np.stack([1 - v - w, v, w], axis=1)
        # Regions by increasing priority: the last assignment wins, as Ericson's first test does.
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        regions = [((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), np.stack([0 * t, 1 - t, t], 1)),
                   ((vb <= 0) & (d2 >= 0) & (d6 <= 0), np.stack([1 - d2 / (d2 - d6), 0 * d2, d2 / (d2 - d6)], 1)),
                   ((d6 >= 0) & (d5 <= d6), np.tile([0.0, 0.0, 1.0], (len(A), 1))),
                   ((vc <= 0) & (d1 >= 0) & (d3 <= 0), np.stack([1 - d1 / (d1 - d3), d1 / (d1 - d3), 0 * d1], 1)),
                   ((d3 >= 0) & (d4 <= d3), np.tile([0.0, 1.0, 0.0], (len(A), 1))),
                   ((d1 <= 0) & (d2 <= 0), np.tile([1.0, 0.0, 0.0], (len(A), 1)))]
    for mask, value in regions:
        bary[mask] = value[mask]
    return bary


def face_similarity(rest, deformed):
    """s R of a triangle's deformation (rows a, b, c): polar rotation of the affine map of the
    edges and the normal scaled to length sqrt(2 area), s = |det|^(1/3)."""
    def frame(t):
        e1, e2 = t[1] - t[0], t[2] - t[0]
        n = np.cross(e1, e2)
        return np.column_stack([e1, e2, n / np.sqrt(np.linalg.norm(n))])
    D = frame(deformed) @ np.linalg.inv(frame(rest))
    U, S, Vt = np.linalg.svd(D)
    if np.linalg.det(U @ Vt) < 0:
        U[:, 2] = -U[:, 2]
    return np.cbrt(S.prod()) * (U @ Vt)


# ---------------------------------------------------------------------------------------------
# 1. Textured OBJ (torus): one point per (vertex, texture coordinate) pair
# ---------------------------------------------------------------------------------------------
print("--- 1. textured OBJ torus")
Xt, Ft, UVt = torus()
nu, nv = 48, 16
with open(os.path.join(work, "torus-indexed.obj"), "w") as f:
    f.write("# MaterialDeformation TestRealMeshes: torus, indexed\n")
    # float(): repr of a NumPy 2 scalar (Debian 13) is "np.float64(...)", not the number.
    f.writelines(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in Xt)
    f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in Ft)
with open(os.path.join(work, "torus-textured.obj"), "w") as f:
    # Per-patch texture coordinates: a (nu + 1) x (nv + 1) grid with seams where the torus wraps.
    f.write("# MaterialDeformation TestRealMeshes: torus, textured\n")
    # float(): repr of a NumPy 2 scalar (Debian 13) is "np.float64(...)", not the number.
    f.writelines(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in Xt)
    f.writelines(f"vt {a / nu!r} {b / nv!r}\n" for a in range(nu + 1) for b in range(nv + 1))
    f.writelines("f " + " ".join(f"{p + 1}/{a * (nv + 1) + b + 1}" for p, (a, b) in zip(face, uv)) + "\n"
                 for face, uv in zip(Ft, UVt))
indexed_obj = OpenDataFile(os.path.join(work, "torus-indexed.obj"))
textured_obj = OpenDataFile(os.path.join(work, "torus-textured.obj"))
rest_ind, rest_tex = T.fetch(indexed_obj), T.fetch(textured_obj)
Ri, Rt = points_of(rest_ind), points_of(rest_tex)
Fi, Ftx = triangles_of(rest_ind), triangles_of(rest_tex)
check(len(Rt) > len(Ri) and rest_tex.GetNumberOfCells() == rest_ind.GetNumberOfCells() == len(Ft),
      f"the textured OBJ arrives with more points: {len(Rt)} against {len(Ri)} indexed, {len(Ft)} cells each")
print(f"     point types: indexed {rest_ind.VTKObject.GetPoints().GetData().GetDataTypeAsString()}, "
      f"textured {rest_tex.VTKObject.GetPoints().GetData().GetDataTypeAsString()}")
# The correspondence: textured cell i corner c is at the rest location of indexed cell i corner c.
match = np.empty(len(Rt), dtype=np.int64)
match[Ftx.ravel()] = Fi.ravel()
check(np.array_equal(Rt, Ri[match]), "every textured point is at the rest location of its indexed corner")
diag1 = bbox_diagonal(Ri)

# Anchors by coordinates, as cell ids: the lowest and highest 15% of the height (cell centroids).
centroid_z = Ri[Fi].mean(axis=1)[:, 2]
zlo, zhi = Ri[:, 2].min(), Ri[:, 2].max()
lower = np.nonzero(centroid_z < zlo + 0.15 * (zhi - zlo))[0]
upper = np.nonzero(centroid_z > zhi - 0.15 * (zhi - zlo))[0]
anchors1 = AppendSelections(Input=[id_selection(lower), id_selection(upper)])
common = dict(PinnedAnchors=[0], AnchorRotations=[0, 0, 0, 0, 0, 1, 0, 30])
d_ind = deform(indexed_obj, anchors1, **common)
d_tex = deform(textured_obj, anchors1, **common)
out_ind, text_ind = run(d_ind)
out_tex, text_tex = run(d_tex)
Yi, Yt = points_of(out_ind), points_of(out_tex)
check(anchors_of(d_ind) == 2 and anchors_of(d_tex) == 2,
      f"2 anchors in both ({len(lower)} and {len(upper)} cells): {anchors_of(d_ind)}, {anchors_of(d_tex)}")
check("Error" not in text_tex and "Error" not in text_ind, f"no error (textured messages: {text_tex.strip()!r})")
moved = float(np.linalg.norm(Yi - Ri, axis=1).max())
check(moved > 1e-2 * diag1, f"the torus moves: max displacement {moved / diag1:.3g} diag (> 1e-2)")
# The textured input is float; the output is double (OutputPointsPrecision's default), so it
# equals the indexed result at the same rest location to 1e-9 of the diagonal.
gap = float(np.linalg.norm(Yt - Yi[match], axis=1).max())
check(out_tex.VTKObject.GetPoints().GetDataType() == 11 and gap <= 1e-9 * diag1,
      f"textured (float input, double output) = indexed result at the same rest location: max {gap / diag1:.3g} "
      f"diag (<= 1e-9)")
d_same = deform(textured_obj, anchors1, OutputPointsPrecision="Same as input", **common)
out_same, _ = run(d_same)
# The input's type: float from VTK 9.2's OBJ reader (ParaView 5.11, Debian 12), double from VTK
# 9.3's (ParaView 5.13, Debian 13).
in_type = rest_tex.VTKObject.GetPoints().GetDataType()
check(out_same.VTKObject.GetPoints().GetDataType() == in_type,
      f"OutputPointsPrecision 'Same as input' keeps the input's points type ({'float' if in_type == 10 else 'double'})")
groups1 = coincident_groups(Rt)
spread = group_spread(Yt, groups1)
check(spread <= 1e-12 * diag1,
      f"coincident rest points end at identical positions: max spread {spread / diag1:.3g} diag "
                               f"({groups1.max() + 1} groups of {len(Rt)} points)")
# The same textured points in double: equal to 1e-9 of the diagonal.
as_double = ProgrammableFilter(Input=textured_obj)
as_double.Script = """
from vtkmodules.vtkCommonCore import vtkPoints
inp = self.GetPolyDataInput()
out = self.GetPolyDataOutput()
out.ShallowCopy(inp)
pts = vtkPoints()
pts.SetDataTypeToDouble()
pts.DeepCopy(inp.GetPoints())
out.SetPoints(pts)
"""
d_dbl = deform(as_double, anchors1, **common)
out_dbl, text_dbl = run(d_dbl)
Yd = points_of(out_dbl)
gap_double = float(np.linalg.norm(Yd - Yi[match], axis=1).max())
check(out_dbl.VTKObject.GetPoints().GetDataType() == 11 and gap_double <= 1e-9 * diag1,
      f"textured in double = indexed result at the same rest location: max {gap_double / diag1:.3g} diag (<= 1e-9)")
spread_d = group_spread(Yd, groups1)
check(spread_d <= 1e-12 * diag1, f"textured in double: coincident points' max spread {spread_d / diag1:.3g} diag")
# MergePoints off: the soup's points move apart.
d_tex.MergePoints = 0
out_off, text_off = run(d_tex)
Yo = points_of(out_off)
spread_off = group_spread(Yo, groups1)
differs = float(np.linalg.norm(Yo - Yi[match], axis=1).max())
check(spread_off > 1e-3 * diag1 and np.isfinite(Yo).all(),
      f"MergePoints off: coincident points spread apart by {spread_off / diag1:.3g} diag (> 1e-3); "
      f"{differs / diag1:.3g} diag from the indexed result ({anchors_of(d_tex)} anchors)")
print(f"     MergePoints off messages: {text_off.strip()[:300]!r}")
d_tex.MergePoints = 1

# ---------------------------------------------------------------------------------------------
# 2. spot.obj (Keenan Crane's cow), in a subprocess that counts the printed lines
# ---------------------------------------------------------------------------------------------
print("--- 2. spot.obj")
spot = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "crane", "spot.obj"))
spot_skipped = not os.path.isfile(spot)
if spot_skipped:
    print(f"SKIP: {spot} is absent (the spot.obj part; the other parts still run)")
else:
    pvpython = (os.environ.get("PVPYTHON") or shutil.which("pvpython")
                or os.path.join(os.path.dirname(sys.executable), "pvpython"))
    plugin = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1].endswith(".so") else ""
    script = os.path.join(work, "spot_deform.py")
    result = os.path.join(work, "spot_result_%s.npz")
    with open(script, "w") as f:
        f.write(f"""
import os
import sys
sys.path.insert(0, {HERE!r})
import numpy as np
import MaterialDeformTesting as T
simple = T.load_plugin()
from paraview.simple import OpenDataFile
reader = OpenDataFile({spot!r})
# Anchors by height (y): the lowest 15% pinned, the top 20% rotated 30 degrees about x.
anchored = T.add_array(reader, "AnchorId", "CELLS",
    "(lambda h, y: np.where(h < y.min() + 0.15 * (y.max() - y.min()), 0,"
    " np.where(h > y.max() - 0.2 * (y.max() - y.min()), 1, -1)))(X[C].mean(axis=1)[:, 1], X[:, 1])", dtype="int32")
d = simple.MaterialDeform(Input=anchored)
merge = int(os.environ["TRM_SPOT_MERGE"])
d.MergePoints = merge
d.PinnedAnchors = [0]
d.AnchorRotations = [0, 0, 0, 0, 1, 0, 0, 30]
rest = T.fetch(reader)
out = T.fetch(d)
d.UpdatePropertyInformation()
np.savez({result!r} % merge, rest=np.array(rest.Points, dtype=float), out=np.array(out.Points, dtype=float),
         anchor=np.array(out.CellData["AnchorId"]), anchors=d.GetPropertyValue("NumberOfAnchors"))
print("TRM-SPOT: done", rest.GetNumberOfPoints(), "points", rest.GetNumberOfCells(), "cells")
""")
    def spot_run(merge):
        """The subprocess's non-empty output lines that are not its own prints."""
        proc = subprocess.run([pvpython, "--force-offscreen-rendering", script] + ([plugin] if plugin else []),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300,
                              env=dict(os.environ, TRM_SPOT_MERGE=str(merge)))
        lines = [re.sub(r"\x1b\[[0-9;]*m", "", line) for line in proc.stdout.splitlines() if line.strip()]
        print(f"     subprocess output (MergePoints {merge}, exit code {proc.returncode}):\n" +
              "\n".join("     | " + line[:200] for line in lines))
        check(proc.returncode == 0 and os.path.isfile(result % merge),
              f"the spot subprocess ran (MergePoints {merge}, exit code {proc.returncode})")
        return [line for line in lines if not line.startswith("TRM-SPOT:")]
    filter_lines = spot_run(1)
    check(len(filter_lines) <= 10, f"the filter printed {len(filter_lines)} message lines on spot.obj (<= 10)")
    # The counter sees the filter's messages: MergePoints off makes 5,856 separate triangles, most
    # of them components without an anchor (summarised warnings).
    soup_lines = spot_run(0)
    check(0 < len(soup_lines) <= 10 and builtins.any("follow the anchored surface" in line for line in soup_lines),
          f"spot with MergePoints off: {len(soup_lines)} message lines, counted (> 0, <= 10), "
          f"naming the components that follow")
    result = result % 1
    if os.path.isfile(result):
        r = np.load(result)
        Rs, Ys = r["rest"], r["out"]
        diag2 = bbox_diagonal(Rs)
        groups2 = coincident_groups(Rs)
        spread2 = group_spread(Ys, groups2)
        moved2 = float(np.linalg.norm(Ys - Rs, axis=1).max())
        counts = np.bincount(r["anchor"] + 1)
        print(f"     spot: {len(Rs)} points in {groups2.max() + 1} rest locations, {len(r['anchor'])} cells, "
              f"{int(r['anchors'])} anchors ({counts[1]} pinned cells, {counts[2]} rotated cells)")
        check(len(Rs) > groups2.max() + 1 and int(r["anchors"]) == 2,
              f"spot arrives split ({len(Rs)} points, {groups2.max() + 1} locations) and has 2 anchors")
        check(np.isfinite(Ys).all() and spread2 <= 1e-9 * diag2,
              f"spot: coincident rest points end at most {spread2 / diag2:.3g} diag apart (<= 1e-9)")
        check(moved2 > 1e-3 * diag2, f"spot moved: max displacement {moved2 / diag2:.3g} diag (> 1e-3)")

# ---------------------------------------------------------------------------------------------
# 3. A tube split into 4 patches (duplicated seam points), .vtp
# ---------------------------------------------------------------------------------------------
print("--- 3. split patches")
Xw, Fw, quad = tube()
na, nz = 24, 32
anchor_w = np.where(quad[:, 0] < 2, 0, np.where(quad[:, 0] >= nz - 2, 1, -1))
patch = (quad[:, 0] >= nz // 2) * 2 + (quad[:, 1] >= na // 2)
order = np.argsort(patch, kind="stable")  # cells grouped by patch, in both files
Fw, anchor_w, patch = Fw[order], anchor_w[order], patch[order]
rng = np.random.default_rng(7)
Xs, Fs, vertex_of = [], np.empty_like(Fw), []
for k in range(4):
    cells = np.nonzero(patch == k)[0]
    used = np.unique(Fw[cells])
    used = used[rng.permutation(len(used))]  # each patch's own copies, in its own order
    local = {v: len(vertex_of) + i for i, v in enumerate(used)}
    Fs[cells] = np.vectorize(local.get)(Fw[cells])
    vertex_of += list(used)
    Xs.append(Xw[used])
Xs, vertex_of = np.concatenate(Xs), np.array(vertex_of)
welded = OpenDataFile(write_vtp(os.path.join(work, "tube-welded.vtp"), Xw, Fw, {"AnchorId": anchor_w}))
split_tube = OpenDataFile(write_vtp(os.path.join(work, "tube-split.vtp"), Xs, Fs, {"AnchorId": anchor_w}))
diag3 = bbox_diagonal(Xw)
tube_props = dict(PinnedAnchors=[0], AnchorRotations=[0, 0, 0, 0, 1, 0, 0, 30])
d_w = deform(welded, **tube_props)
d_s = deform(split_tube, **tube_props)
(out_w, text_w), (out_s, text_s) = run(d_w), run(d_s)
Yw, Ysp = points_of(out_w), points_of(out_s)
print(f"     {len(Xs)} split points ({len(Xs) - len(Xw)} seam copies) for {len(Xw)} welded")
gap3 = float(np.linalg.norm(Ysp - Yw[vertex_of], axis=1).max())
moved3 = float(np.linalg.norm(Yw - Xw, axis=1).max())
check(moved3 > 1e-2 * diag3, f"the tube bends: max displacement {moved3 / diag3:.3g} diag")
check(gap3 <= 1e-9 * diag3, f"split patches = welded tube at every point: max {gap3 / diag3:.3g} diag (<= 1e-9)")
check("Warning" not in text_s and "Error" not in text_s, f"no message on the split tube: {text_s.strip()[:300]!r}")
d_s.MergePoints = 0
out_s0, text_s0 = run(d_s)
groups3 = coincident_groups(Xs)
open3 = group_spread(points_of(out_s0), groups3)
check(open3 > 1e-3 * diag3 and np.isfinite(points_of(out_s0)).all(),
      f"MergePoints off: the seams open by {open3 / diag3:.3g} diag (> 1e-3)")
print(f"     MergePoints off messages: {text_s0.strip()[:400]!r}")
# MergeTolerance: seam copies moved by 1e-8 diag (within the default 1e-6) still merge, into the
# position of each group's lowest-numbered point; tolerance 0 merges exact duplicates only.
first_copy = np.full(groups3.max() + 1, len(Xs))
np.minimum.at(first_copy, groups3, np.arange(len(Xs)))
later = first_copy[groups3] != np.arange(len(Xs))
Xn = Xs.copy()
Xn[later] += 1e-8 * diag3 / np.sqrt(3)
near = OpenDataFile(write_vtp(os.path.join(work, "tube-split-near.vtp"), Xn, Fs, {"AnchorId": anchor_w}))
d_n = deform(near, **tube_props)
out_n, _ = run(d_n)
Yn = points_of(out_n)
spread_n, gap_n = group_spread(Yn, groups3), float(np.linalg.norm(Yn - Yw[vertex_of], axis=1).max())
# The moved copies are the later ones: each vertex is still at its welded rest position.
check(spread_n == 0 and gap_n <= 1e-9 * diag3,
      f"seam copies 1e-8 diag apart merge: spread {spread_n / diag3:.3g} diag, {gap_n / diag3:.3g} diag from the "
      f"welded tube (<= 1e-9)")
d_n.MergeTolerance = 0.0
out_n0, _ = run(d_n)
spread_n0 = group_spread(points_of(out_n0), groups3)
check(spread_n0 > 1e-3 * diag3,
      f"MergeTolerance 0: those copies do not merge, the seams open by {spread_n0 / diag3:.3g} diag")
# Only open edges take part in the tolerance pass: on the welded (indexed) tube, a vertex moved
# to 1e-8 diag of its neighbour along the tube (both far from the open ends) stays its own vertex,
# so the result equals MergePoints off (joining them would drop their two triangles, with a
# warning, and change the result).
ring, step = na * (nz // 2), na  # vertex (nz/2, 0) and its neighbour one ring further
Xc = Xw.copy()
gap_dir = Xc[ring + step] - Xc[ring]
Xc[ring] = Xc[ring + step] - 1e-8 * diag3 * gap_dir / np.linalg.norm(gap_dir)
close = OpenDataFile(write_vtp(os.path.join(work, "tube-close-vertices.vtp"), Xc, Fw, {"AnchorId": anchor_w}))
d_c = deform(close, **tube_props)
out_c, text_c = run(d_c)
d_c.MergePoints = 0
out_c0, _ = run(d_c)
Yc, Yc0 = points_of(out_c), points_of(out_c0)
gap_c = float(np.linalg.norm(Yc - Yc0, axis=1).max())
apart_c = float(np.linalg.norm(Yc[ring] - Yc[ring + step]))
check(gap_c <= 1e-12 * diag3 and apart_c > 0 and "Warning" not in text_c,
      f"two vertices 1e-8 diag apart on a closed part stay apart: {gap_c / diag3:.3g} diag from MergePoints off "
      f"(<= 1e-12), {apart_c / diag3:.3g} diag apart after the deformation, messages {text_c.strip()[:200]!r}")

# ---------------------------------------------------------------------------------------------
# 4. FreeComponents: a small sphere next to a bent tube
# ---------------------------------------------------------------------------------------------
print("--- 4. FreeComponents")
Xb, Fb, quad_b = tube()
anchor_b = np.where(quad_b[:, 0] < 2, 0, np.where(quad_b[:, 0] >= nz - 2, 1, -1))
facet = 0.5 * np.cos(np.pi / na)  # distance of the facet facing +x from the axis
rho, gap = 0.2, 0.1
center = np.array([facet + gap + rho, 0.013, 2.037])  # a generic spot: the closest point is inside a triangle
# A UV sphere with its poles on the x axis: the pole -x is its unique point closest to the tube.
nt, nph = 10, 16
t = np.pi * np.arange(1, nt) / nt
p = 2 * np.pi * np.arange(nph) / nph
T_, P_ = np.meshgrid(t, p, indexing="ij")
Xp = np.concatenate([[[-1.0, 0.0, 0.0]],
                     np.stack([-np.cos(T_.ravel()), np.sin(T_.ravel()) * np.cos(P_.ravel()),
                               np.sin(T_.ravel()) * np.sin(P_.ravel())], axis=1),
                     [[1.0, 0.0, 0.0]]]) * rho + center
Fp = []
ring = lambda a, b: 1 + a * nph + b % nph  # noqa: E731
for b in range(nph):
    Fp.append([0, ring(0, b + 1), ring(0, b)])
    Fp.append([len(Xp) - 1, ring(nt - 2, b), ring(nt - 2, b + 1)])
for a in range(nt - 2):
    for b in range(nph):
        Fp += [[ring(a, b), ring(a, b + 1), ring(a + 1, b + 1)], [ring(a, b), ring(a + 1, b + 1), ring(a + 1, b)]]
Fp = np.array(Fp) + len(Xb)
X4 = np.concatenate([Xb, Xp])
F4 = np.concatenate([Fb, Fp])
body = np.arange(len(X4)) < len(Xb)
part = ~body
pair = OpenDataFile(write_vtp(os.path.join(work, "tube-and-sphere.vtp"), X4, F4,
                              {"AnchorId": np.concatenate([anchor_b, -np.ones(len(Fp), dtype=int)])}))
diag4 = bbox_diagonal(X4)
d_f = deform(pair, **tube_props)
out_f, text_f = run(d_f)
Yf = points_of(out_f)
moved4 = float(np.linalg.norm(Yf[part] - X4[part], axis=1).min())
check(np.isfinite(Yf).all() and moved4 > 1e-2 * diag4,
      f"Follow: every point of the sphere moved with the tube's middle, by >= {moved4 / diag4:.3g} diag (> 1e-2)")
# Rigid up to one scale: |d' - s d| over all pairs.
P0, P1 = X4[part], Yf[part]
D0 = np.linalg.norm(P0[:, None] - P0[None], axis=2)
D1 = np.linalg.norm(P1[:, None] - P1[None], axis=2)
s = D1[0, -1] / D0[0, -1]  # the two poles
rigid = float(np.abs(D1 - s * D0).max())
check(rigid <= 1e-9 * diag4, f"Follow: the sphere's {len(P0) * (len(P0) - 1) // 2} pairwise distances are s d "
                             f"(s = {s:.9f}) to {rigid / diag4:.3g} diag (<= 1e-9)")
# The attachment: the sphere's point closest to the tube (the pole), its closest tube point q on
# face f; the rule x' = q' + s R (x - q) with s R from f's deformation.
A, B, C = (X4[Fb[:, c]] for c in range(3))
best = (np.inf, -1, -1, None)
for v in np.nonzero(part)[0]:
    w = closest_on_triangles(X4[v], A, B, C)
    q = w[:, :1] * A + w[:, 1:2] * B + w[:, 2:] * C
    dist = np.linalg.norm(q - X4[v], axis=1)
    f = int(np.argmin(dist))
    if dist[f] < best[0]:
        best = (dist[f], v, f, w[f])
dist0, x0, f0, w0 = best
bary_ok = bool(w0.min() > 1e-3)
print(f"     closest sphere point {x0} (the pole is {len(Xb)}), {dist0:.6f} from face {f0} at barycentric {w0}")
check(x0 == len(Xb) and bary_ok and np.abs(dist0 - gap) < 1e-12,
      f"the attachment is well defined: the pole, {dist0:.12f} from the inside of one face")
q0 = w0 @ X4[Fb[f0]]
q1 = w0 @ Yf[Fb[f0]]
sR = face_similarity(X4[Fb[f0]], Yf[Fb[f0]])
predicted = q1 + (X4[part] - q0) @ sR.T
rule = float(np.linalg.norm(predicted - Yf[part], axis=1).max())
check(rule <= 1e-9 * diag4, f"Follow: every sphere point is at q' + s R (x - q) of face {f0} "
                            f"(s = {np.cbrt(np.linalg.det(sR)):.9f}) to {rule / diag4:.3g} diag (<= 1e-9)")
attach = np.abs(np.linalg.norm(Yf[x0] - q1) - s * dist0)
check(attach <= 1e-9 * diag4, f"Follow: the pole stays s * {gap} from the deformed q: off by {attach / diag4:.3g} diag")
n_follow = text_f.count("follows the anchored surface")
check(n_follow == 1, f"Follow: one warning says the sphere follows the anchored surface ({n_follow}): "
                     f"{text_f.strip()[:300]!r}")
# An update (only the rotation changes): the same factorizations, the sphere follows again.
d_f.UpdatePropertyInformation()
count0 = d_f.GetPropertyValue("FactorizationCount")
d_f.AnchorRotations = [0, 0, 0, 0, 1, 0, 0, 45]
out_u, _ = run(d_f)
d_f.UpdatePropertyInformation()
count1 = d_f.GetPropertyValue("FactorizationCount")
Yu = points_of(out_u)
predicted_u = w0 @ Yu[Fb[f0]] + (X4[part] - q0) @ face_similarity(X4[Fb[f0]], Yu[Fb[f0]]).T
rule_u = float(np.linalg.norm(predicted_u - Yu[part], axis=1).max())
check(count1 == count0 and rule_u <= 1e-9 * diag4 and np.abs(Yu - Yf).max() > 1e-2 * diag4,
      f"Follow on an update (45 degrees, factorizations {count0} -> {count1}): the rule holds to "
      f"{rule_u / diag4:.3g} diag")
d_f.AnchorRotations = tube_props["AnchorRotations"]
d_f.FreeComponents = 'KeepAtRest'
out_k, text_k = run(d_f)
Yk = points_of(out_k)
check(np.array_equal(Yk[part], X4[part]),
      f"KeepAtRest: the sphere stays exactly at rest (max {np.abs(Yk[part] - X4[part]).max():.3g})")
body_diff = float(np.abs(Yk[body] - Yf[body]).max())
check(np.array_equal(Yk[body], Yf[body]),
      f"KeepAtRest: the tube's points are bit-identical to the Follow run's (max difference {body_diff:.3g})")
print(f"     KeepAtRest messages: {text_k.strip()[:300]!r}")
only_tube = OpenDataFile(write_vtp(os.path.join(work, "tube-alone.vtp"), Xb, Fb, {"AnchorId": anchor_b}))
out_alone, _ = run(deform(only_tube, **tube_props))
alone = float(np.abs(points_of(out_alone) - Yf[body]).max())
check(alone <= 1e-12 * diag4, f"the tube with the sphere = the tube alone: max {alone / diag4:.3g} diag")

# ---------------------------------------------------------------------------------------------
# 5. A point only on a zero-area triangle
# ---------------------------------------------------------------------------------------------
print("--- 5. degenerate-only point")
nx = 20
gx, gy = np.meshgrid(np.arange(nx + 1) * 0.5, [0.0, 1.0], indexing="ij")
X5 = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)  # vertex (i, j) = 2 i + j
F5 = []
for i in range(nx):
    F5 += [[2 * i, 2 * i + 2, 2 * i + 3], [2 * i, 2 * i + 3, 2 * i + 1]]
a5, b5 = 2 * 10, 2 * 11  # the bottom edge (5, 0, 0) - (5.5, 0, 0)
p5 = len(X5)
X5 = np.concatenate([X5, [(X5[a5] + X5[b5]) / 2]])
F5 = np.array(F5 + [[a5, p5, b5]])
strip = OpenDataFile(write_vtp(os.path.join(work, "strip-degenerate.vtp"), X5, F5))
diag5 = bbox_diagonal(X5)
results5 = {}
for merge in (1, 0):
    ends = AppendSelections(Input=[id_selection([0, 1]), id_selection([2 * nx - 2, 2 * nx - 1])])
    d5 = deform(strip, ends, PinnedAnchors=[0], AnchorRotations=[0, 0, 0, 0, 0, 1, 0, 30], MergePoints=merge)
    out5, text5 = run(d5)
    Y5 = points_of(out5)
    results5[merge] = Y5
    lines5 = [line for line in text5.splitlines()
              if "lie only on degenerate" in line or "lies only on degenerate" in line]
    mid = float(np.linalg.norm(Y5[p5] - (Y5[a5] + Y5[b5]) / 2))
    moved5 = float(np.linalg.norm(Y5 - X5, axis=1).max())
    check(np.isfinite(Y5).all() and out5.GetNumberOfPoints() == len(X5) and moved5 > 1e-2 * diag5,
          f"MergePoints {merge}: no NaN, {out5.GetNumberOfPoints()} points, the strip moved {moved5 / diag5:.3g} diag")
    check(len(lines5) == 1 and text5.count("only on degenerate") == 1,
          f"MergePoints {merge}: one warning line says the point lies only on degenerate faces "
          f"({len(lines5)}): {text5.strip()[:400]!r}")
    check(mid <= 1e-9 * diag5, f"MergePoints {merge}: p is at the midpoint of the deformed a and b "
                               f"to {mid / diag5:.3g} diag (<= 1e-9)")
same5 = float(np.abs(results5[1] - results5[0]).max())
check(same5 <= 1e-12 * diag5,
      f"MergePoints on and off give the same strip (nothing to merge): max {same5 / diag5:.3g} diag")

# ---------------------------------------------------------------------------------------------
# 6. A triangle soup of a sphere
# ---------------------------------------------------------------------------------------------
print("--- 6. sphere soup")
sphere = T.fetch(Sphere(ThetaResolution=32, PhiResolution=32))
X6, F6 = points_of(sphere), triangles_of(sphere)
indexed6 = OpenDataFile(write_vtp(os.path.join(work, "sphere-indexed.vtp"), X6, F6))
soup6 = OpenDataFile(write_vtp(os.path.join(work, "sphere-soup.vtp"), X6[F6.ravel()],
                               np.arange(3 * len(F6)).reshape(-1, 3)))
diag6 = bbox_diagonal(X6)
cz = X6[F6].mean(axis=1)[:, 2]
caps = AppendSelections(Input=[id_selection(np.nonzero(cz < -0.35)[0]), id_selection(np.nonzero(cz > 0.35)[0])])
sphere_props = dict(PinnedAnchors=[0], AnchorRotations=[0, 0, 0, 0, 1, 0, 0, 30])
d6i, d6s = deform(indexed6, caps, **sphere_props), deform(soup6, caps, **sphere_props)
(out6i, _), (out6s, text6s) = run(d6i), run(d6s)
Y6i, Y6s = points_of(out6i), points_of(out6s)
gap6 = float(np.linalg.norm(Y6s - Y6i[F6.ravel()], axis=1).max())
moved6 = float(np.linalg.norm(Y6i - X6, axis=1).max())
check(anchors_of(d6i) == 2 and anchors_of(d6s) == 2 and moved6 > 1e-2 * diag6,
      f"the sphere has 2 anchors in both ({anchors_of(d6i)}, {anchors_of(d6s)}) and moves {moved6 / diag6:.3g} diag")
check(gap6 <= 1e-9 * diag6, f"the sphere soup ({len(Y6s)} points) = the indexed sphere ({len(Y6i)}): "
                            f"max {gap6 / diag6:.3g} diag (<= 1e-9)")
check("Warning" not in text6s and "Error" not in text6s, f"no message on the soup: {text6s.strip()[:300]!r}")
d6s.MergePoints = 0
out6o, _ = run(d6s)
spread6 = group_spread(points_of(out6o), coincident_groups(X6[F6.ravel()]))
check(spread6 > 1e-3 * diag6,
      f"MergePoints off: the soup's corners spread apart by {spread6 / diag6:.3g} diag (> 1e-3)")

# ---------------------------------------------------------------------------------------------
# 7. Summarised warnings: at most 4 per execution, then one "More warnings" line
# ---------------------------------------------------------------------------------------------
print("--- 7. summarised warnings")
# The degenerate strip of part 5 with an id beyond the cells, an overlapping third node and a
# transform too many: 5 warnings.
noisy = AppendSelections(Input=[id_selection([0, 1, 10 ** 6]), id_selection([2 * nx - 2, 2 * nx - 1]),
                                id_selection([0])])
d7 = deform(strip, noisy, PinnedAnchors=[0], AnchorRotations=[0, 0, 0, 0, 0, 1, 0, 30, 0, 0, 1, 10])
out7, text7 = run(d7)
events = [e for e in text7.split("WarningEvent: ")[1:]]
shown = [e for e in events if "More warnings" not in e]
more = [e for e in events if "More warnings" in e]
print("     warnings:\n" + "\n".join("     | " + e.strip().splitlines()[-1][:160] for e in events))
check(len(shown) == 4 and len(more) == 1 and events[-1] is more[0] and "Error" not in text7,
      f"5 warnings in one execution print 4 and one 'More warnings' line ({len(shown)} + {len(more)})")
check(np.isfinite(points_of(out7)).all() and anchors_of(d7) == 2, "and the output is produced (2 anchors, finite)")
d7.AnchorRotations = [0, 0, 0, 0, 0, 1, 0, 20, 0, 0, 1, 10]
_, text7b = run(d7)
print(f"     the update's messages: {text7b.strip()[:300]!r}")
check("More warnings" not in text7b and text7b.count("WarningEvent") >= 1,
      f"an update counts afresh: {text7b.count('WarningEvent')} warnings, no 'More warnings' line")

messages.restore()
if not os.environ.get("LEARN_TEST_DIR") and not T.failures:
    shutil.rmtree(work, ignore_errors=True)  # kept on failure, to look at
if spot_skipped and not T.failures:
    print("SKIP: spot.obj is absent; every other check passed")
    sys.exit(125)
T.finish()
