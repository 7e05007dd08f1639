"""Drag and drop through the MaterialDeform proxy (docs/method.md, Drag): a strip pinned at one
end, its other end pulled along an arc; the rotation found has the sign and rough size of the
bend; the anchor's centroid lands on the target; moving the target reuses the
factorizations; the solvers agree; field data DragAngle/DragEvaluations; bad input."""
import math

import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()
L, W = 10.0, 1.0
strip = Triangulate(Input=Plane(XResolution=40, YResolution=4, Origin=[0, 0, 0], Point1=[L, 0, 0], Point2=[0, W, 0]))
rest = T.fetch(strip)
X0 = np.array(rest.Points, dtype=float)
conn = np.array(rest.GetPolys().GetConnectivityArray()).reshape(-1, 3)
cx = X0[conn][:, :, 0].mean(axis=1)
near, far = np.flatnonzero(cx < 0.25), np.flatnonzero(cx > L - 0.25)
ids = [v for c in near for v in (0, int(c))] + [v for c in far for v in (0, int(c))]
# Two far-apart patches in one ID selection: anchor 0 (near end) and anchor 1 (far end).
sel = IDSelectionSource(IDs=ids, FieldType='CELL')
far_points = np.unique(conn[far].ravel())
c_far = X0[far_points].mean(axis=0)
c_near = X0[np.unique(conn[near].ravel())].mean(axis=0)


def arc_target(beta_degrees):
    b = math.radians(beta_degrees)
    v = c_far - c_near
    return c_near + np.array([v[0] * math.cos(b) - v[1] * math.sin(b), v[0] * math.sin(b) + v[1] * math.cos(b), 0])


def make(**props):
    props = dict(dict(PinnedAnchors=[0], DragAnchor=1), **props)
    d = simple.MaterialDeform(Input=strip, Selection=sel, **props)
    messages.watch(d)
    return d


def run(d):
    out = T.fetch(d)
    X = np.array(out.Points, dtype=float)
    fd = out.GetFieldData()
    # The angle about +z (DragAngle is about DragAxis, here +z or -z: the strip is planar).
    angle = fd.GetArray("DragAngle").GetValue(0) * fd.GetArray("DragAxis").GetComponent(0, 2) \
        if fd.GetArray("DragAngle") is not None else None
    evals = fd.GetArray("DragEvaluations").GetValue(0) if fd.GetArray("DragEvaluations") is not None else None
    return X, angle, evals


def factorizations(d):
    d.UpdatePropertyInformation()
    return d.GetPropertyValue("FactorizationCount")


d = make(TargetPosition=list(arc_target(30)))
X, angle, evals = run(d)
print(f"pull along a 30 deg arc: angle {math.degrees(angle):.2f} deg in {evals} evaluations")
check(angle is not None and evals is not None and evals > 0, "field data DragAngle and DragEvaluations")
check(0.8 * math.radians(30) < angle < 2.0 * math.radians(30), "the angle has the sign and rough size of the bend")
err = np.abs(X[far_points].mean(axis=0) - arc_target(30)).max()
check(err < 1e-5, f"the drag anchor's centroid is on the target ({err:.1e}; float points)")
check(np.abs(X[np.unique(conn[near].ravel())] - X0[np.unique(conn[near].ravel())]).max() < 1e-12,
      "the pinned end stays")
d.UpdatePropertyInformation()
check(np.allclose(d.GetPropertyValue("DragAnchorCentroid"), c_far, atol=1e-6), "DragAnchorCentroid")
check(not messages.take(), "no messages")

# The other way round: the sign follows the pull.
d.TargetPosition = list(arc_target(-30))
X_neg, angle_neg, _ = run(d)
check(-1.2 * angle < angle_neg < -0.8 * angle, f"pull the other way: angle {math.degrees(angle_neg):.2f} deg (mirror)")

# Moving the target is an update; the same target gives the same output whatever came before.
f0 = factorizations(d)
d.TargetPosition = list(arc_target(30))
X_again, _, _ = run(d)
check(factorizations(d) == f0, "moving the target reuses the factorizations")
check(np.array_equal(X_again, X), "deterministic: the same target gives the same output after another one")

# Solvers: binary search within 1 degree, parabolic within 5 of brute force with 3600 samples.
target = list(c_far + np.array([-2.0, 3.0, 0.0]))
results = {}
for name, solver in (("BruteForce", 0), ("BinarySearch", 1), ("Parabolic", 2)):
    s = make(TargetPosition=target, AngleSolver=solver, BruteForceSamples=3600)
    _, a, e = run(s)
    results[name] = (a, e)
    print(f"{name}: {math.degrees(a):.3f} deg, {e} evaluations")
ref = results["BruteForce"][0]
check(abs(math.degrees(results["BinarySearch"][0] - ref)) < 1.0, "binary search within 1 degree of brute force")
check(abs(math.degrees(results["Parabolic"][0] - ref)) < 5.0, "parabolic within 5 degrees of brute force")
check(results["Parabolic"][1] < results["BinarySearch"][1] < results["BruteForce"][1], "evaluation counts ordered")

# The other functionals run (on a flat strip Volume and Angle are constant: any angle is a minimum).
for functional in ([0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 1, 0]):
    s = make(TargetPosition=target, Functional=functional)
    Xf, a, _ = run(s)
    text = messages.take()
    check(a is not None and math.isfinite(a) and np.isfinite(Xf).all() and "rror" not in text,
          f"functional {functional}: angle {math.degrees(a):.2f} deg")
fixed = make(TargetPosition=target, RotationAxisMode=1, RotationAxis=[0, 0, 1])
_, a_fixed, _ = run(fixed)
check(abs(a_fixed - results["Parabolic"][0]) < 1e-6, "Fixed with the plane's normal = Auto on a planar pull")

# AnisotropicDeform drags the same way (no axis fields: its result is MaterialDeform's).
aniso = simple.AnisotropicDeform(Input=strip, Selection=sel, PinnedAnchors=[0], DragAnchor=1, TargetPosition=target)
messages.watch(aniso)
Xa, aa, _ = run(aniso)
Xm, am, _ = run(make(TargetPosition=target))
check(np.abs(Xa - Xm).max() <= 1e-9 * np.abs(Xm).max() and abs(aa - am) < 1e-12,
      "AnisotropicDeform drags like MaterialDeform (equal fields)")

# A new pinned set re-prepares once (drag anchor 0, nothing else pinned: {0} instead of {0, 1}).
d.DragAnchor = 0
d.PinnedAnchors = []
f1 = factorizations(d)
run(d)
check(factorizations(d) == f1 + 1, "another drag anchor: one re-preparation")
messages.take()

# Bad input: clear messages, no output.
for props, expect in [
    (dict(DragAnchor=5), "DragAnchor 5 does not exist (there are 2 anchors"),
    (dict(Functional=[-1, 0, 0, 0]), "weight"),
    (dict(RotationAxisMode=1, RotationAxis=[0, 0, 0]), "axis"),
    (dict(Functional=[0, 0, 0, 0]), "functional weights are 0"),
]:
    s = make(TargetPosition=target, **props)
    s.UpdatePipeline()
    text = messages.take()
    check(expect in text, f"{props}: error mentions '{expect}' ({text.strip().splitlines()[-1][:100] if text else ''})")
collinear = make(TargetPosition=list(c_far + np.array([1.0, 0, 0])))
Xc, ac, _ = run(collinear)
text = messages.take()
check("collinear" in text.lower() and np.isfinite(Xc).all(), "a collinear Auto plane: warning, RotationAxis used")
T.finish()
