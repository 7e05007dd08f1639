"""Paper Fig. 4: a bar twisted and bent by turning its far end cap (the near cap pinned), with
uniform material and with a middle third painted 100x stiffer (Paint Stiffness on a cell
selection). The stiff middle stays rigid; the flexible thirds take the whole deformation.

Measured and asserted: the share of the end-to-end rotation that happens across the middle
third, from each lattice cross-section's best-fit rotation (about x for the twist, z for the
bend): about a third with uniform material, a few percent with the stiff middle.

    pvpython --force-offscreen-rendering fig04_bar.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LX, NX = 9.0, 36
TWIST, BEND = 150.0, 90.0

output = tools.setup(__doc__)
V, F = shapes.box(LX, 1.0, 1.0, NX, 4, 4)
x = V[F].mean(axis=1)[:, 0]
anchors = np.where(x < 1e-9, 0, np.where(x > LX - 1e-9, 1, -1)).astype(np.int32)  # the end caps
bar = tools.source(V, F, cell_arrays={"AnchorId": anchors})
middle = np.flatnonzero((x > LX / 3) & (x < 2 * LX / 3))
stiff = simple.PaintStiffness(Input=bar, Selection=tools.cell_selection(middle), Value=100.0)
uniform = simple.PaintStiffness(Input=bar, Value=1.0)  # the same array, 1 everywhere: colors alike
sections = tools.cross_sections(V, LX, NX)


def deform(material, axis, angle):
    d = simple.MaterialDeform(Input=material, AnchorIdArray="AnchorId", PinnedAnchors=[0])
    d.AnchorRotations = [0, 0, 1, 0] + list(axis) + [angle]
    d.BendingStiffness = ["CELLS", "Stiffness"]
    d.ShearStiffness = ["CELLS", "Stiffness"]
    return d


def middle_share(d, axis):
    """Share of the rotation from the near to the far cap that happens across the middle third."""
    X = tools.points(d)
    angle = np.unwrap([tools.angle_about(axis, V[s], X[s]) for s in sections])
    return (angle[2 * NX // 3] - angle[NX // 3]) / (angle[NX] - angle[0]), np.degrees(angle[NX] - angle[0])


panels, shares = [], {}
for motion, axis, angle in (("twist", (1, 0, 0), TWIST), ("bend", (0, 0, 1), BEND)):
    for name, material in (("uniform", uniform), ("stiff middle", stiff)):
        d = deform(material, axis, angle)
        tools.save(d, output, f"fig04_{motion}_{name.replace(' ', '_')}.vtp")
        share, total = middle_share(d, axis)
        shares[motion, name] = share
        print(f"{motion} {name:12s}: the middle third takes {100 * share:5.1f} % of the {total:5.1f} deg")
        tools.check(0.8 * angle < total < 1.05 * angle, f"{motion} {name}: the far cap turns by about {angle:.0f} deg")
        caption = f"{motion} {angle:.0f} deg, {name}: middle {100 * share:.1f} %"
        # The twist seen from the side and above, the bend from above its plane.
        view = dict(direction=(0.45, -1.0, 0.8), up=(0, 0, 1)) if motion == "twist" else {}
        panels.append(tools.Panel(d, caption, ("CELLS", "Stiffness"), legend=len(panels) == 1, **view))
    tools.check(0.25 < shares[motion, "uniform"] < 0.45, f"{motion} uniform: the middle third takes about a third")
    tools.check(shares[motion, "stiff middle"] < 0.1, f"{motion} stiff middle: the middle third takes < 10 %")

tools.picture(f"{output}/fig04_bar.png", panels, {"Stiffness": ("Cool to Warm", (1.0, 100.0), True)}, rows=2,
              size=(900, 600))
tools.finish()
