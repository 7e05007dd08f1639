"""Paper Fig. 10: anisotropic bending (Anisotropic Deform). One transform at the far end cap,
a twist about x combined with a bend about z (the near cap pinned), on three bars:
uniform; a centre third 100x stiff about every axis; a centre third stiff about x and
flexible about z with the side thirds the opposite (BendingStiffnessX / BendingStiffnessZ).
The anisotropic bar twists in its sides and bends in its centre.

Measured and asserted: each lattice cross-section's best-fit rotation (Kabsch) as a rotation
vector, x component = twist, z = bend; the share of each third in the total twist and bend.

    pvpython --force-offscreen-rendering fig10_anisotropic.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LX, NX = 9.0, 36
TWIST, BEND = 90.0, 60.0  # degrees: the end cap's rotation vector is (TWIST, 0, BEND)

output = tools.setup(__doc__)
V, F = shapes.box(LX, 1.0, 1.0, NX, 4, 4)
x = V[F].mean(axis=1)[:, 0]
centre = (x > LX / 3) & (x < 2 * LX / 3)
anchors = np.where(x < 1e-9, 0, np.where(x > LX - 1e-9, 1, -1)).astype(np.int32)
materials = {  # name: (stiffness about x, stiffness about z)
    "uniform": (np.ones(len(F)), np.ones(len(F))),
    "isotropically stiff centre": (np.where(centre, 100.0, 1.0), np.where(centre, 100.0, 1.0)),
    "centre stiff about x, sides stiff about z": (np.where(centre, 100.0, 1.0), np.where(centre, 1.0, 100.0)),
}
sections = tools.cross_sections(V, LX, NX)
rotation = np.array([TWIST, 0.0, BEND])


def shares(angles):
    """Share of the total change of `angles` (per cross-section) in each third."""
    cuts = angles[[0, NX // 3, 2 * NX // 3, NX]]
    return np.diff(cuts) / (cuts[-1] - cuts[0])


panels, result = [], {}
for k, (name, (about_x, about_z)) in enumerate(materials.items()):
    bar = tools.source(V, F, cell_arrays={"AnchorId": anchors, "StiffnessX": about_x, "StiffnessZ": about_z})
    d = simple.AnisotropicDeform(Input=bar, AnchorIdArray="AnchorId", PinnedAnchors=[0])
    d.AnchorRotations = [0, 0, 1, 0] + list(rotation / np.linalg.norm(rotation)) + [np.linalg.norm(rotation)]
    d.BendingStiffnessX = ["CELLS", "StiffnessX"]
    d.BendingStiffnessY = ["CELLS", "None"]  # about y: the isotropic field, here 1
    d.BendingStiffnessZ = ["CELLS", "StiffnessZ"]
    d.BendingStiffnessXYZ = ["CELLS", "None"]
    d.BendingStiffness = ["CELLS", "None"]
    d.ShearStiffness = ["CELLS", "None"]
    tools.save(d, output, f"fig10_{k}_{name.split(',')[0].replace(' ', '_')}.vtp")
    X = tools.points(d)
    r = np.degrees([tools.rotation_vector(V[s], X[s]) for s in sections])
    twist, bend = shares(r[:, 0]), shares(r[:, 2])
    result[name] = twist, bend
    print(f"{name:42s} twist shares {np.round(twist, 2)}  bend shares {np.round(bend, 2)}  "
          f"end cap {r[-1, 0]:.1f} / {r[-1, 2]:.1f} deg")
    tools.check(0.85 * TWIST < r[-1, 0] < 1.05 * TWIST and 0.85 * BEND < r[-1, 2] < 1.05 * BEND,
                f"{name}: the end cap twists by about {TWIST:.0f} and bends by about {BEND:.0f} deg")
    label = name.replace(", ", ",\n")
    panels.append(tools.Panel(d, f"{label}\ncentre: twist {100 * twist[1]:.0f} %, bend {100 * bend[1]:.0f} %",
                              ("CELLS", "StiffnessX"), legend=k == 0))

twist, bend = result["uniform"]
tools.check(np.all((twist > 0.25) & (twist < 0.42) & (bend > 0.25) & (bend < 0.42)),
            "uniform: every third takes about a third of the twist and of the bend")
twist, bend = result["isotropically stiff centre"]
tools.check(twist[1] < 0.1 and bend[1] < 0.1, "stiff centre: the centre takes < 10 % of the twist and the bend")
twist, bend = result["centre stiff about x, sides stiff about z"]
tools.check(twist[1] < 0.15 and bend[1] > 0.75, "anisotropic: the centre takes < 15 % of the twist, > 75 % of the bend")
tools.check(min(twist[0], twist[2]) > 0.4 and max(bend[0], bend[2]) < 0.15,
            "anisotropic: each side takes > 40 % of the twist, < 15 % of the bend")

tools.picture(f"{output}/fig10_anisotropic.png", panels, {"StiffnessX": ("Cool to Warm", (1.0, 100.0), True)},
              direction=(0.3, -0.6, 1.0), margin=1.3, font_size=10)
tools.finish()
