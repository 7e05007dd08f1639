"""Shared helpers for the pvpython tests: plugin loading, message capture, array access."""
import os
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.numpy_interface import dataset_adapter as dsa


def load_plugin():
    """Loads MaterialDeformation from argv[1] (the .so) unless PV_PLUGIN_PATH already did."""
    import paraview.simple as simple
    if len(sys.argv) > 1 and sys.argv[1].endswith(".so"):
        LoadPlugin(sys.argv[1], remote=False)  # adds the constructors to paraview.simple
    if not hasattr(simple, "MaterialDeform"):
        raise RuntimeError("MaterialDeformation plugin is not loaded: pass its .so or set PV_PLUGIN_PATH")
    return simple


class Messages:
    """Collects the vtkErrorMacro/vtkWarningMacro text of watched filters (builtin session:
    the VTK objects live in this process). Observed messages do not reach the console."""

    def __init__(self):
        self.texts = []

    def watch(self, proxy):
        from vtkmodules.util.misc import calldata_type
        from vtkmodules.util.vtkConstants import VTK_STRING

        @calldata_type(VTK_STRING)
        def collect(obj, event, text):
            self.texts.append(f"{event}: {text}")

        algorithm = proxy.GetClientSideObject()
        algorithm.AddObserver("ErrorEvent", collect)
        algorithm.AddObserver("WarningEvent", collect)
        return proxy

    def take(self):
        text = "\n".join(self.texts)
        self.texts = []
        return text

    def restore(self):
        pass


def fetch(proxy):
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy))


def add_array(source, name, association, values_code, dtype="float64"):
    """A ProgrammableFilter that appends array `name` (association 'CELLS' or 'POINTS')
    computed by `values_code`, a numpy expression of n (the count), X (the points)
    and C (the triangle connectivity, one row per cell)."""
    from paraview.simple import ProgrammableFilter
    pf = ProgrammableFilter(Input=source)
    pf.Script = f"""
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
inp = self.GetPolyDataInput()
out = self.GetPolyDataOutput()
out.ShallowCopy(inp)
X = vtk_to_numpy(inp.GetPoints().GetData()).astype(float)
conn = vtk_to_numpy(inp.GetPolys().GetConnectivityArray())
C = conn.reshape(-1, 3) if conn.size % 3 == 0 else None
n = inp.GetNumberOf{'Cells' if association == 'CELLS' else 'Points'}()
values = np.asarray({values_code}, dtype=np.{dtype})
o = dsa.WrapDataObject(out)
o.{'CellData' if association == 'CELLS' else 'PointData'}.append(values, "{name}")
"""
    return pf


failures = []


def check(condition, what):
    status = "ok  " if condition else "FAIL"
    print(f"{status} {what}")
    if not condition:
        failures.append(what)


def finish():
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
