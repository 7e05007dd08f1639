"""Runs inside the `paraview` GUI (--script), where the plugin's pqMaterialDeformBehavior is
active (it is not in pvpython). Checks, with measured values:
(a) a MaterialDeform applied with DragAnchor -1, then DragAnchor = 1: TargetPosition (the
    InteractiveHandle widget's WorldPosition) is anchor 1's rest centroid (AnchorCentroids of
    the last execution) at once, before any update; the next execution is the rest shape;
(b) DragAnchor set before the first execution (and a source created with DragAnchor = 1): the
    one-off correction after the first execution puts the target at the centroid and pushes it;
(c) moving the target bends the strip (output bounds), reuses the factorization, and is not
    undone by the behaviour;
(d) ActiveAnchor = 1 and a box rotation/scale/position: AnchorRotations/AnchorScales/
    AnchorTranslations entry 1 hold the equivalent axis-angle (vtkTransform RotateZ, RotateX,
    RotateY), geometric-mean scale and translation (1e-9), entry 0 is untouched, and the output
    equals that of a filter given only the tables;
(e) ActiveAnchor = 0 initialises the box from table entry 0, and back to 1 from entry 1;
also: AnisotropicDeform gets the same handle behaviour, bad indices change nothing;
then the render view with the handle widget is compared with a baseline image and, for
MaterialDeform.GUI.Panel, the properties panel showing the handle's group (Testing/GUI).
Environment: GUI_DRAG_BASELINE (PNG), GUI_DRAG_OUTPUT (directory), GUI_DRAG_EXPECT_REMOTE (the
client/server run checks its session), and for the panel
MATERIALDEFORM_GUI_PANEL_BASELINE / _OUTPUT (read by the MaterialDeformGUITesting plugin)."""
import math
import os

import numpy as np
import paraview.simple as s
from paraview import servermanager as sm
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkCommonTransforms import vtkTransform

ok = True


def check(condition, what):
    global ok
    print(("ok   " if condition else "FAIL ") + what)
    ok = ok and bool(condition)


def close(a, b, tol=1e-9):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * (1.0 + np.abs(b))))


def points(proxy):
    proxy.UpdatePipeline()
    return np.array(dsa.WrapDataObject(sm.Fetch(proxy)).Points, dtype=float)


def centroids(proxy):
    proxy.UpdatePropertyInformation()
    return np.array(proxy.GetPropertyValue("AnchorCentroids"), dtype=float).reshape(-1, 3)


strip = s.Triangulate(Input=s.Plane(XResolution=40, YResolution=4, Origin=[0, 0, 0], Point1=[10, 0, 0],
                                    Point2=[0, 1, 0]))
# The end columns of quads (quad q = 40 row + column, triangles 2q and 2q + 1).
near = [v for row in range(4) for c in (80 * row, 80 * row + 1) for v in (0, c)]
far = [v for row in range(4) for c in (80 * row + 78, 80 * row + 79) for v in (0, c)]
sel = s.IDSelectionSource(IDs=near + far, FieldType='CELL')
strip.UpdatePipeline()  # as in the GUI: the input has executed before the filter is made
centre = [5.0, 0.5, 0.0]   # the input's bounds centre: TargetPosition's BoundsDomain default
far_centroid = [9.875, 0.5, 0.0]  # anchor 1's rest centroid (mean of its points)
remote = sm.ActiveConnection.IsRemote()
print("session:", "client/server" if remote else "builtin")
if os.environ.get("GUI_DRAG_EXPECT_REMOTE"):
    check(remote, "connected to a separate pvserver")
view = s.GetActiveViewOrCreate('RenderView')
view.ViewSize = [640, 400]
view.OrientationAxesVisibility = 0

# ---- (b) DragAnchor set before the first execution: the one-off correction
b = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0])
check(close(b.TargetPosition, centre), f"new filter: the target is the bounds centre {list(b.TargetPosition)}")
b.DragAnchor = 1
check(close(b.TargetPosition, centre), "DragAnchor before any execution: the anchors are unknown, target unchanged")
s.Show(b, view)
s.Render(view)  # executes with the centre as target, then the behaviour corrects the target
check(close(b.TargetPosition, far_centroid), f"after the first execution the target is the centroid "
      f"{list(b.TargetPosition)}")
