"""Paper Fig. 1: a tentacle curled from its tip. With uniform material it bends into an arc
of constant curvature; with bending stiffness that follows its girth (radius cubed, a rod's
bending rigidity) the thin tip gives way first and it curls into a spiral.

Measured and asserted: the centre line's curvature over the tip third divided by that over
the base third (about 1 for uniform material, several times more with girth stiffness).

    pvpython --force-offscreen-rendering fig01_tentacle.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LENGTH, BASE_RADIUS, TIP_RADIUS = 10.0, 1.0, 0.2
N_AROUND, N_ALONG = 20, 80
CURL_DEGREES = 300.0

output = tools.setup(__doc__)
radius = np.linspace(BASE_RADIUS, TIP_RADIUS, N_ALONG + 1)
V, F = shapes.tube(LENGTH, radius, N_AROUND)
# The ring radius, not Paint Stiffness' Girth: the shrinking ball also feels the flat caps,
# which would put soft hinges at both anchors.
stiffness = (radius[shapes.ring_of_points(len(V), N_AROUND)] / BASE_RADIUS) ** 3
tentacle = tools.source(V, F, point_arrays={"Stiffness": stiffness},
                        cell_arrays={"AnchorId": shapes.cap_anchors(F, N_AROUND)})


def curl(material):
    deform = simple.MaterialDeform(Input=tentacle, AnchorIdArray="AnchorId", PinnedAnchors=[0])
    deform.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, CURL_DEGREES]
    deform.BendingStiffness = ["POINTS", "Stiffness" if material else "None"]
    # Bending only (as the C++ Fig. 1 test): a low shear stiffness would also let the thin
    # tip's faces lag behind their rotation.
    deform.ShearStiffness = ["POINTS", "None"]
    return deform


def curvature_ratio(deform):
    """Tip-third over base-third curvature of the centre line (the rings' centroids)."""
    X = tools.points(deform)[:-2].reshape(N_ALONG + 1, N_AROUND, 3).mean(axis=1)
    tangent = np.diff(X, axis=0)
    turn = np.diff(np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0])))  # the curl is in the xy plane
    step = np.linalg.norm(tangent, axis=1)
    third = N_ALONG // 3

    def curvature(segments):
        return turn[segments].sum() / step[segments].sum()

    return curvature(slice(N_ALONG - third, N_ALONG - 1)) / curvature(slice(0, third)), np.degrees(turn.sum())


uniform, material = curl(False), curl(True)
tools.save(tentacle, output, "fig01_rest.vtp")
tools.save(uniform, output, "fig01_uniform.vtp")
tools.save(material, output, "fig01_girth.vtp")

ratios = {}
for name, deform in (("uniform", uniform), ("girth", material)):
    ratio, total = curvature_ratio(deform)
    ratios[name] = ratio
    print(f"{name:8s}: tip / base curvature ratio {ratio:5.2f}, centre line turns {total:5.1f} deg")
    tools.check(0.7 * CURL_DEGREES < total < 1.05 * CURL_DEGREES,
                f"{name}: the centre line turns by about {CURL_DEGREES:.0f} deg")
tools.check(0.5 < ratios["uniform"] < 2.0, "uniform material: an arc (curvature ratio near 1)")
tools.check(ratios["girth"] > 3.0, "girth stiffness: a spiral (tip curls more than 3x the base)")

tools.picture(f"{output}/fig01_tentacle.png", [
    tools.Panel(uniform, f"uniform: arc, tip/base curvature {ratios['uniform']:.2f}"),
    tools.Panel(material, f"stiffness ~ girth^3: spiral, tip/base {ratios['girth']:.1f}", ("POINTS", "Stiffness"),
                legend=True)],
    {"Stiffness": ("Viridis (matplotlib)", ((TIP_RADIUS / BASE_RADIUS) ** 3, 1.0), True)})
tools.finish()
