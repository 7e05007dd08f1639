"""Writes the hostile-input corpus of TestHostileInputs.py into Testing/Hostile/data.

Run with pvpython (or any Python with the vtk modules and numpy):

    pvpython Testing/Hostile/make_corpus.py [output directory]

Every mesh is small (a tube of 12 x 8 quads split into 192 triangles, or a variant of it) so
that the whole corpus stays a few hundred kB. The .vtp files are binary XML (appended XML
written by Debian's VTK does not read back, vtk/vtk#19258); a few are legacy .vtk.
The generated files are committed; rerun the script only when a case changes.
"""
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")

AROUND, ALONG = 12, 8  # quads around and along the tube


def tube_points(radius=1.0, length=8.0, around=AROUND, along=ALONG):
    pts = []
    for j in range(along + 1):
        for i in range(around):
            t = 2 * np.pi * i / around
            pts.append([radius * np.cos(t), radius * np.sin(t), length * j / along])
    return np.array(pts, dtype=float)


def tube_quads(around=AROUND, along=ALONG, offset=0):
    quads = []
    for j in range(along):
        for i in range(around):
            a = j * around + i
            b = j * around + (i + 1) % around
            quads.append([a + offset, b + offset, b + around + offset, a + around + offset])
    return quads


def split(quads):
    tris = []
    for a, b, c, d in quads:
        tris += [[a, b, c], [a, c, d]]
    return tris


def cells(lists):
    ca = vtkCellArray()
    if not lists:
        return ca
    offsets = np.cumsum([0] + [len(c) for c in lists]).astype(np.int64)
    conn = np.concatenate([np.asarray(c, dtype=np.int64) for c in lists])
    ca.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True), numpy_to_vtkIdTypeArray(conn, deep=True))
    return ca


def mesh(points, polys=(), lines=(), verts=(), strips=(), point_arrays=None, cell_arrays=None):
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetDataTypeToDouble()
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    p.SetData(numpy_to_vtk(points.copy(), deep=True))
    pd.SetPoints(p)
    if polys:
        pd.SetPolys(cells(list(polys)))
    if lines:
        pd.SetLines(cells(list(lines)))
    if verts:
        pd.SetVerts(cells(list(verts)))
    if strips:
        pd.SetStrips(cells(list(strips)))
    for target, arrays in ((pd.GetPointData(), point_arrays), (pd.GetCellData(), cell_arrays)):
        for name, values in (arrays or {}).items():
            if isinstance(values, list) and values and isinstance(values[0], str):
                s = vtkStringArray()
                s.SetName(name)
                for v in values:
                    s.InsertNextValue(v)
                target.AddArray(s)
                continue
            a = numpy_to_vtk(np.ascontiguousarray(values), deep=True)
            a.SetName(name)
            target.AddArray(a)
    return pd


def write(name, pd):
    path = os.path.join(OUT, name)
    if name.endswith(".vtk"):
        w = vtkPolyDataWriter()
        w.SetFileTypeToBinary()
    else:
        w = vtkXMLPolyDataWriter()
        w.SetDataModeToBinary()
    w.SetFileName(path)
    w.SetInputData(pd)
    if not w.Write():
        raise RuntimeError(f"could not write {path}")
    if name.endswith(".vtp"):
        # The writer stores the arrays' cached norm ranges as information keys; an inf there
        # (the norm of 1e200 coordinates) makes the reader complain. They are optional: drop them.
        import re
        with open(path, "rb") as f:
            text = f.read()
        text = re.sub(rb'\s*<InformationKey name="L2_NORM(_FINITE)?_RANGE"[\s\S]*?</InformationKey>', b"", text)
        with open(path, "wb") as f:
            f.write(text)
    print("wrote", path, pd.GetNumberOfPoints(), "points", pd.GetNumberOfCells(), "cells")


