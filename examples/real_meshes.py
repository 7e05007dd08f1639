"""Real meshes: a creature whose body file is split into two patches (the middle ring of
points written twice, as CAD exports and textured OBJ files do) and whose two eyes are
separate little spheres, not connected to the head. The tail end is pinned and the head
end turned 60 degrees.

Panels: MergePoints off (the patches deform apart: the seam opens), FreeComponents
KeepAtRest (the eyes stay behind), and the defaults, MergePoints on and Follow (one surface;
the eyes ride along with the head).

Measured and asserted: the seam's largest gap with merging off and on (0), the eyes'
displacement with KeepAtRest (0) and Follow, and that with Follow each eye moves as a rigid
body (its point distances all scaled by one factor, to 1e-9 of the diagonal).

    pvpython --force-offscreen-rendering real_meshes.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LENGTH, N_ALONG, N_AROUND = 8.0, 32, 16


def sphere(centre, radius, n=8):
    """A UV sphere: n rings of 2n points between the poles."""
    theta = np.pi * np.arange(1, n) / n
    phi = 2 * np.pi * np.arange(2 * n) / (2 * n)
    T, P = np.meshgrid(theta, phi, indexing="ij")
    V = np.column_stack([np.sin(T).ravel() * np.cos(P).ravel(), np.sin(T).ravel() * np.sin(P).ravel(),
                         np.cos(T).ravel()])
    V = np.vstack([V, [0, 0, 1], [0, 0, -1]]) * radius + centre
    rings, m = n - 1, 2 * n
    F = []
    for i in range(rings - 1):
        for j in range(m):
            a, b = i * m + j, i * m + (j + 1) % m
            F += [[a, b, b + m], [a, b + m, a + m]]
    top, bottom = rings * m, rings * m + 1
    for j in range(m):
        F += [[top, (j + 1) % m, j], [bottom, (rings - 1) * m + j, (rings - 1) * m + (j + 1) % m]]
    return V, np.array(F)


# The body: a tube thickening into a head, its second half with its own copy of the middle ring.
x = np.linspace(0, 1, N_ALONG + 1)
radius = 0.5 + 0.5 * shapes.smoothstep(np.clip((x - 0.6) / 0.3, 0, 1))
V, F = shapes.tube(LENGTH, radius, N_AROUND)
middle = N_ALONG // 2
copy = np.arange(middle * N_AROUND, (middle + 1) * N_AROUND)
V = np.vstack([V, V[copy]])
face_x = V[F].mean(axis=1)[:, 0]
second_half = face_x > LENGTH / 2
F[second_half] = np.where(np.isin(F[second_half], copy), F[second_half] - copy[0] + len(V) - N_AROUND,
                          F[second_half])
body_points = len(V)
# Two eyes, 0.05 off the head's surface.
eyes = []
for side in (1, -1):
    centre = np.array([LENGTH - 1.0, 0.55 * side, 0.9])
    Ve, Fe = sphere(centre, 0.2)
    eyes.append(np.arange(len(V), len(V) + len(Ve)))
    F = np.vstack([F, Fe + len(V)])
    V = np.vstack([V, Ve])
face_x = V[F].mean(axis=1)[:, 0]
body_faces = np.arange(len(F)) < len(F) - 2 * len(Fe)
anchors = np.where(body_faces & (face_x < 1.0), 0, np.where(body_faces & (face_x > LENGTH - 0.6), 1, -1))
output = tools.setup(__doc__)
creature = tools.source(V, F, cell_arrays={"AnchorId": anchors.astype(np.int32)})
diagonal = np.linalg.norm(V.max(0) - V.min(0))


def deform(**properties):
    d = simple.MaterialDeform(Input=creature, AnchorIdArray="AnchorId", PinnedAnchors=[0], **properties)
    d.AnchorRotations = [0, 0, 1, 0, 0, 1, 0, -60]
    return d


def seam_gap(X):
    return np.abs(X[copy] - X[body_points - N_AROUND:body_points]).max() / diagonal


def eye_motion(X):
    return max(np.abs(X[e] - V[e]).max() for e in eyes) / diagonal


def rigidity_error(X):
    """Largest |d' - s d| over an eye's point pairs (s from the eye's diameter), over the diagonal."""
    worst = 0.0
    for e in eyes:
        rest = np.linalg.norm(V[e][:, None] - V[e][None], axis=2)
        moved = np.linalg.norm(X[e][:, None] - X[e][None], axis=2)
        s = moved.max() / rest.max()
        worst = max(worst, np.abs(moved - s * rest).max() / diagonal)
    return worst


runs = {"merge off": deform(MergePoints=0), "keep at rest": deform(FreeComponents="KeepAtRest"),
        "follow": deform()}
X = {name: tools.points(d) for name, d in runs.items()}
for name, d in runs.items():
    tools.save(d, output, f"real_meshes_{name.replace(' ', '_')}.vtp")
    print(f"{name:13s}: seam gap {seam_gap(X[name]):.3g}, eyes moved {eye_motion(X[name]):.3g} "
          f"(of the diagonal), eye rigidity error {rigidity_error(X[name]):.2g}")
tools.check(seam_gap(X["merge off"]) > 1e-2, "MergePoints off: the two patches deform apart (the seam opens)")
tools.check(seam_gap(X["follow"]) == 0 and seam_gap(X["keep at rest"]) == 0, "MergePoints on: the seam stays closed")
tools.check(eye_motion(X["keep at rest"]) == 0, "KeepAtRest: the eyes stay at rest")
tools.check(eye_motion(X["follow"]) > 0.1, "Follow: the eyes move with the head")
tools.check(rigidity_error(X["follow"]) < 1e-9, "Follow: each eye moves rigidly (distances scaled by one factor)")

panels = [tools.Panel(runs["merge off"], "MergePoints off: the seam opens"),
          tools.Panel(runs["keep at rest"], "KeepAtRest: the eyes stay behind"),
          tools.Panel(runs["follow"], "defaults (merge, Follow)")]
tools.picture(f"{output}/real_meshes.png", panels, {}, rows=1, size=(1200, 400), direction=(0.3, -0.5, 1.0),
              up=(0, 1, 0))
tools.finish()
