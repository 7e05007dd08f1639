"""PaintStiffness: exact hard-edged strokes, a geodesic falloff (flat grid and cylinder), girth,
texture, errors, progress/abort, and a chain into MaterialDeform."""
import builtins

import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()


def values(proxy, name="Stiffness", cells=True):
    out = T.fetch(proxy)
    data = out.CellData if cells else out.PointData
    return out, (np.array(data[name], dtype=float) if name in data.keys() else None)


def run(p, expect, what):
    messages.watch(p)
    p.UpdatePipeline()
    text = messages.take()
    out = T.fetch(p)
    messages.take()
    arrays = [np.array(out.CellData[k], dtype=float) for k in out.CellData.keys()] + \
             [np.array(out.PointData[k], dtype=float) for k in out.PointData.keys()]
    finite = builtins.all(np.isfinite(a).all() for a in arrays)
    ok = builtins.all(e in text for e in expect) and out.GetNumberOfPoints() == 0 and finite
    check(ok, f"{what}: message {expect}" + ("" if ok else f"\n     got: {text.strip()[:500]}"))


# ---- a flat grid: 100 x 100 quads as 20000 triangles on [0, 1]^2
grid = Triangulate(Input=Plane(XResolution=100, YResolution=100, Origin=[0, 0, 0], Point1=[1, 0, 0], Point2=[0, 1, 0]))
g = T.fetch(grid)
X = np.array(g.Points, dtype=float)
C = np.array(g.VTKObject.GetPolys().GetConnectivityArray()).reshape(-1, 3)
centroids = X[C].mean(axis=1)
disc = np.where(np.linalg.norm(centroids[:, :2] - 0.5, axis=1) < 0.1)[0]
ids = [v for c in disc for v in (0, int(c))]

# Existing values to paint over (random, > 0), cell data.
base = T.add_array(grid, "Stiffness", "CELLS", "0.5 + np.random.RandomState(3).rand(n)")
_, before = values(base)

# 1. Hard edge: exactly the selected cells become Value, the others are bit-identical.
hard = simple.PaintStiffness(Input=base, Selection=IDSelectionSource(IDs=ids, FieldType='CELL'))
hard.Value = 7.25
out, after = values(hard)
sel = np.zeros(len(after), bool)
sel[disc] = True
check((after[sel] == 7.25).all(), f"hard edge: the {sel.sum()} selected cells are exactly 7.25")
check((after[~sel] == before[~sel]).all(), "hard edge: every other cell is bit-identical")
check(out.CellData["Stiffness"].dtype == np.float64, "the output array is double")

# Points: the points of the selected cells.
hp = simple.PaintStiffness(Input=grid, Selection=IDSelectionSource(IDs=ids, FieldType='CELL'), Association='Points')
hp.Value = 3.0
_, pv = values(hp, cells=False)
selp = np.zeros(len(X), bool)
selp[np.unique(C[disc])] = True
check((pv[selp] == 3.0).all() and (pv[~selp] == 1.0).all(), "points: the selected cells' points are 3, the rest DefaultValue 1")

# 2. Falloff on the flat grid: monotone in distance, the old value at the falloff distance.
# Exact distance to the union of the selected triangles, at the cell centroids.
def exact_distance_to_cells(points, tri_ids):
    tris = X[C[tri_ids]][:, :, :2]
    best = np.full(len(points), np.inf)
    P = points[:, :2]
    for a, b, c in tris:
        for u, v in ((a, b), (b, c), (c, a)):
            t = np.clip(((P - u) @ (v - u)) / ((v - u) @ (v - u)), 0, 1)
            best = np.minimum(best, np.linalg.norm(P - (u + t[:, None] * (v - u)), axis=1))
    best[tri_ids] = 0
    return best


