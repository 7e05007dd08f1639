"""Coincident points are one vertex (MergePoints) in LearnStiffness and PaintStiffness.

Learn: the finger (LearnStiffnessTesting.tube) and 6 poses written twice as OBJ series, indexed
(`f a b c`) and textured (`f a/ta b/tb c/tc` with per-face texture coordinates: ParaView's OBJ
reader then gives every face corner its own point, a triangle soup). Learning on the textured
series equals learning on the indexed one (cell fields, point field through the corner
correspondence, the Edges output); with MergePoints off the soup has no dual edges and learns
bending 1 everywhere (so the comparison can fail). A pose that moves a group's other points far
away still learns from the reference's groups.

Paint: a flat grid cut along the line x = 1.5 (the right side's cells use copies of the points
on the line, appended after the others), a cell selection left of the cut and a falloff that
reaches across: the values right of the cut equal those on the uncut grid (cells and points, a
point selection, Girth on a tube with a seam); with MergePoints off the stroke stops at the cut.
A stroke with a falloff on the textured finger (the soup, numbered differently) equals the one
on the indexed finger.
"""
import os

import numpy as np

import LearnStiffnessTesting as L
import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

check = T.check
messages = T.Messages()
work = L.scratch_dir("real_meshes")


def triangles(out):
    return vtk_to_numpy(out.VTKObject.GetPolys().GetConnectivityArray()).reshape(-1, 3)


