"""Runs inside the `paraview` GUI (--script): MaterialDeform with a drag anchor; the target (the
InteractiveHandle widget's WorldPosition) starts at the anchor's centroid and is then moved up,
and the output's bounds follow; the render view with the handle widget is compared with a
baseline image. Arguments (after --script): the baseline PNG and an output directory, passed
in the environment as GUI_DRAG_BASELINE and GUI_DRAG_OUTPUT."""
import os

import paraview.simple as s

ok = True


def check(condition, what):
    global ok
    print(("ok   " if condition else "FAIL ") + what)
    ok = ok and condition


strip = s.Triangulate(Input=s.Plane(XResolution=40, YResolution=4, Origin=[0, 0, 0], Point1=[10, 0, 0],
                                    Point2=[0, 1, 0]))
# The end columns of quads (quad q = 40 row + column, triangles 2q and 2q + 1).
near = [v for row in range(4) for c in (80 * row, 80 * row + 1) for v in (0, c)]
far = [v for row in range(4) for c in (80 * row + 78, 80 * row + 79) for v in (0, c)]
sel = s.IDSelectionSource(IDs=near + far, FieldType='CELL')
d = s.MaterialDeform(Input=strip, Selection=sel, PinnedAnchors=[0], DragAnchor=1)
d.UpdatePipeline()
d.UpdatePropertyInformation()
centroid = list(d.GetPropertyValue("DragAnchorCentroid"))
d.TargetPosition = centroid  # the handle starts at the drag anchor's centroid
d.UpdatePipeline()
b0 = d.GetDataInformation().GetBounds()
check(abs(b0[3] - 1.0) < 1e-6 and abs(b0[1] - 10.0) < 1e-6, f"target at the centroid: the rest bounds {b0}")

view = s.GetActiveViewOrCreate('RenderView')
view.ViewSize = [640, 400]
view.OrientationAxesVisibility = 0
s.Show(d, view)
s.SetActiveSource(d)  # the properties panel shows its handle widget in the active view
d.TargetPosition = [centroid[0] - 1.0, centroid[1] + 3.0, centroid[2]]  # drag the handle up
s.Render(view)
b1 = d.GetDataInformation().GetBounds()
print("bounds before", b0, "after", b1)
check(b1[3] > b0[3] + 2.0 and b1[1] < b0[1], "moving the target up bends the strip up (ymax +2, xmax shrinks)")
d.UpdatePropertyInformation()
check(d.GetPropertyValue("FactorizationCount") == 1, "the drag reuses the factorization")
view.CameraPosition = [5, 2, 30]
view.CameraFocalPoint = [5, 2, 0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 4.5
s.Render(view)
out = os.environ.get("GUI_DRAG_OUTPUT", ".")
shot = os.path.join(out, "TestGUIDrag.png")
s.SaveScreenshot(shot, view, ImageResolution=[640, 400])
baseline = os.environ.get("GUI_DRAG_BASELINE", "")
if os.path.isfile(baseline):
    from vtkmodules.vtkTestingRendering import vtkTesting
    t = vtkTesting()
    t.AddArgument("-V")
    t.AddArgument(baseline)
    t.AddArgument("-T")
    t.AddArgument(out)
    result = t.RegressionTest(shot, 0.15)
    check(result == vtkTesting.PASSED, f"the view with the handle widget matches {baseline}")
else:
    check(False, f"baseline {baseline!r} missing; the new image is {shot}")
print("GUI-DRAG-" + ("OK" if ok else "FAILED"))
