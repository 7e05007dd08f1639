"""Paper Fig. 15: more limb deformations, with a material learned from examples. A finger
(a tube with two knuckles) is shown in a few generated poses, each knuckle bent as an arc
about a random axis while the bones stay rigid; Learn Stiffness turns them into bending and
shear stiffness fields. Then the finger is deformed by dragging its tip (DragAnchor,
TargetPosition: the tip's rotation is found by the filter), with uniform and with the
learned material: the learned finger bends at its knuckles, the uniform one everywhere.

Measured and asserted: the share of the centre line's turning that happens at the knuckles
(8 of the 30 ring steps).

    pvpython --force-offscreen-rendering fig15_limb.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LENGTH, RADIUS, N_AROUND, N_ALONG = 3.0, 0.15, 16, 30
JOINTS, HALF_WIDTH = (1.0, 2.0), 0.15
POSES = 6
TARGET_BENDS = (55.0, 55.0)  # degrees about z at each knuckle: where the tip is dragged to

output = tools.setup(__doc__)
V, F = shapes.tube(LENGTH, np.full(N_ALONG + 1, RADIUS), N_AROUND)
finger = tools.source(V, F, cell_arrays={"AnchorId": shapes.cap_anchors(F, N_AROUND)})

# Example poses: every knuckle bends by 20-70 degrees about a random axis across the finger.
rng = np.random.default_rng(15)
poses = []
for _ in range(POSES):
    bends = [((0.0, *rng.normal(size=2)), np.radians(rng.uniform(20, 70))) for _ in JOINTS]
    poses.append(tools.source(shapes.articulate(V, JOINTS, HALF_WIDTH, bends), F))
# Clamp the top 10 % of the raw bending (default 1 %): the knuckles are about a tenth of the
# edges, so they all reach the softest value instead of only their most bent ring.
learned = simple.LearnStiffness(Input=finger, Poses=poses, Percentile=10.0)
tools.save(learned, output, "fig15_learned.vtp")

# Drag the tip cap to where the articulated finger would put it.
target_pose = shapes.articulate(V, JOINTS, HALF_WIDTH, [((0, 0, 1), np.radians(b)) for b in TARGET_BENDS])
tip = np.unique(F[shapes.cap_anchors(F, N_AROUND) == 1])
target = target_pose[tip].mean(axis=0)
step_x = np.arange(N_ALONG) * LENGTH / N_ALONG
knuckle = np.any([(step_x + LENGTH / N_ALONG > j - HALF_WIDTH) & (step_x < j + HALF_WIDTH) for j in JOINTS], axis=0)


def drag(material):
    d = simple.MaterialDeform(Input=learned, AnchorIdArray="AnchorId", PinnedAnchors=[0], DragAnchor=1)
    d.TargetPosition = list(target)
    d.BendingStiffness = ["CELLS", "BendingStiffness" if material else "None"]
    d.ShearStiffness = ["CELLS", "ShearStiffness" if material else "None"]
    return d


def knuckle_share(d):
    """Share of the centre line's turning (in the drag's xy plane) at the knuckle steps, and
    the distance of the tip from the target."""
    X = tools.points(d)
    centre = X[:-2].reshape(N_ALONG + 1, N_AROUND, 3).mean(axis=1)
    tangent = np.diff(centre, axis=0)
    heading = np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))
    # A step's turning: half of the change on either side of its tangent.
    turn = np.abs(np.gradient(heading))
    return turn[knuckle].sum() / turn.sum(), np.linalg.norm(X[tip].mean(axis=0) - target)


panels = [tools.Panel(learned, f"learned from {POSES} poses", ("POINTS", "BendingStiffness"),
                      legend=True)]
shares = {}
for name, material in (("uniform", False), ("learned", True)):
    d = drag(material)
    tools.save(d, output, f"fig15_drag_{name}.vtp")
    share, miss = knuckle_share(d)
    shares[name] = share
    angle = abs(np.degrees(tools.fetch(d).FieldData["DragAngle"][0]))  # about DragAxis, here -z
    print(f"{name:8s}: {100 * share:4.1f} % of the turning at the knuckles ({100 * knuckle.mean():.0f} % of the "
          f"length); tip turned {angle:.1f} deg, {miss:.1e} from the target")
    tools.check(miss < 1e-4, f"{name}: the tip is on the target")
    panels.append(tools.Panel(d, f"tip dragged, {name}:\n{100 * share:.0f} % bend at the knuckles",
                              ("POINTS", "BendingStiffness") if material else None))
tools.check(shares["uniform"] < 0.45, "uniform: the finger bends all along (< 45 % at the knuckles)")
tools.check(shares["learned"] > 0.8, "learned: the finger bends at its knuckles (> 80 % there)")

tools.picture(f"{output}/fig15_limb.png", panels, {"BendingStiffness": ("Viridis (matplotlib)", (0.01, 1.0), True)},
              font_size=10, margin=1.25)
tools.finish()
