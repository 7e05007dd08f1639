"""Paper Fig. 2: the method's two steps on a simple shape, a tube with a 100x stiffer band.
Input: two anchors (the base end pinned, the tip end turned by 90 degrees) and the stiffness.
Step 1: blending weights of the anchors' transforms over the faces (OutputWeights writes
them as BlendWeights); they climb from 0 to 1 along the tube but stay flat across the stiff
band. Step 2: the vertex positions that best fit the blended face transforms.

Measured and asserted: the weights are barycentric (sum 1, within [0, 1]); the tip anchor's
weight climbs by less than 5 % across the stiff band (a third of the tube) and the bend there
is correspondingly small; the weights do not depend on the anchors' transforms.

    pvpython --force-offscreen-rendering fig02_pipeline.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LENGTH, RADIUS, N_AROUND, N_ALONG = 8.0, 0.6, 20, 48
BEND = 90.0

output = tools.setup(__doc__)
V, F = shapes.tube(LENGTH, np.full(N_ALONG + 1, RADIUS), N_AROUND)
x = V[F].mean(axis=1)[:, 0]
# Anchors: each cap and the tube's last half unit next to it (visible from the side).
anchors = np.where(x < 0.5, 0, np.where(x > LENGTH - 0.5, 1, -1)).astype(np.int32)
tube = tools.source(V, F, cell_arrays={"AnchorId": anchors})
band = np.flatnonzero((x > LENGTH / 3) & (x < 2 * LENGTH / 3))
material = simple.PaintStiffness(Input=tube, Selection=tools.cell_selection(band), Value=100.0)


def deform(angle):
    d = simple.MaterialDeform(Input=material, AnchorIdArray="AnchorId", PinnedAnchors=[0], OutputWeights=1)
    d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, angle]
    d.BendingStiffness = ["CELLS", "Stiffness"]
    d.ShearStiffness = ["CELLS", "Stiffness"]
    return d


# Identity transforms: the output is the rest shape, carrying the anchors and the weights.
rest, bent = deform(0.0), deform(BEND)
tools.save(rest, output, "fig02_weights_on_rest.vtp")
tools.save(bent, output, "fig02_deformed.vtp")
W = np.array(tools.fetch(bent).CellData["BlendWeights"])
W_rest = np.array(tools.fetch(rest).CellData["BlendWeights"])

# The tip anchor's weight per ring step of the side (faces are stored ring by ring).
step = W[:2 * N_AROUND * N_ALONG, 1].reshape(N_ALONG, 2 * N_AROUND).mean(axis=1)
rise = step[2 * N_ALONG // 3 - 1] - step[N_ALONG // 3]
X = tools.points(bent)[:-2].reshape(N_ALONG + 1, N_AROUND, 3).mean(axis=1)
heading = np.degrees(np.unwrap(np.arctan2(*np.diff(X, axis=0)[:, [1, 0]].T)))
band_turn = heading[2 * N_ALONG // 3 - 1] - heading[N_ALONG // 3]
print(f"weights: sum 1 within {np.abs(W.sum(axis=1) - 1).max():.1e}, range [{W.min():.3f}, {W.max():.3f}]")
print(f"tip anchor's weight climbs {100 * rise:.1f} % across the stiff band; the band bends {band_turn:.1f} of "
      f"{heading[-1] - heading[0]:.1f} deg")
tools.check(np.abs(W.sum(axis=1) - 1).max() < 1e-9 and W.min() > -1e-12 and W.max() < 1 + 1e-12,
            "the weights are barycentric")
tools.check(rise < 0.05, "the tip anchor's weight climbs < 5 % across the stiff band (a third of the tube)")
tools.check(band_turn < 0.05 * BEND, "the stiff band takes < 5 % of the bend")
tools.check(np.abs(W - W_rest).max() < 1e-12, "the weights do not depend on the anchors' transforms")

weight = ("CELLS", "BlendWeights")
tools.picture(f"{output}/fig02_pipeline.png", [
    tools.Panel(material, "stiffness: a 100x stiffer band", ("CELLS", "Stiffness"), legend=True),
    tools.Panel(rest, "anchors: yellow pinned, red turned by 90 deg", ("CELLS", "AnchorId")),
    tools.Panel(rest, "step 1: the tip anchor's blend weight", weight, component=1, legend=True),
    tools.Panel(bent, "step 2: positions fit the blended transforms", weight, component=1)],
    {"Stiffness": ("Cool to Warm", (1.0, 100.0), True), "AnchorId": ("Rainbow Uniform", (-1, 1), False),
     "BlendWeights": ("Viridis (matplotlib)", (0.0, 1.0), False)}, rows=2, size=(900, 600), font_size=10)
tools.finish()
