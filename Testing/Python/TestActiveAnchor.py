"""ActiveAnchor: one anchor's transform from the InteractiveBox widget's Position/Rotation/
Scale, equal to the table entry of the same rotation (vtkTransform RotateZ, RotateX, RotateY)
and uniform scale (geometric mean); an update, not a re-preparation; bad values are errors."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkCommonTransforms import vtkTransform  # noqa: E402

check = T.check
messages = T.Messages()
mesh = Sphere(ThetaResolution=48, PhiResolution=48)
sel = IDSelectionSource(IDs=[0, 10, 0, 2000], FieldType='CELL')
box = messages.watch(simple.MaterialDeform(Input=mesh, Selection=sel, PinnedAnchors=[0, 1]))
table = messages.watch(simple.MaterialDeform(Input=mesh, Selection=sel, PinnedAnchors=[0, 1]))


def points(d):
    return np.array(T.fetch(d).Points, dtype=float)


def factorizations(d):
    d.UpdatePipeline()
    d.UpdatePropertyInformation()
    return d.GetPropertyValue("FactorizationCount")


X0 = points(box)
c0 = factorizations(box)
for euler, scale, position in [((30, 0, 0), (1, 1, 1), (0, 0, 0)), ((10, -40, 25), (1.5, 1.2, 0.9), (0.1, 0, -0.2)),
                               ((0, 0, 170), (2, 2, 2), (0, 0.3, 0))]:
    box.ActiveAnchor = 1
    box.ActiveAnchorRotation = list(euler)
    box.ActiveAnchorScale = list(scale)
    box.ActiveAnchorPosition = list(position)
    t = vtkTransform()
    t.RotateZ(euler[2])
    t.RotateX(euler[0])
    t.RotateY(euler[1])
    w, x, y, z = t.GetOrientationWXYZ()
    table.AnchorRotations = [0, 0, 1, 0, x, y, z, w]
    table.AnchorScales = [1, float(np.cbrt(np.prod(scale)))]
    table.AnchorTranslations = [0, 0, 0] + list(position)
    Xb, Xt = points(box), points(table)
    err = np.abs(Xb - Xt).max() / np.abs(Xt).max()
    check(err < 1e-9, f"box {euler} {scale} {position} = table entry (relative {err:.1e})")
    check(np.abs(Xb - X0).max() > 1e-3, "... and it moves the mesh")
check(factorizations(box) == c0, "editing the box is an update (no refactorization)")
box.ActiveAnchor = -1
check(np.abs(points(box) - X0).max() < 1e-12, "ActiveAnchor -1: back to the (empty) tables")
check(not messages.take(), "no messages so far")
box.ActiveAnchor = 5
box.UpdatePipeline()
text = messages.take()
check("ActiveAnchor 5 does not exist (there are 2 anchors" in text, "an ActiveAnchor beyond the anchors is an error")
box.ActiveAnchor = 1
box.ActiveAnchorScale = [1, 0, 1]
box.UpdatePipeline()
text = messages.take()
check("ActiveAnchorScale > 0" in text, "a zero box scale is an error")
T.finish()
