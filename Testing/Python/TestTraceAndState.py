"""ParaView's Python trace of a MaterialDeform session is a runnable script, and a saved state
(.pvsm) restores the pipeline: both replayed in a fresh pvpython (plugin found through
PV_PLUGIN_PATH, as a user would have it) give the same output points."""
import os
import subprocess
import sys
import tempfile

import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from paraview import smtrace  # noqa: E402

check = T.check
work = tempfile.mkdtemp(prefix="md_trace_")
plugin = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1].endswith(".so") else None
if plugin is None:
    print("usage: TestTraceAndState.py <MaterialDeformation.so>")
    sys.exit(1)

# ---- a traced session: source, selection, filter, properties, a stiffness array. In
# pvpython the trace records the values given when a proxy is created (in the GUI, every
# Apply is traced).
smtrace.start_trace()
mesh = Sphere(ThetaResolution=40, PhiResolution=40)
stiff = Elevation(Input=mesh)  # point scalar "Elevation" in [0, 1]; +0.5 keeps it > 0
calc = Calculator(Input=stiff, ResultArrayName="Stiffness", Function="Elevation + 0.5")
sel = IDSelectionSource(IDs=[0, 5, 0, 3000], FieldType='CELL')
d = simple.MaterialDeform(Input=calc, Selection=sel, ShearStiffness=['POINTS', 'Stiffness'],
                          BendingStiffness=['POINTS', 'Stiffness'], AnchorRotations=[0, 0, 1, 0, 1, 0, 0, 60],
                          AnchorScales=[1.0, 1.4], PinnedAnchors=[0], OutputWeights=1)
d.UpdatePipeline()
trace = smtrace.stop_trace()
X = np.array(T.fetch(d).Points, dtype=float)
check(trace is not None and "MaterialDeform(" in trace, "the trace creates a MaterialDeform")
for prop in ("AnchorRotations", "AnchorScales", "PinnedAnchors", "ShearStiffness", "BendingStiffness"):
    check(prop in trace, f"the trace sets {prop}")

# ---- saved state
state = os.path.join(work, "session.pvsm")
SaveState(state)


def replay(script_body, name):
    """Runs a script in a fresh pvpython; it must write the deformed points to out.npy."""
    out = os.path.join(work, name + ".npy")
    path = os.path.join(work, name + ".py")
    with open(path, "w") as f:
        f.write(script_body)
        f.write(f"""
import numpy as _np
from paraview import servermanager as _sm
from vtkmodules.numpy_interface import dataset_adapter as _dsa
_d = [p for p in GetSources().values() if p.GetXMLName() == 'MaterialDeform'][0]
_d.UpdatePipeline()
_np.save({out!r}, _np.array(_dsa.WrapDataObject(_sm.Fetch(_d)).Points, dtype=float))
""")
    env = dict(os.environ, PV_PLUGIN_PATH=os.path.dirname(plugin))
    r = subprocess.run([sys.executable if sys.executable.endswith("pvpython") else "pvpython",
                        "--force-offscreen-rendering", path], env=env, capture_output=True, text=True,
                       timeout=300)
    if r.returncode != 0 or not os.path.exists(out):
        print(r.stdout[-2000:], r.stderr[-2000:])
        return None
    return np.load(out)


Xt = replay("from paraview.simple import *\n" + trace, "trace")
check(Xt is not None, "the trace runs in a fresh pvpython")
if Xt is not None:
    err = np.abs(Xt - X).max() / np.abs(X).max()
    check(err <= 1e-12, f"the replayed trace gives the same output (relative {err:.1e})")

Xs = replay(f"from paraview.simple import *\nLoadState({state!r})\n", "state")
check(Xs is not None, "the saved state loads in a fresh pvpython")
if Xs is not None:
    err = np.abs(Xs - X).max() / np.abs(X).max()
    check(err <= 1e-12, f"the restored state gives the same output (relative {err:.1e})")
moved = np.abs(X - np.array(T.fetch(mesh).Points, dtype=float)).max()
check(moved > 0.05, f"the comparison is not vacuous (the mesh moved by {moved:.3f})")
T.finish()
