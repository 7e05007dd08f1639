"""Runs inside the `paraview` GUI (--script): the plugin loaded at start-up with --plugins must
define all its proxies (AnisotropicDeform inherits MaterialDeform's: a wrong XML order
aborts the GUI), MaterialDeform must apply and render, and a set of OBJ poses must open as one
time series (the plugin's OBJSeriesReader, what the GUI's File > Open uses for a numbered
group) that LearnStiffness learns from."""
import os
import tempfile

import paraview.simple as s

mesh = s.Sphere()
d = s.MaterialDeform(Input=mesh, Selection=s.IDSelectionSource(IDs=[0, 3, 0, 50], FieldType='CELL'))
d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 45]
d.PinnedAnchors = [0]
a = s.AnisotropicDeform(Input=mesh, Selection=s.IDSelectionSource(IDs=[0, 3, 0, 50], FieldType='CELL'))
learn = s.LearnStiffness(Input=mesh, Poses=[mesh])
paint = s.PaintStiffness(Input=mesh, Value=5.0)
paint.UpdatePipeline()
# The Filters menu is built from each proxy's ShowInMenu hint (pqProxyGroupMenuManager).
from paraview import servermanager as sm
categories = {}
for name in ("MaterialDeform", "AnisotropicDeform", "LearnStiffness", "PaintStiffness"):
    hints = sm.ProxyManager().GetPrototypeProxy("filters", name).GetHints()
    menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
    categories[name] = menu.GetAttribute("category") if menu else None
print("menu categories:", categories)
menu_ok = all(c == "Material Deformation" for c in categories.values())
paint_ok = paint.CellData.GetArray("Stiffness") is not None
s.Show(d)
s.Render()
n = d.GetDataInformation().GetNumberOfPoints()
a.UpdatePipeline()
ok = n == mesh.GetDataInformation().GetNumberOfPoints() and n > 0

# Three poses of a square (two triangles), the middle point lifted: pose-01.obj ... pose-03.obj.
work = tempfile.mkdtemp()
files = []
for k in range(1, 4):
    files.append(os.path.join(work, "pose-%02d.obj" % k))
    with open(files[-1], "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 1 1 %g\nv 0 1 0\nf 1 2 3\nf 1 3 4\n" % (0.3 * k))
reference = s.OpenDataFile(os.path.join(work, "pose-01.obj"))
series = s.OpenDataFile(files)
steps = len(series.TimestepValues) if series.TimestepValues else 0
learned = s.LearnStiffness(Input=reference, Poses=[series])
learned.UpdatePipeline()
info = learned.GetDataInformation().DataInformation
has = learned.CellData.GetArray("BendingStiffness") is not None
series_ok = series.GetXMLName() == "OBJSeriesReader" and steps == 3 and has and info.GetNumberOfCells() == 2
print("OBJ series:", series.GetXMLName(), steps, "steps; learned BendingStiffness:", has)
ok = ok and series_ok and menu_ok and paint_ok
print("GUI-PLUGIN-" + ("OK" if ok else "FAILED"), n)
