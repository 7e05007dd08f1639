"""Paper Fig. 14: a head scaled 2x on a body. The body's end cap is pinned, the head's end cap
scaled by 2. With a stiff head and body (Paint Stiffness, 100x) and a flexible neck the head
grows uniformly and the neck absorbs the change; with uniform material the head distorts.

Measured and asserted: the edge length ratio (deformed / rest) of every edge of the head's
faces: its mean (2 for a uniform scale) and relative spread (std / mean), against the neck's.

    pvpython --force-offscreen-rendering fig14_head.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LENGTH, N_AROUND, N_ALONG = 10.0, 20, 50
NECK, HEAD = 4.0, 6.0  # x where the neck and the head start
SCALE = 2.0

output = tools.setup(__doc__)
V, F = shapes.tube(LENGTH, shapes.head_on_body_radius(np.linspace(0, LENGTH, N_ALONG + 1), LENGTH), N_AROUND)
creature = tools.source(V, F, cell_arrays={"AnchorId": shapes.cap_anchors(F, N_AROUND)})
x = V[F].mean(axis=1)[:, 0]
region = np.where(x < NECK, 0, np.where(x < HEAD, 1, 2))  # body, neck, head
stiff = simple.PaintStiffness(Input=creature, Selection=tools.cell_selection(np.flatnonzero(region != 1)), Value=100.0)
uniform = simple.PaintStiffness(Input=creature, Value=1.0)

# Every edge once, with the region of a face it belongs to (the later region on a border).
edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
edge_region = np.tile(region, 3)
edges, first = np.unique(np.sort(edges, axis=1), axis=0, return_index=True)
edge_region = edge_region[first]
rest_length = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)


def scale_head(material):
    d = simple.MaterialDeform(Input=material, AnchorIdArray="AnchorId", PinnedAnchors=[0], AnchorScales=[1.0, SCALE])
    d.BendingStiffness = ["CELLS", "Stiffness"]
    d.ShearStiffness = ["CELLS", "Stiffness"]
    return d


panels = [tools.Panel(stiff, "rest: stiff body and head (red)", ("CELLS", "Stiffness"), legend="Lower Right Corner")]
stats = {}
for name, material in (("uniform", uniform), ("stiff head and body", stiff)):
    d = scale_head(material)
    tools.save(d, output, f"fig14_{name.split()[0]}.vtp")
    X = tools.points(d)
    ratio = np.linalg.norm(X[edges[:, 0]] - X[edges[:, 1]], axis=1) / rest_length
    head, neck = ratio[edge_region == 2], ratio[edge_region == 1]
    stats[name] = head.mean(), head.std() / head.mean(), neck.min(), neck.max()
    print(f"{name:20s}: head edge ratio {head.mean():.3f} +- {100 * head.std() / head.mean():.2f} %, "
          f"neck {neck.min():.2f} .. {neck.max():.2f}")
    panels.append(tools.Panel(d, f"head x2, {name}: head edges {head.mean():.3f} +- {100 * stats[name][1]:.1f} %",
                              ("CELLS", "Stiffness")))

mean, spread, neck_min, neck_max = stats["stiff head and body"]
tools.check(abs(mean - SCALE) < 0.03 * SCALE and spread < 0.03, "stiff head: scaled uniformly by 2 (+- 3 %)")
tools.check(neck_max - neck_min > 0.6, "flexible neck: its edges stretch between about 1 and 2")
tools.check(stats["uniform"][1] > 3 * spread, "uniform head: a spread of edge ratios > 3x the stiff head's")
tools.check(abs(stats["uniform"][0] - SCALE) > 0.1, "uniform head: not scaled by 2")

tools.picture(f"{output}/fig14_head.png", panels, {"Stiffness": ("Cool to Warm", (1.0, 100.0), True)},
              rows=3, size=(900, 540), direction=(0.25, -0.35, 1.0), font_size=10)
tools.finish()