b.UpdatePipeline()
bb = b.GetDataInformation().GetBounds()
check(close(bb, [0, 10, 0, 1, 0, 0], 1e-6), f"... and pushed: the next execution is the rest shape {bb}")
c = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0], DragAnchor=1)  # Python keywords
c.UpdatePipeline()
check(close(c.TargetPosition, far_centroid), "created with DragAnchor = 1: corrected after the first execution")
s.Delete(c)
s.Hide(b, view)
s.Delete(b)

# ---- bad indices: the behaviour does nothing (the server reports the error). On a separate
# filter, before d: after a failed execution ParaView 5.11 does not re-render the source until
# it is updated explicitly (the same in pvpython), and switching the active source away and back
# hides the handle widget (pqInteractivePropertyWidgetAbstract keeps the hidden state).
e = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0])
e.UpdatePipeline()
e.DragAnchor = 1
e.TargetPosition = [8.875, 3.5, 0.0]
e.DragAnchor = 9
check(close(e.TargetPosition, [8.875, 3.5, 0.0]), "DragAnchor beyond the anchors: the handle stays")
e.UpdatePipeline()
check(close(e.TargetPosition, [8.875, 3.5, 0.0]), "... also after the (failing) execution")
e.DragAnchor = 1
e.ActiveAnchor = 9
e.ActiveAnchorRotation = [0, 0, 45]
check(len(e.AnchorRotations) == 0 and len(e.AnchorScales) == 0, "ActiveAnchor beyond the anchors: tables untouched")
s.Delete(e)

# AnisotropicDeform inherits MaterialDeform's properties: the behaviour serves it too.
an = s.AnisotropicDeform(Input=strip, Selection=sel, PinnedAnchors=[0])
an.UpdatePipeline()
an.DragAnchor = 1
check(close(an.TargetPosition, far_centroid), f"AnisotropicDeform: DragAnchor = 1 puts the target at the centroid "
      f"{list(an.TargetPosition)}")
s.Delete(an)

# ---- (a) DragAnchor changed after an execution: the handle jumps at once
d = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0])
s.Show(d, view)
s.SetActiveSource(d)  # the properties panel shows its handle widget in the active view
s.Render(view)
known = centroids(d)
check(known.shape == (2, 3) and close(known[1], far_centroid), f"AnchorCentroids {known.tolist()}")
d.DragAnchor = 1
check(close(d.TargetPosition, known[1]), f"DragAnchor = 1: TargetPosition is anchor 1's centroid before any "
      f"update {list(d.TargetPosition)}")
s.Render(view)
d.UpdatePropertyInformation()
check(close(d.GetPropertyValue("DragAnchorCentroid"), d.TargetPosition), "DragAnchorCentroid = TargetPosition")
b0 = d.GetDataInformation().GetBounds()
check(close(b0, [0, 10, 0, 1, 0, 0], 1e-6), f"target at the centroid: the rest bounds {b0}")
d.UpdatePropertyInformation()
f0 = d.GetPropertyValue("FactorizationCount")

# ---- (c) moving the target
target = [far_centroid[0] - 1.0, far_centroid[1] + 3.0, far_centroid[2]]
d.TargetPosition = target  # drag the handle up
s.Render(view)
b1 = d.GetDataInformation().GetBounds()
print("bounds before", b0, "after", b1)
check(b1[3] > b0[3] + 2.0 and b1[1] < b0[1], "moving the target up bends the strip up (ymax +2, xmax shrinks)")
d.UpdatePropertyInformation()
check(d.GetPropertyValue("FactorizationCount") == f0, "the drag reuses the factorization")
check(close(d.TargetPosition, target), "the behaviour leaves a dragged target alone after the update")
d.DragAnchor = 1  # the same value again: no jump
check(close(d.TargetPosition, target), "setting the same DragAnchor again does not move the handle")

# ---- (d) the active anchor's box written into the tables
a = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0, 1], AnchorRotations=[1, 0, 0, 30],
                     AnchorScales=[1.2], AnchorTranslations=[0, 0.1, 0])
a.UpdatePipeline()
a.ActiveAnchor = 1
check(close(a.ActiveAnchorRotation, [0, 0, 0]) and close(a.ActiveAnchorScale, [1, 1, 1]) and
      close(a.ActiveAnchorPosition, [0, 0, 0]), "ActiveAnchor = 1 (no table entry): the box starts at identity")