def rel(a, b):
    """Max relative difference (denominator >= 1e-300)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b) / np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300))) if a.size else 0.0


# ---------------------------------------------------------------------------------------------
# LearnStiffness on a textured OBJ series
# ---------------------------------------------------------------------------------------------
V, F = L.tube()
# The OBJ reader stores a triangle soup's points as float and an indexed mesh's as double:
# float-exact coordinates read the same both ways.
V = V.astype(np.float32).astype(float)
poses = [P.astype(np.float32).astype(float) for P in L.finger_poses(V, 6, 11)]


def write_obj(path, P, textured):
    with open(path, "w") as f:
        f.write("# MaterialDeformation test mesh\n")
        # float(): repr of a NumPy 2 scalar (Debian 13) is "np.float64(...)", not the number.
        f.writelines(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in P)
        if textured:
            # Per-face texture coordinates: face i corner c uses vt 3 i + c (an atlas of separate
            # triangles), so no corner's (vertex, texture coordinate) pair repeats.
            for i in range(len(F)):
                u, v = (i % 40) / 40.0, (i // 40) / 40.0
                f.write(f"vt {u!r} {v!r}\nvt {u + 0.02!r} {v!r}\nvt {u!r} {v + 0.02!r}\n")
            f.writelines(f"f {a + 1}/{3 * i + 1} {b + 1}/{3 * i + 2} {c + 1}/{3 * i + 3}\n"
                         for i, (a, b, c) in enumerate(F))
        else:
            f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F)
    return path


files = {}
for kind in ("indexed", "textured"):
    t = kind == "textured"
    files[kind] = (write_obj(os.path.join(work, f"{kind}-reference.obj"), V, t),
                   [write_obj(os.path.join(work, f"{kind}-{i:02d}.obj"), P, t) for i, P in enumerate(poses)])

learned = {}
for kind in ("indexed", "textured"):
    reference = OpenDataFile(files[kind][0])
    series = OpenDataFile(files[kind][1])
    learn = simple.LearnStiffness(Input=reference, Poses=[series])
    messages.watch(learn)
    out = T.fetch(learn)
    edges = T.dsa.WrapDataObject(T.sm.Fetch(learn, idx=1))
    learn.UpdatePropertyInformation()
    learned[kind] = dict(learn=learn, reference=reference, out=out, edges=edges,
                         poses=learn.GetPropertyValue("NumberOfPosesLearned"), text=messages.take())
ind, tex = learned["indexed"], learned["textured"]
n_ind, n_tex = ind["out"].GetNumberOfPoints(), tex["out"].GetNumberOfPoints()
check(n_ind == len(V) and n_tex == 3 * len(F) and tex["out"].GetNumberOfCells() == len(F),
      f"the textured OBJ arrives as a triangle soup: {n_tex} points for {len(F)} triangles (indexed: {n_ind})")
check(ind["poses"] == 6 and tex["poses"] == 6, f"6 poses learned from each series ({ind['poses']}, {tex['poses']})")
check("Warning" not in tex["text"] and "Error" not in tex["text"],
      f"no message learning the soup: {tex['text'][:200]!r}")

# The corner correspondence: textured cell i corner c is indexed point F[i, c].
Ft = triangles(tex["out"])
vertex_of = np.empty(n_tex, dtype=np.int64)
vertex_of[Ft.ravel()] = F.ravel()
check(np.array_equal(np.array(tex["out"].Points), V[vertex_of]), "the soup's points are the mesh's, per corner")

for name in ("ShearStiffness", "BendingStiffness"):
    a, b = np.array(ind["out"].CellData[name]), np.array(tex["out"].CellData[name])
    d = rel(a, b)
    check(a.shape == b.shape and d <= 1e-12,
          f"cell {name}: textured = indexed, max relative difference {d:.3g} (<= 1e-12)")
bend = np.array(ind["out"].CellData["BendingStiffness"])
check(bend.min() < 0.05 and (bend < 0.5).mean() > 0.02,
      f"the indexed finger learns soft knuckles (min {bend.min():.4f}, {(bend < 0.5).mean():.1%} of slots < 0.5)")
pb_ind, pb_tex = np.array(ind["out"].PointData["BendingStiffness"]), np.array(tex["out"].PointData["BendingStiffness"])
d = rel(pb_tex, pb_ind[vertex_of])
check(d <= 1e-12, f"point BendingStiffness: every soup point = its vertex's value, max relative difference {d:.3g}")


def edge_table(edges, vertex):
    lines = vtk_to_numpy(edges.VTKObject.GetLines().GetConnectivityArray()).reshape(-1, 2)
    a, b = vertex[lines[:, 0]], vertex[lines[:, 1]]
    keys = np.minimum(a, b) * (len(V) + 1) + np.maximum(a, b)
    order = np.argsort(keys)
    return keys[order], np.array(edges.CellData["BendingStiffness"])[order]


k_ind, e_ind = edge_table(ind["edges"], np.arange(len(V)))
k_tex, e_tex = edge_table(tex["edges"], vertex_of)
check(np.array_equal(k_ind, k_tex) and rel(e_ind, e_tex) <= 1e-12,
      f"Edges output: the soup's {len(k_tex)} welded edges are the indexed {len(k_ind)}, values equal "
      f"(max relative difference {rel(e_ind, e_tex) if len(k_ind) == len(k_tex) else float('nan'):.3g})")

# MergePoints off: no two soup triangles share an edge, so no dual edge and bending 1.
tex["learn"].MergePoints = 0
off = T.fetch(tex["learn"])
bend_off = np.array(off.CellData["BendingStiffness"])
gap = float(np.max(np.abs(bend_off - bend)))
check(np.all(bend_off == 1.0) and gap > 0.9,
      f"MergePoints off: the soup learns bending 1 everywhere, {gap:.4f} from the welded result (> 0.9)")
shear_gap = rel(np.array(off.CellData["ShearStiffness"]), np.array(ind["out"].CellData["ShearStiffness"]))
check(shear_gap <= 1e-12, f"MergePoints off: shear (per face) is unchanged ({shear_gap:.3g})")
tex["learn"].MergePoints = 1
tex["learn"].MergeTolerance = 0.0  # exactly coincident points: the same groups
zero = T.fetch(tex["learn"])
d = rel(np.array(zero.CellData["BendingStiffness"]), bend)
check(d <= 1e-12, f"MergeTolerance 0 (exact duplicates only) learns the same ({d:.3g})")
tex["learn"].MergeTolerance = 1e-6

# A pose that breaks a group apart: every soup point but the first of its group moves by 0.5 in
# pose 2; the pose is read through the reference's groups (first points), so nothing changes.
first_of = np.full(len(V), n_tex)
np.minimum.at(first_of, vertex_of, np.arange(n_tex))
moved = np.arange(n_tex) != first_of[vertex_of]
pose_readers = {}
for kind in ("indexed", "textured"):
    readers = []
    for i in range(6):
        if kind == "textured" and i == 2:
            P = poses[i][vertex_of].copy()
            P[moved] += [0.5, -0.5, 0.25]
            readers.append(XMLPolyDataReader(FileName=[L.write_vtp(os.path.join(work, "broken-pose.vtp"), P, Ft)]))
        else:
            readers.append(OpenDataFile(files[kind][1][i]))
    pose_readers[kind] = readers
broken = simple.LearnStiffness(Input=tex["reference"], Poses=pose_readers["textured"])
connected = simple.LearnStiffness(Input=ind["reference"], Poses=pose_readers["indexed"])
ob, oc = T.fetch(broken), T.fetch(connected)
d = max(rel(np.array(ob.CellData[nm]), np.array(oc.CellData[nm])) for nm in ("ShearStiffness", "BendingStiffness"))
check(moved.sum() == n_tex - len(V) and d <= 1e-12,
      f"a pose moving {moved.sum()} merged points {np.linalg.norm([0.5, -0.5, 0.25]):.2f} away learns from the "
      f"reference's groups ({d:.3g})")
broken.MergePoints = 0
d_off = rel(np.array(T.fetch(broken).CellData["ShearStiffness"]), np.array(oc.CellData["ShearStiffness"]))
check(d_off > 0.1, f"... while without merging those points deform their faces (shear differs by {d_off:.3g})")

# ---------------------------------------------------------------------------------------------
# PaintStiffness across a seam
# ---------------------------------------------------------------------------------------------
NX, NY = 30, 10  # 3 x 1 grid, cells 0.1 wide
Vg, Fg = L.strip(NX, NY)
on_seam = np.nonzero(np.isclose(Vg[:, 0], 1.5))[0]
copy_of = {p: len(Vg) + k for k, p in enumerate(on_seam)}
right = Vg[Fg][:, :, 0].mean(axis=1) > 1.5
Fs = Fg.copy()
for i in np.nonzero(right)[0]:
    Fs[i] = [copy_of.get(int(p), int(p)) for p in Fg[i]]
Vs = np.vstack([Vg, Vg[on_seam]])
welded_file = L.write_vtp(os.path.join(work, "grid.vtp"), Vg, Fg)
seamed_file = L.write_vtp(os.path.join(work, "grid-seamed.vtp"), Vs, Fs)
vertex_s = np.arange(len(Vs))
vertex_s[len(Vg):] = on_seam  # seamed point -> grid point
welded_reader = XMLPolyDataReader(FileName=[welded_file])
seamed_reader = XMLPolyDataReader(FileName=[seamed_file])

# Cells of the column x in [1.2, 1.3] (0.2 left of the cut); the falloff 0.6 reaches x = 1.9.
cent = Vg[Fg].mean(axis=1)
column = np.nonzero((cent[:, 0] > 1.2) & (cent[:, 0] < 1.3))[0]
ids = [v for c in column for v in (0, int(c))]
far = cent[:, 0] > 1.5


def paint(reader, association, selection_ids, field="CELL"):
    p = simple.PaintStiffness(Input=reader, Selection=IDSelectionSource(IDs=selection_ids, FieldType=field))
    p.Association = association
    p.Value = 10.0
    p.Falloff = 0.6
    messages.watch(p)
    return p


beyond = Vs[:, 0] > 1.5 - 1e-12  # seamed points on the right side: the copies and x > 1.5
beyond[on_seam] = False
for association, label in (("Cells", "cell"), ("Points", "point")):
    pw, ps = paint(welded_reader, association, ids), paint(seamed_reader, association, ids)
    if label == "cell":
        vw, vs = np.array(T.fetch(pw).CellData["Stiffness"]), np.array(T.fetch(ps).CellData["Stiffness"])
        w_all, mask = vw, far  # cells: the same numbering
    else:
        vw, vs = np.array(T.fetch(pw).PointData["Stiffness"]), np.array(T.fetch(ps).PointData["Stiffness"])
        w_all, mask = vw[vertex_s], beyond  # seamed point -> its grid point's value
    reached = int(np.sum(w_all[mask] > 1.0))
    d = rel(vs[mask], w_all[mask])
    check(reached > 0 and d <= 1e-9,
          f"{label}s: right of the cut the seamed grid's values equal the uncut grid's (max relative difference "
          f"{d:.3g}; {reached} of its {mask.sum()} {label}s painted, up to {w_all[mask].max():.4f})")
    d = rel(vs, w_all)
    check(d <= 1e-9, f"{label}s: every value equals the uncut grid's ({d:.3g})")
    text = messages.take()
    check("Warning" not in text and "Error" not in text, f"{label}s: no message ({text[:200]!r})")
    ps.MergePoints = 0
    data = T.fetch(ps)
    vo = np.array((data.CellData if label == "cell" else data.PointData)["Stiffness"])
    gap = float(np.max(np.abs(vo[mask] - w_all[mask])))
    check(np.all(vo[mask] == 1.0) and gap > 1.0,
          f"{label}s, MergePoints off: the stroke stops at the cut (all 1 beyond it, up to {gap:.4f} below the "
          f"welded values)")

# A point selection: the seam points by their left ids and the next line of points right of the
# cut select the right-hand column of cells only when the copies are merged.
next_line = np.nonzero(np.isclose(Vg[:, 0], 1.6))[0]
pids = [v for p in np.concatenate([on_seam, next_line]) for v in (0, int(p))]
pw = simple.PaintStiffness(Input=welded_reader, Selection=IDSelectionSource(IDs=pids, FieldType="POINT"))
ps = simple.PaintStiffness(Input=seamed_reader, Selection=IDSelectionSource(IDs=pids, FieldType="POINT"))
for p in (pw, ps):
    p.Value = 10.0
vw, vs = np.array(T.fetch(pw).CellData["Stiffness"]), np.array(T.fetch(ps).CellData["Stiffness"])
painted_w = np.nonzero(vw == 10.0)[0]
check(len(painted_w) == 2 * NY and np.array_equal(vs, vw),
      f"point selection across the cut: {len(painted_w)} cells painted on both grids, equal values")
messages.watch(ps)
ps.MergePoints = 0
off = T.fetch(ps)
text = messages.take()
check("selects no cell" in text and off.GetNumberOfCells() == 0,
      "... MergePoints off: the copies are not selected, so the selection selects no cell (an error)")

# The textured finger (a triangle soup, other point numbering): a stroke around the first knuckle.
knuckle = np.nonzero(np.abs(V[F].mean(axis=1)[:, 0] - 1.0) < 0.05)[0]
kids = [v for c in knuckle for v in (0, int(c))]
strokes = {}
for kind in ("indexed", "textured"):
    p = simple.PaintStiffness(Input=learned[kind]["reference"], Selection=IDSelectionSource(IDs=kids, FieldType="CELL"))
    p.Value = 50.0
    p.Falloff = 0.8
    strokes[kind] = p
si = np.array(T.fetch(strokes["indexed"]).CellData["Stiffness"])
st = np.array(T.fetch(strokes["textured"]).CellData["Stiffness"])
d = rel(st, si)
check(np.sum((si > 1.0) & (si < 50.0)) > 100 and d <= 1e-9,
      f"the textured finger (triangle soup) paints like the indexed one: max relative difference {d:.3g} "
      f"({int(np.sum((si > 1.0) & (si < 50.0)))} cells in the falloff)")
strokes["textured"].MergePoints = 0
so = np.array(T.fetch(strokes["textured"]).CellData["Stiffness"])
check(np.sum((so > 1.0) & (so < 50.0)) == 0 and np.max(np.abs(so - si)) > 10,
      f"... MergePoints off: every soup triangle is its own island, no falloff ({np.max(np.abs(so - si)):.3f} off)")

# Girth across a seam: the finger with its ring line at angle 0 cut open (copies appended).
Vt, Ft2 = L.tube()
ring0 = np.nonzero((np.abs(Vt[:, 2]) < 1e-12) & (Vt[:, 1] > 0.05))[0]
copy_t = {int(p): len(Vt) + k for k, p in enumerate(ring0)}
Fc = Ft2.copy()
for i, tri in enumerate(Ft2):
    pts = Vt[tri]
    if pts[:, 2].min() < -1e-12:  # faces below the cut line (z < 0) use the copies
        Fc[i] = [copy_t.get(int(p), int(p)) for p in tri]
Vc = np.vstack([Vt, Vt[ring0]])
vertex_c = np.arange(len(Vc))
vertex_c[len(Vt):] = ring0
tube_w = XMLPolyDataReader(FileName=[L.write_vtp(os.path.join(work, "tube.vtp"), Vt, Ft2)])
tube_c = XMLPolyDataReader(FileName=[L.write_vtp(os.path.join(work, "tube-cut.vtp"), Vc, Fc)])
girths = []
for reader in (tube_w, tube_c):
    g = simple.PaintStiffness(Input=reader)
    g.Source = "Girth"
    g.Association = "Points"
    g.OutputGirth = 1
    girths.append(g)
gw, gc = (np.array(T.fetch(g).PointData["Girth"]) for g in girths)
d = rel(gc, gw[vertex_c])
check(len(ring0) == L.N_ALONG + 1 and d <= 1e-9,
      f"Girth on the finger cut open along {len(ring0)} points: equals the uncut finger's ({d:.3g}), "
      f"range {gw.min():.4f}..{gw.max():.4f}")
girths[1].MergePoints = 0
go = np.array(T.fetch(girths[1]).PointData["Girth"])
d_off = rel(go, gw[vertex_c])
check(d_off > 1e-3, f"... MergePoints off: the cut changes the girth (max relative difference {d_off:.3g})")
girths[1].MergePoints = 1
girths[1].MergeTolerance = 0.0  # the same groups (exact copies), the same vertex count
gz = np.array(T.fetch(girths[1]).PointData["Girth"])
girths[1].UpdatePropertyInformation()
count = girths[1].GetPropertyValue("GirthComputations")
check(count == 3 and rel(gz, gw[vertex_c]) <= 1e-9,
      f"MergePoints and MergeTolerance are part of the girth cache key ({count} computations for 3 settings)")

T.finish()