falloff = 0.25
soft = simple.PaintStiffness(Input=grid, Selection=IDSelectionSource(IDs=ids, FieldType='CELL'))
soft.Value = 10.0
soft.Falloff = falloff
_, s = values(soft)
d = exact_distance_to_cells(centroids, disc)
# smoothstep weight recovered from the values: w = (s - 1) / 9; its distance d_w against the exact one
w = (s - 1.0) / 9.0
ring = (~sel) & (d < falloff * 0.98)
# invert 1 - 3u^2 + 2u^3 = w numerically
us = np.linspace(0, 1, 200001)
ws = 1 - us * us * (3 - 2 * us)
u_of_w = np.interp(w[ring], ws[::-1], us[::-1])
err = np.abs(u_of_w * falloff - d[ring])
order = np.argsort(d[~sel])
sv = s[~sel][order]
inversions = np.sum(np.diff(sv) > 1e-9 + 9.0 * 1.5 / falloff * 2e-3)  # slope x distance tolerance
# A cell's distance is the mean of its points' (its centroid's on the linear interpolant): next to
# the staircase boundary of the selection that interpolation is off by up to ~0.75 edge lengths.
check(err.max() < 0.0075 and err.mean() < 5e-4, f"flat grid: geodesic distance of the falloff vs Euclidean: max error {err.max():.2e} "
      f"({err.max() / falloff * 100:.3f} % of the falloff, {err.mean():.1e} mean) over {ring.sum()} cells")
check(inversions == 0, f"flat grid: values are monotone in the exact distance (within the distance error; {inversions} inversions)")
check((s[(~sel) & (d >= falloff * 1.01)] == 1.0).all(), "flat grid: cells at and beyond the falloff keep the old value exactly")
check((s[sel] == 10.0).all(), "flat grid: the selection has Value")

# 3. The cylinder (geodesic, not Euclidean distance) is measured in the core test
#    Core.PaintDistance.CylinderIsTheUnrolledPlaneNotEuclidean.

# 4. Chained strokes layer (no selection paints everything), modes.
layer = simple.PaintStiffness(Input=hard)
layer.Mode = 'Multiply'
layer.Value = 2.0
_, lv = values(layer)
check(np.array_equal(lv, after * 2.0), "no selection + Multiply: every cell doubled")
mn = simple.PaintStiffness(Input=hard, Mode='Min', Value=1.0)
_, mv = values(mn)
check(np.array_equal(mv, np.minimum(after, 1.0)), "Min mode")

# 5. Girth on a tapering tentacle: stiffness follows the radius.
tent = T.add_array(Triangulate(Input=Cylinder(Resolution=32, Height=1.0, Radius=1.0, Capping=1)), "dummy", "POINTS", "np.ones(n)")
tent.Script += """
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.vtkFiltersSources import vtkCylinderSource
# a tube along y, 60 rings, radius 1 -> 0.15, closed tip, open base
R, A = 60, 32
pts = vtkPoints()
for i in range(R + 1):
    r = 1.0 - 0.85 * i / R
    for j in range(A):
        t = 2 * np.pi * j / A
        pts.InsertNextPoint(r * np.cos(t), 10.0 * i / R, r * np.sin(t))
tip = pts.InsertNextPoint(0, 10.0, 0)
polys = vtkCellArray()
for i in range(R):
    for j in range(A):
        a, b, c, d = i * A + j, i * A + (j + 1) % A, (i + 1) * A + (j + 1) % A, (i + 1) * A + j
        polys.InsertNextCell(3, [a, c, b]); polys.InsertNextCell(3, [a, d, c])
for j in range(A):
    polys.InsertNextCell(3, [tip, R * A + (j + 1) % A, R * A + j])
out.Initialize()
out.SetPoints(pts)
out.SetPolys(polys)
"""
gp = simple.PaintStiffness(Input=tent, Source='Girth', Association='Points', OutputGirth=1)
gp.StiffnessRange = [0.1, 5.0]
to, gv = values(gp, cells=False)
Y = np.array(to.Points, dtype=float)
true_r = np.where(np.arange(len(Y)) < 61 * 32, 1.0 - 0.85 * Y[:, 1] / 10.0, 0.15)
from scipy.stats import spearmanr  # noqa: E402
rho = spearmanr(gv, true_r).correlation
check(rho > 0.9, f"girth: Spearman(stiffness, radius) = {rho:.4f} on the tentacle")
check(gv.min() >= 0.1 - 1e-12 and gv.max() <= 5.0 + 1e-12 and abs(gv.max() - 5.0) < 1e-12, "girth: stiffness spans StiffnessRange")
def girth_computations(proxy):
    proxy.UpdatePropertyInformation()
    return proxy.GetPropertyValue("GirthComputations")