euler, scale, position = [10.0, -40.0, 25.0], [1.5, 1.2, 0.9], [0.1, 0.0, -0.2]
a.ActiveAnchorRotation = euler
a.ActiveAnchorScale = scale
a.ActiveAnchorPosition = position
rot = list(a.AnchorRotations)
t = vtkTransform()
t.RotateZ(euler[2])
t.RotateX(euler[0])
t.RotateY(euler[1])
R = np.array([[t.GetMatrix().GetElement(i, j) for j in range(3)] for i in range(3)])
axis, angle = np.array(rot[4:7]), rot[7]
ux = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
Rt = np.eye(3) + math.sin(math.radians(angle)) * ux + (1 - math.cos(math.radians(angle))) * ux @ ux
check(len(rot) == 8 and close(rot[:4], [1, 0, 0, 30]), f"AnchorRotations: entry 0 kept, entry 1 added {rot}")
check(abs(np.linalg.norm(axis) - 1) < 1e-12 and close(Rt, R), "AnchorRotations[1] is the box's rotation "
      "(vtkTransform RotateZ, RotateX, RotateY) as a unit axis and angle")
w, x, y, z = t.GetOrientationWXYZ()
check(close(rot[4:8], [x, y, z, w]), f"... equal to vtkTransform's GetOrientationWXYZ {[x, y, z, w]}")
check(close(a.AnchorScales, [1.2, np.cbrt(np.prod(scale))]), f"AnchorScales[1] = cbrt(sx sy sz) {list(a.AnchorScales)}")
check(close(a.AnchorTranslations, [0, 0.1, 0] + position), f"AnchorTranslations {list(a.AnchorTranslations)}")
tables = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0, 1], AnchorRotations=rot,
                          AnchorScales=list(a.AnchorScales), AnchorTranslations=list(a.AnchorTranslations))
Xa, Xt, X0 = points(a), points(tables), np.array(dsa.WrapDataObject(sm.Fetch(strip)).Points, dtype=float)
err = np.abs(Xa - Xt).max() / np.abs(Xt).max()
check(err < 1e-9 and np.abs(Xa - X0).max() > 0.05, f"the box's output = the tables' output (relative {err:.1e}), "
      "and it deforms")
s.Delete(tables)

# ---- (e) changing the active anchor starts the box from the table
a.ActiveAnchor = 0
check(close(a.ActiveAnchorRotation, [30, 0, 0]) and close(a.ActiveAnchorScale, [1.2] * 3) and
      close(a.ActiveAnchorPosition, [0, 0.1, 0]), f"ActiveAnchor = 0: box from entry 0 "
      f"{list(a.ActiveAnchorRotation)} {list(a.ActiveAnchorScale)} {list(a.ActiveAnchorPosition)}")
check(close(a.AnchorRotations, rot), "... and the tables are not rewritten by it")
a.ActiveAnchor = 1
check(close(a.ActiveAnchorRotation, euler) and close(a.ActiveAnchorScale, [np.cbrt(np.prod(scale))] * 3) and
      close(a.ActiveAnchorPosition, position), f"ActiveAnchor = 1 again: box from entry 1 "
      f"{list(a.ActiveAnchorRotation)}")
s.Delete(a)

# ---- the render view with the handle widget against the baseline
view.CameraPosition = [5, 2, 30]
view.CameraFocalPoint = [5, 2, 0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 4.5
s.SetActiveSource(d)
s.Render(view)
out = os.environ.get("GUI_DRAG_OUTPUT", ".")
shot = os.path.join(out, "TestGUIDrag.png")
s.SaveScreenshot(shot, view, ImageResolution=[640, 400])
baseline = os.environ.get("GUI_DRAG_BASELINE", "")
if os.path.isfile(baseline):
    from vtkmodules.vtkTestingRendering import vtkTesting
    tester = vtkTesting()
    for arg in ("-V", baseline, "-T", out):
        tester.AddArgument(arg)
    result = tester.RegressionTest(shot, 0.15)
    check(result == vtkTesting.PASSED, f"the view with the handle widget matches {baseline}")
else:
    check(False, f"baseline {baseline!r} missing; the new image is {shot}")

print("GUI-DRAG-" + ("OK" if ok else "FAILED"))

if os.environ.get("MATERIALDEFORM_GUI_PANEL_BASELINE"):
    # MaterialDeform.GUI.Panel: the test plugin MaterialDeformGUITesting captures the active
    # source's properties panel (drag group with the handle's TargetPosition) once this script
    # has returned, compares it with the baseline and quits.
    sm.ProxyManager().RegisterProxy("materialdeform_gui_testing", "snapshot", strip)