def bent(V, angle):
    """The tube bent about the y axis by `angle` radians over its length (a pose)."""
    out = V.copy()
    z = V[:, 2] / V[:, 2].max()
    phi = angle * z
    r = 8.0 / angle
    out[:, 0] = (V[:, 0] - r) * np.cos(phi) + r
    out[:, 2] = -(V[:, 0] - r) * np.sin(phi)
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    V = tube_points()
    Q = tube_quads()
    F = split(Q)
    n, m = len(V), len(F)

    # The good tube (parameter cases use it) and its stiffness arrays, good and bad.
    idx = np.arange(m)
    pidx = np.arange(n)
    stiff_cells = {
        "Good": np.ones(m),
        "Int": (1 + idx % 5).astype(np.int32),  # an integer array is a valid stiffness
        "Neg": np.where(idx == 11, -3.0, 1.0),
        "Zero": np.where(idx == 12, 0.0, 1.0),
        "NaN": np.where(idx == 13, np.nan, 1.0),
        "Inf": np.where(idx == 14, np.inf, 1.0),
        "Vec2": np.ones((m, 2)),
        "Vec3": np.where((idx == 4)[:, None] & (np.arange(3) == 2)[None, :], np.nan, 1.0),
        "Vec4": np.ones((m, 4)),
        "Huge": np.where(idx % 2 == 0, 1e300, 1.0),
        "Tiny": np.where(idx % 2 == 0, 1e-300, 1.0),
        "Str": [f"s{i}" for i in range(m)],
        # anchor ids: both ends anchors (0 and 1), everything else free; and bad variants
        "AnchorEnds": np.where(idx < 2 * AROUND, 0, np.where(idx >= m - 2 * AROUND, 1, -1)).astype(np.int32),
        "AnchorAll": np.where(idx < m // 2, 0, 1).astype(np.int32),
        "AnchorGap": np.where(idx < 2 * AROUND, 0, np.where(idx >= m - 2 * AROUND, 2, -1)).astype(np.int32),
        "AnchorFloat": np.where(idx < 2 * AROUND, 0.0, -1.0),
        "AnchorHuge": np.where(idx == 3, 10 ** 9, -1).astype(np.int64),
        "AnchorNone": -np.ones(m, dtype=np.int32),
    }
    stiff_points = {
        "PGood": np.ones(n),
        "PNaN": np.where(pidx == 9, np.nan, 1.0),
        "PNeg": np.where(pidx == 10, -1.0, 1.0),
        "PVec3": np.ones((n, 3)),
        "PVec3Bad": np.where((pidx == 6)[:, None] & (np.arange(3) == 1)[None, :], 0.0, 1.0),
        "Texture": V[:, 2] / 8.0,
        "TextureNaN": np.where(pidx == 20, np.nan, V[:, 2] / 8.0),
    }
    # Non-finite arrays live in their own copy of the tube: the filters pass the input's other
    # arrays through, so a case that succeeds on tube.vtp must find only finite values there.
    nonfinite = ("NaN", "Inf", "Vec3", "PNaN", "TextureNaN")
    write("tube.vtp", mesh(V, F, point_arrays={k: v for k, v in stiff_points.items() if k not in nonfinite},
                           cell_arrays={k: v for k, v in stiff_cells.items() if k not in nonfinite}))
    write("tube_nonfinite_arrays.vtp", mesh(V, F, point_arrays={k: v for k, v in stiff_points.items() if k in nonfinite},
                                            cell_arrays={k: v for k, v in stiff_cells.items() if k in nonfinite}))

    # Empty polydata; points but no cells; only lines; only vertices.
    write("empty.vtp", mesh(np.zeros((0, 3))))
    write("points_only.vtp", mesh(V))
    edges = sorted({tuple(sorted((f[a], f[(a + 1) % 3]))) for f in F for a in range(3)})
    write("lines_only.vtp", mesh(V, lines=[list(e) for e in edges]))
    write("verts_only.vtk", mesh(V, verts=[[p] for p in range(n)]))

    # Quads; polygons (hexagons of two quads each) plus one triangle strip; legacy .vtk too.
    write("quads.vtp", mesh(V, Q))
    write("quads.vtk", mesh(V, Q))
    hexes = []
    for j in range(ALONG):
        for i in range(0, AROUND, 2):
            a = j * AROUND
            b0, b1, b2 = a + i, a + (i + 1) % AROUND, a + (i + 2) % AROUND
            hexes.append([b0, b1, b2, b2 + AROUND, b1 + AROUND, b0 + AROUND])
    # the last ring of hexagons replaced by one strip around the end
    strip = []
    last = (ALONG - 1) * AROUND
    for i in range(AROUND + 1):
        strip += [last + i % AROUND, last + AROUND + i % AROUND]
    polys = hexes[: -(AROUND // 2)]
    write("polygons.vtp", mesh(V, polys, strips=[strip]))

    # Duplicate points: the seam of the tube cut open (its last column uses copies of the
    # first column's points) plus two unused copies of point 0.
    Vd = np.vstack([V, V[::AROUND], V[[0, 0]]])
    copy_of = {j * AROUND: n + j for j in range(ALONG + 1)}
    Qd = []
    for a, b, c, d in Q:
        if b % AROUND == 0:  # the quad closing the ring
            b, c = copy_of[b], copy_of[c]
        Qd.append([a, b, c, d])
    write("duplicate_points.vtp", mesh(Vd, split(Qd)))
    # Duplicate cells: every triangle of the first ring twice.
    write("duplicate_cells.vtp", mesh(V, F + F[: 2 * AROUND]))

    # Non-manifold edge: three pages of 4 x 2 quads sharing the spine x = 0, y = 0.
    pts, tris = [], []
    spine = [[0.0, 0.0, z] for z in np.linspace(0, 2, 3)]
    pts += spine
    for page in range(3):
        t = 2 * np.pi * page / 3
        base = len(pts)
        for r in range(1, 5):
            for zi, z in enumerate(np.linspace(0, 2, 3)):
                pts.append([r * np.cos(t), r * np.sin(t), z])

        def pid(r, zi):
            return zi if r == 0 else base + (r - 1) * 3 + zi
        for r in range(4):
            for zi in range(2):
                a, b, c, d = pid(r, zi), pid(r + 1, zi), pid(r + 1, zi + 1), pid(r, zi + 1)
                tris += [[a, b, c], [a, c, d]]
    write("nonmanifold_edge.vtp", mesh(pts, tris))  # 48 triangles: page p is cells 16p..16p+15

    # Non-manifold vertex: two 3 x 3 sheets touching at one corner (a bowtie).
    pts, tris = [], []
    for sheet, sign in enumerate((1.0, -1.0)):
        base = len(pts)
        for yi in range(4):
            for xi in range(4):
                if sheet == 1 and xi == 0 and yi == 0:
                    continue
                pts.append([sign * xi, sign * yi, 0.0 if sheet == 0 else 0.5 * xi])

        def pid(xi, yi, base=base, sheet=sheet):
            if sheet == 1:
                if xi == 0 and yi == 0:
                    return 0
                return base + yi * 4 + xi - 1
            return base + yi * 4 + xi
        for yi in range(3):
            for xi in range(3):
                a, b, c, d = pid(xi, yi), pid(xi + 1, yi), pid(xi + 1, yi + 1), pid(xi, yi + 1)
                tris += [[a, b, c], [a, c, d]]
    write("nonmanifold_vertex.vtp", mesh(pts, tris))  # sheet 0: cells 0..17, sheet 1: 18..35

    # Two disconnected tubes side by side.
    V2 = np.vstack([V, V + [5.0, 0, 0]])
    write("two_components.vtp", mesh(V2, F + split(tube_quads(offset=n))))

    # Zero-area faces: two faces repeating a point and one of three collinear tube points
    # (points 0, 12, 24 lie on one line); all their points also belong to good faces.
    write("zero_area.vtp", mesh(V, F + [[0, 1, 1], [5, 5, 5], [0, AROUND, 2 * AROUND]]))
    # A zero-area face whose points belong to no other face: nothing determines them.
    Vz = np.vstack([V, [[3.0, 0, 0], [3.5, 0, 0], [4.0, 0, 0]]])
    write("zero_area_isolated.vtp", mesh(Vz, F + [[n, n + 1, n + 2]]))
    # Needle faces: a triangle on the open boundary edge (0, 1) whose apex is 1e-9 off the
    # edge (thin but above the degeneracy threshold), and a sliver 1e-13 off (below it).
    p0, p1 = V[0], V[1]
    mid = 0.5 * (p0 + p1)
    out = np.array([mid[0], mid[1], 0.0]) / np.linalg.norm(mid[:2]) * 1e-9
    Vn = np.vstack([V, [mid + out - [0, 0, 1e-9]]])
    write("needle.vtp", mesh(Vn, F + [[1, 0, n]]))
    Vm = np.vstack([V, [mid + out * 1e4 - [0, 0, 1e-5]]])
    write("needle_mild.vtp", mesh(Vm, F + [[1, 0, n]]))  # 1e-5 off the edge: thin but solvable
    Vs = np.vstack([V, [mid - [0, 0, 1e-13]]])
    write("sliver.vtp", mesh(Vs, F + [[1, 0, n]]))

    # Non-finite points: used by faces, unused, and used only by a vertex cell.
    Vnan = V.copy()
    Vnan[5, 1] = np.nan
    write("nan_point.vtp", mesh(Vnan, F))
    Vinf = V.copy()
    Vinf[7, 2] = np.inf
    write("inf_point.vtp", mesh(Vinf, F))
    Vu = np.vstack([V, [[np.nan, 0, 0]]])
    write("nan_unused_point.vtp", mesh(Vu, F))
    write("nan_vertex_cell.vtp", mesh(Vu, F, verts=[[n]]))

    # Huge coordinates: the tube scaled by 1e30, shifted by 1e30 (the tube is lost in the
    # rounding), and scaled by 1e200 (squared lengths overflow).
    write("huge_1e30.vtp", mesh(V * 1e30, F, cell_arrays={"AnchorEnds": stiff_cells["AnchorEnds"]}))
    write("huge_offset_1e30.vtp", mesh(V + 1e30, F))
    write("huge_1e200.vtp", mesh(V * 1e200, F))
    write("tiny_1e-200.vtp", mesh(V * 1e-200, F))

    # Out-of-range connectivity: a triangle naming point n + 5 (the file itself is valid XML).
    write("bad_connectivity.vtk", mesh(V, F + [[0, 1, n + 5]]))

    # Pose series for LearnStiffness: the tube bent by 0.3, 0.6, 0.9, 1.2 rad; variants with
    # one pose of other triangles (step 3), other points (step 2), a NaN point (step 4) and one
    # bent by 1e200 (overflow).
    poses = [bent(V, a) for a in (0.3, 0.6, 0.9, 1.2)]
    for s, P in enumerate(poses):
        write(f"pose_good_{s}.vtp", mesh(P, F))
    Fo = [list(f) for f in F]
    Fo[57] = [Fo[57][0], Fo[57][2], Fo[57][1]]  # flipped winding: other triangle
    for s, P in enumerate(poses):
        write(f"pose_topo_{s}.vtp", mesh(P, Fo if s == 2 else F))
    for s, P in enumerate(poses):
        write(f"pose_count_{s}.vtp", mesh(P[:-AROUND], F[: -2 * AROUND]) if s == 1 else mesh(P, F))
    for s, P in enumerate(poses):
        Pn = P.copy()
        if s == 3:
            Pn[40, 0] = np.nan
        write(f"pose_nan_{s}.vtp", mesh(Pn, F))
    write("pose_huge.vtp", mesh(poses[1] * 1e200, F))
    write("pose_quads.vtp", mesh(poses[1], Q))
    write("pose_scaled_1e12.vtp", mesh(poses[1] * 1e12, F))


if __name__ == "__main__":
    main()
