"""Checks of the installed Debian package, run by .ci/package inside the fresh root with no path
and no environment variable. Argument: pvpython, pvbatch or python3; none in the `paraview` GUI
(--script). Prints PACKAGE-CHECKS-OK <mode> on success, exits non-zero (or prints
PACKAGE-CHECKS-FAILED in the GUI) otherwise."""
import glob
import sys

MODE = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] in ("pvpython", "pvbatch", "python3") else "gui"
# The package's plugin directory: paraview-5.11 on Debian 12, paraview-5.13 on Debian 13.
PLUGIN_DIRS = glob.glob("/usr/lib/x86_64-linux-gnu/paraview-*/plugins/MaterialDeformation")
PLUGIN_DIR = PLUGIN_DIRS[0] if len(PLUGIN_DIRS) == 1 else f"(one plugin directory expected, found {PLUGIN_DIRS})"
failures = []


def check(condition, what):
    print(("CHECK ok   " if condition else "CHECK FAIL ") + f"[{MODE}] {what}", flush=True)
    if not condition:
        failures.append(what)


def wrapped_pipeline():
    """from materialdeformation import ...: a plain VTK pipeline deforms a sphere."""
    import os
    from materialdeformation import vtkAnisotropicDeform, vtkLearnStiffness, vtkMaterialDeform, vtkPaintStiffness
    from vtkmodules.vtkCommonDataModel import vtkSelectionNode
    from vtkmodules.vtkFiltersSources import vtkSelectionSource, vtkSphereSource
    import materialdeformation
    check(materialdeformation.__file__.startswith("/usr/lib/python3/dist-packages/materialdeformation/"),
          f"materialdeformation from {os.path.dirname(materialdeformation.__file__)}")
    check(all(c().IsA("vtkAlgorithm") for c in (vtkAnisotropicDeform, vtkLearnStiffness, vtkPaintStiffness)),
          "vtkAnisotropicDeform, vtkLearnStiffness, vtkPaintStiffness")
    sphere = vtkSphereSource()
    sphere.SetThetaResolution(32)
    sphere.SetPhiResolution(32)
    sphere.Update()
    sel = vtkSelectionSource()
    sel.SetContentType(vtkSelectionNode.INDICES)
    sel.SetFieldType(vtkSelectionNode.CELL)
    sel.AddID(-1, 10)
    sel.AddID(-1, 1000)
    f = vtkMaterialDeform()
    f.SetInputData(sphere.GetOutput())
    f.SetInputConnection(1, sel.GetOutputPort())
    f.SetAnchorRotation(0, 0, 0, 1, 90)
    f.SetAnchorScale(1, 1.5)
    f.Update()
    rest, out = sphere.GetOutput().GetPoints(), f.GetOutput().GetPoints()
    moved = max(abs(out.GetPoint(i)[k] - rest.GetPoint(i)[k]) for i in range(rest.GetNumberOfPoints()) for k in range(3))
    check(out.GetNumberOfPoints() == rest.GetNumberOfPoints() and moved > 0.05,
          f"vtkMaterialDeform deforms a sphere (largest displacement {moved:.3f})")
    with open("/proc/self/maps") as maps:
        libs = {line.split()[-1] for line in maps if "libvtkMaterialDeformFilters" in line}
    check(libs == {PLUGIN_DIR + "/libvtkMaterialDeformFilters.so"}, f"filters library loaded from {sorted(libs)}")


def plugin_manager():
    """The plugin is listed by the plugin manager (what Tools > Manage Plugins shows), is not
    loaded until asked, and loads by name from there."""
    from paraview import servermanager as sm
    import paraview.simple as simple
    info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
    listed = {info.GetPluginName(i): (info.GetPluginFileName(i), info.GetPluginLoaded(i))
              for i in range(info.GetNumberOfPlugins())}
    print("plugins listed:", sorted(listed))
    entry = listed.get("MaterialDeformation")
    check(entry is not None, "the plugin manager lists MaterialDeformation")
    if entry is None:
        return
    import os
    check(os.path.realpath(entry[0]) == PLUGIN_DIR + "/MaterialDeformation.so" and not entry[1],
          f"listed as {entry[0]}, not loaded yet")
    simple.LoadDistributedPlugin("MaterialDeformation", remote=False)  # no ns: into paraview.simple
    check(hasattr(simple, "MaterialDeform"), "LoadDistributedPlugin('MaterialDeformation') adds MaterialDeform")
    mesh = simple.Sphere(ThetaResolution=32, PhiResolution=32)
    d = simple.MaterialDeform(Input=mesh, Selection=simple.IDSelectionSource(IDs=[0, 10, 0, 1000], FieldType='CELL'))
    d.AnchorRotations = [0, 0, 1, 90]
    d.UpdatePipeline()
    d.UpdatePropertyInformation()
    check(d.GetPropertyValue("NumberOfAnchors") == 2, "the MaterialDeform proxy runs (2 anchors)")


try:
    check(len(PLUGIN_DIRS) == 1, f"the plugin directory is {PLUGIN_DIR}")
    if MODE in ("pvpython", "pvbatch", "gui"):
        plugin_manager()
    wrapped_pipeline()
except Exception as error:  # a failure to report, not to hide: it fails the check
    import traceback
    traceback.print_exc()
    check(False, f"exception: {error!r}")

if failures:
    print(f"PACKAGE-CHECKS-FAILED {MODE}: {failures}", flush=True)
    if MODE != "gui":
        sys.exit(1)
else:
    print(f"PACKAGE-CHECKS-OK {MODE}", flush=True)
