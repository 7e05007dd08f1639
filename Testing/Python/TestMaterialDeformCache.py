"""Interactive speed contract: transform changes reuse the factorizations; mesh, stiffness,
anchor, pin changes invalidate them (FactorizationCount is the observable)."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
mesh = Sphere(ThetaResolution=48, PhiResolution=48)
stiff = T.add_array(mesh, 'Stiffness', 'CELLS', "1 + (np.arange(n) % 7)")
stiff2 = T.add_array(stiff, 'Stiffness2', 'POINTS', "1 + X[:, 2]**2")
sel = IDSelectionSource(IDs=[0, 10, 0, 2000], FieldType='CELL')
d = simple.MaterialDeform(Input=stiff2, Selection=sel)
d.PinnedAnchors = [0]
d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 30]


def count():
    d.UpdatePipeline()
    d.UpdatePropertyInformation()
    return d.GetPropertyValue("FactorizationCount")


def points():
    return np.array(T.fetch(d).Points, dtype=float)


c0 = count()
check(c0 == 1, f"first update factors once (count {c0})")
X1 = points()
for prop, value in [("AnchorRotations", [0, 0, 1, 10, 1, 0, 0, 60]), ("AnchorScales", [1.0, 1.7]),
                    ("AnchorTranslations", [0, 0.2, 0, 0, 0, 0])]:
    setattr(d, prop, value)
    X2 = points()
    check(count() == c0 and np.abs(X2 - X1).max() > 1e-3, f"changing {prop} moves the mesh without refactoring")
    X1 = X2

changes = [
    ("PinnedAnchors", lambda: setattr(d, "PinnedAnchors", [0, 1])),
    ("ShearStiffness", lambda: setattr(d, "ShearStiffness", ['CELLS', 'Stiffness'])),
    ("BendingStiffness", lambda: setattr(d, "BendingStiffness", ['POINTS', 'Stiffness2'])),
    ("selection ids", lambda: setattr(sel, "IDs", [0, 10, 0, 2001])),
    ("mesh", lambda: setattr(mesh, "ThetaResolution", 40)),
    ("stiffness values", lambda: setattr(stiff, "Script", stiff.Script.replace("% 7", "% 5"))),
]
expected = c0
for name, change in changes:
    change()
    expected += 1
    got = count()
    check(got == expected, f"changing the {name} refactors (count {got}, expected {expected})")
    d.AnchorRotations = [0, 0, 1, 5, 0, 0, 1, 25]
    got = count()
    check(got == expected, f"...and a rotation change after it does not (count {got})")
    d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 30]
    count()

T.finish()
