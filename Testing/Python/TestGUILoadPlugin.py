"""Runs inside the `paraview` GUI (--script): the plugin loaded at start-up with --plugins must
define all its proxies (AnisotropicDeform inherits MaterialDeform's: a wrong XML order
aborts the GUI), and MaterialDeform must apply and render."""
import paraview.simple as s

mesh = s.Sphere()
d = s.MaterialDeform(Input=mesh, Selection=s.IDSelectionSource(IDs=[0, 3, 0, 50], FieldType='CELL'))
d.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 45]
d.PinnedAnchors = [0]
a = s.AnisotropicDeform(Input=mesh, Selection=s.IDSelectionSource(IDs=[0, 3, 0, 50], FieldType='CELL'))
learn = s.LearnStiffness(Input=mesh, Poses=[mesh])
s.Show(d)
s.Render()
n = d.GetDataInformation().GetNumberOfPoints()
a.UpdatePipeline()
ok = n == mesh.GetDataInformation().GetNumberOfPoints() and n > 0
print("GUI-PLUGIN-" + ("OK" if ok else "FAILED"), n)
