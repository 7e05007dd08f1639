"""Mesh generators of the examples (numpy only): bars, tubes (tentacles, fingers, a head on a
body), a flat sheet, letter textures, finger poses.

Every generator returns V (#V x 3 float points) and F (#F x 3 int triangles, counter-clockwise
seen from outside), the layout the C++ core's Shapes.h uses, so the examples measure the same
meshes as the figure tests in Testing/Cxx.
"""
import numpy as np


def box(lx, ly, lz, nx, ny, nz):
    """The surface of [0, lx] x [0, ly] x [0, lz] on an nx x ny x nz lattice. Cross-section i
    (the points with x = i lx / nx) is what the bar examples measure."""
    n, size = np.array([nx, ny, nz]), np.array([lx, ly, lz], dtype=float)
    lattice = np.indices(n + 1).reshape(3, -1).T
    surface = ((lattice == 0) | (lattice == n)).any(axis=1)
    ids = np.full(n + 1, -1)
    ids[tuple(lattice[surface].T)] = np.arange(surface.sum())
    V = lattice[surface] * size / n
    faces = []
    for d in range(3):
        for side in (0, 1):
            # u x v points out of the box on both sides of axis d.
            u, v = ((d + 2) % 3, (d + 1) % 3) if side == 0 else ((d + 1) % 3, (d + 2) % 3)
            iu, iv = (g.ravel() for g in np.meshgrid(np.arange(n[u]), np.arange(n[v]), indexing="ij"))

            def point(a, b):
                ijk = np.empty((len(a), 3), dtype=int)
                ijk[:, d], ijk[:, u], ijk[:, v] = side * n[d], a, b
                return ids[tuple(ijk.T)]

            p00, p10, p11, p01 = point(iu, iv), point(iu + 1, iv), point(iu + 1, iv + 1), point(iu, iv + 1)
            faces += [np.stack([p00, p10, p11], 1), np.stack([p00, p11, p01], 1)]
    return V, np.concatenate(faces)


def tube(length, radius, n_around):
    """A capped tube along +x: len(radius) rings of n_around points (ring i at
    x = length i / (len(radius) - 1)), then the base and tip cap centres. Faces: the side
    ring by ring, then the caps, alternating base and tip face."""
    radius = np.asarray(radius, dtype=float)
    n_along = len(radius) - 1
    t = 2 * np.pi * np.arange(n_around) / n_around
    x = np.linspace(0.0, length, n_along + 1)
    V = np.column_stack([np.repeat(x, n_around), np.outer(radius, np.cos(t)).ravel(),
                         np.outer(radius, np.sin(t)).ravel()])
    V = np.vstack([V, [0.0, 0.0, 0.0], [length, 0.0, 0.0]])
    i, j = (g.ravel() for g in np.meshgrid(np.arange(n_along), np.arange(n_around), indexing="ij"))
    a, b = i * n_around + j, i * n_around + (j + 1) % n_around
    side = np.stack([np.stack([a, b, b + n_around], 1), np.stack([a, b + n_around, a + n_around], 1)], 1)
    base, tip, last = len(V) - 2, len(V) - 1, n_along * n_around
    j = np.arange(n_around)
    caps = np.stack([np.column_stack([np.full(n_around, base), (j + 1) % n_around, j]),
                     np.column_stack([np.full(n_around, tip), last + j, last + (j + 1) % n_around])], 1)
    return V, np.vstack([side.reshape(-1, 3), caps.reshape(-1, 3)])


def ring_of_points(n_points, n_around):
    """The ring index of every point of tube(): the cap centres belong to the end rings."""
    n_rings = (n_points - 2) // n_around
    return np.concatenate([np.repeat(np.arange(n_rings), n_around), [0, n_rings - 1]])


def cap_anchors(F, n_around):
    """AnchorId of tube(): 0 on the base cap, 1 on the tip cap, -1 on the side."""
    anchor = np.full(len(F), -1, dtype=np.int32)
    caps = len(F) - 2 * n_around
    anchor[caps:] = np.arange(2 * n_around) % 2
    return anchor


def smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3 - 2 * t)


def head_on_body_radius(x, length):
    """Radius profile of Fig. 14 (the C++ test's creature): a body of radius 1 up to x = 3.4,
    a neck of radius 0.45 from x = 4.6, a round head from x = 6 to the end."""
    body_neck = 1.0 - 0.55 * smoothstep((x - 3.4) / 1.2)
    head = 0.45 + 0.65 * np.sin(np.pi * (x - 6.0) / (length - 6.0 + 0.6))
    return np.where(x < 6.0, body_neck, head)


def sheet(lx, ly, nx, ny):
    """A flat lx x ly grid at z = 0, two triangles per cell (normals +z)."""
    xs, ys = np.meshgrid(np.linspace(0, lx, nx + 1), np.linspace(0, ly, ny + 1), indexing="ij")
    V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    i, j = (g.ravel() for g in np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij"))
    a = i * (ny + 1) + j
    b, c, d = a + ny + 1, a + ny + 2, a + 1
    return V, np.vstack([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


# Letters as strokes (polylines) in a 1 x 1.4 box: straight strokes rasterize cleanly on a grid.
STROKES = {
    "V": [[(0.0, 1.4), (0.5, 0.0), (1.0, 1.4)]],
    "T": [[(0.0, 1.4), (1.0, 1.4)], [(0.5, 1.4), (0.5, 0.0)]],
    "K": [[(0.0, 0.0), (0.0, 1.4)], [(1.0, 1.4), (0.0, 0.6)], [(0.3, 0.84), (1.0, 0.0)]],
}


def letter_texture(points, text, origin, height, stroke, spacing):
    """A 0..1 "texture" value per point: 1 within stroke / 2 of the letters of `text` (each
    scaled to `height`, the first one's lower left corner at `origin`, `spacing` from one
    letter's left edge to the next one's), 0 beyond, a linear ramp over one stroke width
    between (a bitmap with anti-aliased edges)."""
    scale = height / 1.4
    p = np.asarray(points, dtype=float)[:, :2]
    distance = np.full(len(p), np.inf)
    for k, letter in enumerate(text):
        corner = np.asarray(origin, dtype=float) + [spacing * k, 0.0]
        for polyline in STROKES[letter]:
            q = corner + scale * np.asarray(polyline, dtype=float)
            for a, b in zip(q[:-1], q[1:]):
                t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
                distance = np.minimum(distance, np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1))
    return np.clip(1.5 - distance / stroke, 0.0, 1.0)


def rotation(axis, angle):
    """Rodrigues: the 3 x 3 rotation by `angle` (radians) about `axis`."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def articulate(V, joints, half_width, bends):
    """A finger pose of tube points V (along +x): joint k at x = joints[k] bends by
    bends[k] = (axis, angle) as a circular arc over [joint - half_width, joint + half_width]
    (its cross-sections turn with the arc's tangent); every point beyond moves rigidly with
    the knuckle's end. Applied from the tip joint down, so each knuckle carries the ones
    after it."""
    X = V.copy()
    width = 2 * half_width
    for joint, (axis, angle) in reversed(list(zip(joints, bends))):
        start = joint - half_width
        axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        kappa = angle / width

        def arc(s):
            """Centre line point and frame at arc length s along the knuckle."""
            phi = kappa * s
            offset = (s * np.eye(3) + (1 - np.cos(phi)) / kappa * K + (s - np.sin(phi) / kappa) * K @ K)[:, 0]
            return np.array([start, 0.0, 0.0]) + offset, rotation(axis, phi)

        inside = (V[:, 0] > start) & (V[:, 0] < start + width)
        for p in np.flatnonzero(inside):
            c, R = arc(V[p, 0] - start)
            X[p] = c + R @ np.array([0.0, V[p, 1], V[p, 2]])
        beyond = V[:, 0] >= start + width
        c, R = arc(width)
        X[beyond] = c + (X[beyond] - [start + width, 0.0, 0.0]) @ R.T
    return X