count = girth_computations(gp)
gp.StiffnessRange = [0.2, 5.0]
gp.UpdatePipeline()
check(count == 1 and girth_computations(gp) == count, "girth is cached across StiffnessRange changes")

# 6. Texture: a scalar remapped through a range.
tex = T.add_array(grid, "Ink", "POINTS", "X[:, 0]")
tp = simple.PaintStiffness(Input=tex, Source='Texture', TextureArray=['POINTS', 'Ink'], Association='Points')
tp.TextureRange = [0.0, 1.0]
tp.StiffnessRange = [1.0, 11.0]
_, tv = values(tp, cells=False)
check(np.allclose(tv, 1.0 + 10.0 * X[:, 0], atol=1e-12), "texture: stiffness = 1 + 10 x")

# 7. Chain into MaterialDeform: a stiff painted patch deforms less.
bar = Triangulate(Input=Plane(XResolution=60, YResolution=6, Origin=[0, 0, 0], Point1=[6, 0, 0], Point2=[0, 0.6, 0]))
bg = T.fetch(bar)
BX = np.array(bg.Points, dtype=float)
BC = np.array(bg.VTKObject.GetPolys().GetConnectivityArray()).reshape(-1, 3)
bc = BX[BC].mean(axis=1)
left = [int(i) for i in np.where(bc[:, 0] < 0.3)[0]]
right = [int(i) for i in np.where(bc[:, 0] > 5.7)[0]]
patch = np.where((bc[:, 0] > 2.0) & (bc[:, 0] < 4.0))[0]
anchors = IDSelectionSource(IDs=[v for c in left for v in (0, c)], FieldType='CELL')
anchors2 = IDSelectionSource(IDs=[v for c in right for v in (0, c)], FieldType='CELL')
sel_both = AppendSelections(Input=[anchors, anchors2])


def bending(mesh, painted):
    d = simple.MaterialDeform(Input=mesh, Selection=sel_both)
    if painted:
        d.BendingStiffness = ['CELLS', 'Stiffness']
        d.ShearStiffness = ['CELLS', 'Stiffness']
    d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 90]
    d.PinnedAnchors = [0]
    Y = np.array(T.fetch(d).Points, dtype=float)
    # deformation in the patch: rotation change across it (spread of the edge directions)
    vec = Y[BC[patch]][:, 1] - Y[BC[patch]][:, 0]
    rest = BX[BC[patch]][:, 1] - BX[BC[patch]][:, 0]
    ang = np.arctan2(vec[:, 1], vec[:, 0]) - np.arctan2(rest[:, 1], rest[:, 0])
    ang = (ang + np.pi) % (2 * np.pi) - np.pi
    return ang.max() - ang.min()


stiff = simple.PaintStiffness(Input=bar, Selection=IDSelectionSource(IDs=[v for c in patch for v in (0, int(c))], FieldType='CELL'))
stiff.Value = 100.0
plain = bending(bar, False)
painted = bending(stiff, True)
check(painted < 0.5 * plain, f"PaintStiffness -> MaterialDeform: rotation spread in the patch {plain:.3f} rad unpainted, {painted:.3f} rad painted stiff")

