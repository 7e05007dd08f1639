"""Bad input gets a clear message naming the culprit; no crash, no NaN output."""
import builtins

import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()
watched = set()


def run(d, expect, what, expect_output=False):
    if d.GetGlobalIDAsString() not in watched:
        messages.watch(d)
        watched.add(d.GetGlobalIDAsString())
    d.UpdatePipeline()
    text = messages.take()
    out = T.fetch(d)
    messages.take()
    n = out.GetNumberOfPoints()
    finite = n == 0 or np.isfinite(np.array(out.Points, dtype=float)).all()
    ok = builtins.all(e in text for e in expect) and finite and ((n > 0) == expect_output)
    check(ok, f"{what}: message {expect}" + ("" if ok else f"\n     got: {text.strip()[:600]}"))
    return out


mesh = Sphere(ThetaResolution=32, PhiResolution=32)
sel = IDSelectionSource(IDs=[0, 5, 0, 800], FieldType='CELL')

# Empty mesh.
empty = T.add_array(Sphere(ThetaResolution=8, PhiResolution=8), 'x', 'POINTS', "np.ones(n)")
empty.Script += "\nout.Initialize()\n"
run(simple.MaterialDeform(Input=empty, Selection=sel), ["input mesh is empty"], "empty mesh")

# Only lines: no triangles.
lines = ExtractEdges(Input=mesh)
run(simple.MaterialDeform(Input=lines, Selection=sel), ["no triangles"], "lines only")

# No anchors at all.
run(simple.MaterialDeform(Input=mesh), ["No anchors", "AnchorIdArray"], "no anchors")

# A selection of ids beyond the mesh.
run(simple.MaterialDeform(Input=mesh, Selection=IDSelectionSource(IDs=[0, 10 ** 7], FieldType='CELL')),
    ["Selection node 0", "selects no triangles"], "ids beyond the mesh")

# Scale <= 0, zero axis, non-finite angle.
d = simple.MaterialDeform(Input=mesh, Selection=sel)
d.AnchorScales = [1.0, -2.0]
run(d, ["anchor 1", "scale -2"], "negative scale")
d.AnchorScales = [0.0]
run(d, ["anchor 0", "scale 0"], "zero scale")
d.AnchorScales = []
d.AnchorRotations = [0, 0, 0, 30]
run(d, ["anchor 0", "rotation axis is zero"], "zero axis")
d.AnchorRotations = [0, 0, 0, 0]
run(d, [], "zero axis with zero angle is identity", expect_output=True)

# Pinned anchor beyond the anchors given.
d.PinnedAnchors = [5]
run(d, ["PinnedAnchors", "anchor 5 does not exist", "2 anchors"], "pinned anchor out of range")
d.PinnedAnchors = [0]

# More transforms than anchors: a warning, output still produced.
d.AnchorRotations = [0, 0, 1, 10, 0, 0, 1, 20, 0, 0, 1, 30]
run(d, ["More transforms than anchors", "3 rotations"], "extra transforms", expect_output=True)
d.AnchorRotations = []

# Stiffness <= 0, NaN, inf, missing, wrong components.
for code, bad in [("np.where(np.arange(n) == 7, -1.0, 1.0)", "-1"), ("np.where(np.arange(n) == 7, np.nan, 1.0)", "nan"),
                  ("np.where(np.arange(n) == 7, np.inf, 1.0)", "inf"), ("np.where(np.arange(n) == 7, 0.0, 1.0)", "value 0")]:
    s = T.add_array(mesh, 'Stiffness', 'CELLS', code)
    e = simple.MaterialDeform(Input=s, Selection=sel)
    e.ShearStiffness = ['CELLS', 'Stiffness']
    run(e, ["Shear stiffness array 'Stiffness'", "cell 7", bad], f"shear stiffness {bad}")
sp = T.add_array(mesh, 'PointStiffness', 'POINTS', "np.where(np.arange(n) == 3, -5.0, 1.0)")
e = simple.MaterialDeform(Input=sp, Selection=sel)
e.BendingStiffness = ['POINTS', 'PointStiffness']
run(e, ["Bending stiffness array 'PointStiffness'", "point 3", "-5"], "negative point bending stiffness")
v3 = T.add_array(mesh, 'Vec', 'CELLS', "np.ones((n, 2))")
e = simple.MaterialDeform(Input=v3, Selection=sel)
e.ShearStiffness = ['CELLS', 'Vec']
run(e, ["Shear stiffness array 'Vec'", "2 components"], "2-component shear array")

# Quads are triangulated with a warning; output keeps the quads.
plane = Plane(XResolution=20, YResolution=10)
q = simple.MaterialDeform(Input=plane, Selection=IDSelectionSource(IDs=[0, 0, 0, 199], FieldType='CELL'))
q.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 30]
q.PinnedAnchors = [0]
out = run(q, ["200 non-triangle cells", "triangulated"], "quads triangulated", expect_output=True)
check(out.GetNumberOfCells() == 200 and out.VTKObject.GetPolys().IsHomogeneous() == 4, "output keeps the quads")

# A component with no anchor: warning, kept at rest.
two = AppendGeometry(Input=[Sphere(Center=[0, 0, 0]), Sphere(Center=[3, 0, 0])])
c = simple.MaterialDeform(Input=two, Selection=IDSelectionSource(IDs=[0, 3], FieldType='CELL'))
c.AnchorRotations = [0, 0, 1, 40]
c.FreeComponents = 'KeepAtRest'
out = run(c, ["1 connected component with no anchor and no fixed point", "keeps its rest positions"],
          "component without anchor", expect_output=True)
rest = np.array(T.fetch(two).Points, dtype=float)
X = np.array(out.Points, dtype=float)
far = rest[:, 0] > 1.5
check(np.abs(X[far] - rest[far]).max() == 0, "the unanchored component stays at rest")

# Degenerate faces: a warning with count and first cell.
degen = T.add_array(mesh, 'x', 'POINTS', "np.ones(n)")
degen.Script += """
from vtkmodules.vtkCommonDataModel import vtkCellArray
polys = vtkCellArray()
polys.DeepCopy(inp.GetPolys())
polys.InsertNextCell(3, [0, 1, 1])
out.SetPolys(polys)
"""
g = simple.MaterialDeform(Input=degen, Selection=sel)
run(g, ["1 degenerate (zero-area) faces", "cell"], "degenerate face", expect_output=True)

messages.restore()
T.finish()
