"""Shapes and measurements for the LearnStiffness pvpython tests (numpy only, independent of
the C++ core): an articulated finger and its poses, a strip, .vtp/.pvd writing, dual edges,
per-face rotations."""
import os
import tempfile

import numpy as np

# The finger: a capped tube along +x, length 3, radius 0.1, 16 points per ring, 30 segments
# (rings at x = 0.1 k). Joints at x = 1 and x = 2, each a knuckle of half width 0.15 (rings
# 9-11 and 19-21 inside) that bends as a circular arc; the segments between are rigid.
LENGTH, RADIUS, N_AROUND, N_ALONG = 3.0, 0.1, 16, 30
JOINTS, HALF_WIDTH = (1.0, 2.0), 0.15


def tube(length=LENGTH, radius=RADIUS, n_around=N_AROUND, n_along=N_ALONG):
    """Points (#V x 3) and triangles (#F x 3): side faces ring by ring, then the two caps."""
    x = np.repeat(np.linspace(0.0, length, n_along + 1), n_around)
    theta = np.tile(2 * np.pi * np.arange(n_around) / n_around, n_along + 1)
    V = np.column_stack([x, radius * np.cos(theta), radius * np.sin(theta)])
    F = []
    for k in range(n_along):
        for j in range(n_around):
            a, b = k * n_around + j, k * n_around + (j + 1) % n_around
            c, d = b + n_around, a + n_around
            F += [(a, b, c), (a, c, d)]
    base, tip = len(V), len(V) + 1
    V = np.vstack([V, [0.0, 0.0, 0.0], [length, 0.0, 0.0]])
    last = n_along * n_around
    for j in range(n_around):
        F.append((base, (j + 1) % n_around, j))
        F.append((tip, last + j, last + (j + 1) % n_around))
    return V, np.array(F, dtype=np.int64)


def rotation(axis, angle):
    """Rodrigues: 3 x 3 rotation by angle (rad) about the unit axis."""
    axis = np.asarray(axis, dtype=float)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def ramp(k, x):
    return np.clip((x - (JOINTS[k] - HALF_WIDTH)) / (2 * HALF_WIDTH), 0.0, 1.0)


def articulate(V, joint_rotations, global_rotation=np.eye(3), shift=np.zeros(3)):
    """Piecewise-rigid pose: joint k turns by (axis, angle) over its knuckle (the centre line's
    tangent turns at a constant rate, cross-sections turn with it), everything beyond moves
    rigidly with the knuckle's end; from the tip joint down, then a global rigid motion."""
    width = 2 * HALF_WIDTH
    out = V.copy()
    for p in range(len(V)):
        x = V[p].copy()
        rest = x[0]
        for k in reversed(range(len(JOINTS))):
            t = ramp(k, rest)
            if t <= 0:
                continue
            axis, theta = joint_rotations[k]
            kappa = theta / width
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])

            def centre(s):
                phi = kappa * s
                integral = s * np.eye(3) + (1 - np.cos(phi)) / kappa * K + (s - np.sin(phi) / kappa) * K @ K
                return np.array([JOINTS[k] - HALF_WIDTH, 0, 0]) + integral @ np.array([1.0, 0, 0]), rotation(axis, phi)

            if t < 1:
                c, R = centre(t * width)
                x = c + R @ np.array([0.0, x[1], x[2]])
            else:
                c, R = centre(width)
                x = c + R @ (x - np.array([JOINTS[k] + HALF_WIDTH, 0, 0]))
        out[p] = global_rotation @ x + shift
    return out


def finger_poses(V, count, seed, joint_axes=None):
    """Random poses: per joint |angle| in [0.2, 1] rad about a random axis, then a random rigid
    motion; with joint_axes, joint k always turns about joint_axes[k] and nothing else moves."""
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(count):
        joints = []
        for k in range(len(JOINTS)):
            a = rng.uniform(-0.8, 0.8)
            a += 0.2 if a >= 0 else -0.2
            axis = np.asarray(joint_axes[k], dtype=float) if joint_axes else rng.uniform(-1, 1, 3) * [0.3, 1, 1]
            joints.append((axis / np.linalg.norm(axis), a))
        if joint_axes:
            G, t = np.eye(3), np.zeros(3)
        else:
            g = rng.normal(size=3)
            G, t = rotation(g / np.linalg.norm(g), rng.uniform(-np.pi, np.pi)), rng.uniform(-1, 1, 3)
        poses.append(articulate(V, joints, G, t))
    return poses