# 8. Errors: clear messages, no output, no NaN.
run(simple.PaintStiffness(Input=grid, Value=0.0), ["Value is 0", "'Stiffness'", "> 0"], "Value 0")
run(simple.PaintStiffness(Input=grid, Value=-2.0), ["Value is -2"], "Value < 0")
bad_assoc = simple.PaintStiffness(Input=grid)
bad_assoc.SMProxy.GetProperty("Association").SetElement(0, 5)
bad_assoc.SMProxy.UpdateVTKObjects()
run(bad_assoc, ["Association 5", "'Stiffness'", "unknown"], "unknown association")
run(simple.PaintStiffness(Input=grid, Selection=IDSelectionSource(IDs=[0, 10 ** 7], FieldType='CELL')),
    ["selects no cell"], "selection of nothing")
run(simple.PaintStiffness(Input=grid, Source='Texture', TextureArray=['POINTS', 'Missing']),
    ["TextureArray 'Missing'", "not in the input"], "missing texture array")
vec = T.add_array(grid, "RGB", "POINTS", "np.ones((n, 3))")
run(simple.PaintStiffness(Input=vec, Source='Texture', TextureArray=['POINTS', 'RGB']),
    ["TextureArray 'RGB'", "3 components"], "texture with 3 components")
nan_tex = T.add_array(grid, "Ink", "CELLS", "np.where(np.arange(n) == 12, np.nan, 0.5)")
run(simple.PaintStiffness(Input=nan_tex, Source='Texture', TextureArray=['CELLS', 'Ink']),
    ["TextureArray 'Ink'", "nan", "cell 12"], "NaN texture value")
nan_old = T.add_array(grid, "Stiffness", "CELLS", "np.where(np.arange(n) == 42, np.nan, 1.0)")
run(simple.PaintStiffness(Input=nan_old), ["Array 'Stiffness'", "nan", "cell 42"], "NaN in the existing array")
neg_old = T.add_array(grid, "Stiffness", "POINTS", "np.where(np.arange(n) == 8, -1.0, 1.0)")
run(simple.PaintStiffness(Input=neg_old, Association='Points'), ["Array 'Stiffness'", "-1", "point 8"], "negative existing value")
nan_val = simple.PaintStiffness(Input=grid)
nan_val.Value = float('nan')
run(nan_val, ["Value is nan"], "NaN Value")
empty = T.add_array(grid, 'x', 'POINTS', "np.ones(n)")
empty.Script += "\nout.Initialize()\n"
run(simple.PaintStiffness(Input=empty), ["input mesh is empty"], "no mesh")
run(simple.PaintStiffness(Input=ExtractEdges(Input=grid)), ["no triangles"], "lines only")

# 9. Progress and abort on long work (a falloff over a big grid).
def big_grid(res):
    return Triangulate(Input=Plane(XResolution=res, YResolution=res))


pg = simple.PaintStiffness(Input=big_grid(400), Selection=IDSelectionSource(IDs=[0, 0], FieldType='CELL'))
pg.Falloff = 10.0
alg = pg.GetClientSideObject()
progress = []
abort_at = [None]


def on_progress(obj, event):
    progress.append(obj.GetProgress())
    if abort_at[0] is not None and obj.GetProgress() >= abort_at[0]:
        obj.SetAbortExecuteAndUpdateTime()


alg.AddObserver("ProgressEvent", on_progress)
pg.UpdatePipeline()
check(len(progress) >= 10 and progress[-1] == 1.0 and builtins.all(b >= a for a, b in zip(progress, progress[1:])),
      f"progress: {len(progress)} monotone events ending at 1")
progress.clear()
abort_at[0] = 0.7
pg.Value = 11.0
pg.UpdatePipeline()
out = T.fetch(pg)
check(out.GetNumberOfPoints() == 0, "abort: empty output")
check(len([p for p in progress if 0.7 < p < 1.0]) <= 1, f"abort: stopped promptly ({len(progress)} events)")
abort_at[0] = None
alg.SetAbortExecute(0)
pg.Value = 12.0
out, av = values(pg)
check(out.GetNumberOfPoints() > 0 and np.isfinite(av).all() and av.max() == 12.0, "the run after an abort completes")

T.finish()