def band_faces(V, F):
    """Faces with a point strictly inside a knuckle (not rigidly moved)."""
    band = np.zeros(len(F), dtype=bool)
    for k in range(len(JOINTS)):
        t = ramp(k, V[:, 0])
        inside = (t > 0) & (t < 1)
        band |= inside[F].any(axis=1)
    return band


def strip(nx=30, ny=10):
    """Flat 3 x 1 grid at z = 0 (2 nx ny triangles)."""
    xs, ys = np.meshgrid(np.linspace(0, 3, nx + 1), np.linspace(0, 1, ny + 1), indexing="ij")
    V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    F = []
    for i in range(nx):
        for j in range(ny):
            a = i * (ny + 1) + j
            b, c, d = a + (ny + 1), a + (ny + 1) + 1, a + 1
            F += [(a, b, c), (a, c, d)]
    return V, np.array(F, dtype=np.int64)


def polydata(V, F, cell_arrays=None):
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(V, dtype=float), deep=True))
    pd.SetPoints(pts)
    cells = vtkCellArray()
    offsets = numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64), deep=True)
    conn = numpy_to_vtkIdTypeArray(np.ascontiguousarray(F, dtype=np.int64).ravel(), deep=True)
    cells.SetData(offsets, conn)
    pd.SetPolys(cells)
    for name, values in (cell_arrays or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        a.SetName(name)
        pd.GetCellData().AddArray(a)
    return pd


def write_vtp(path, V, F, cell_arrays=None):
    """Binary (not appended) XML: appended mode does not read back on this Debian."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(polydata(V, F, cell_arrays))
    w.SetDataModeToBinary()
    if not w.Write():
        raise RuntimeError(f"cannot write {path}")
    return path


def write_series(directory, stem, V_list, F):
    return [write_vtp(os.path.join(directory, f"{stem}_{i:03d}.vtp"), V, F) for i, V in enumerate(V_list)]


def write_pvd(path, files, times):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
        for name, t in zip(files, times):
            f.write(f'<DataSet timestep="{t!r}" part="0" file="{os.path.basename(name)}"/>\n')
        f.write("</Collection>\n</VTKFile>\n")
    return path


def scratch_dir(name):
    base = os.environ.get("LEARN_TEST_DIR") or tempfile.gettempdir()
    d = tempfile.mkdtemp(prefix=name + "_", dir=base)
    return d


def dual_edges(F):
    """Interior mesh edges with exactly two faces: arrays (face0, slot0, face1, slot1, a, b)."""
    m = len(F)
    a = np.concatenate([F[:, c] for c in range(3)])
    b = np.concatenate([F[:, (c + 1) % 3] for c in range(3)])
    face = np.tile(np.arange(m), 3)
    slot = np.repeat(np.arange(3), m)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    order = np.lexsort((face, hi, lo))
    lo, hi, face, slot = lo[order], hi[order], face[order], slot[order]
    same = (lo[1:] == lo[:-1]) & (hi[1:] == hi[:-1])
    i = np.nonzero(same)[0]
    return face[i], slot[i], face[i + 1], slot[i + 1], lo[i], hi[i]


def frame(P, F):
    """Sumner-Popovic frames, #F x 3 x 3 (columns v2-v1, v3-v1, n/sqrt|n|)."""
    e1 = P[F[:, 1]] - P[F[:, 0]]
    e2 = P[F[:, 2]] - P[F[:, 0]]
    n = np.cross(e1, e2)
    n = n / np.sqrt(np.linalg.norm(n, axis=1))[:, None]
    return np.stack([e1, e2, n], axis=2)


def face_rotations(rest, deformed, F):
    """Per face the rotation Q of the polar decomposition of the deformation gradient."""
    T = frame(deformed, F) @ np.linalg.inv(frame(rest, F))
    U, _, Wt = np.linalg.svd(T)
    Q = U @ Wt
    flip = np.linalg.det(Q) < 0
    U[flip, :, 2] *= -1
    return U @ Wt
