"""Client/server: a pvpython client connects to `mpiexec -np 2 pvserver` (started here), runs
MaterialDeform with a selection made in parallel on the server's 2 ranks, then disconnects and
runs the same pipeline in a builtin (serial) session; the results must agree (1e-9 relative)
and each server rank's output must hold its input piece's cells; a rotation change does not
refactor. MD_PARALLEL_SOLVER chooses ParallelSolver (Gather or Distributed).
Run with pvpython (not under mpiexec): pvpython TestParallelServer.py plugin.so."""
import os
import socket
import subprocess
import sys
import time

import numpy as np

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

import ParallelTesting as T

plugin = [a for a in sys.argv[1:] if a.endswith(".so")][0]
mpiexec = os.environ.get("MD_MPIEXEC", "mpiexec")
pvserver = os.environ.get("MD_PVSERVER", "pvserver")
s = socket.socket()
s.bind(("127.0.0.1", 0))  # not "localhost": a minimal system may have no /etc/hosts
port = s.getsockname()[1]
s.close()
# pvpython may have initialised MPI as a singleton: its variables must not reach mpiexec.
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PMI_"))}
server = subprocess.Popen([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvserver,
                           f"--server-port={port}", "--force-offscreen-rendering"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
line, start = "", time.time()
while "Accepting connection" not in line:
    line = server.stdout.readline()
    if not line and server.poll() is not None or time.time() - start > 120:
        raise RuntimeError("pvserver did not start")
check = T.check


def pipeline(parallel):
    mesh = Sphere(ThetaResolution=40, PhiResolution=24, Radius=0.5)
    arrays = ProgrammableFilter(Input=mesh)
    arrays.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
X = vtk_to_numpy(inp.GetPoints().GetData()).astype(float)
o = dsa.WrapDataObject(out)
o.Points = X
o.PointData.append(1.0 + 9.0 * (X[:, 2] > 0.2), "Bend")
"""
    tagged = T.fetch(T.rank_tag(arrays))
    cent = T.centroids(tagged)
    targets = [np.array([0.5, 0.0, 0.0]), np.array([-0.5, 0.0, 0.0])]
    patch = [i for i in range(len(cent)) if np.min([np.linalg.norm(cent[i] - t) for t in targets]) < 0.08]
    rank = np.asarray(tagged.CellData["Rank"]).astype(int)
    first = {r: int(np.argmax(rank == r)) for r in set(rank.tolist())}
    ids = [v for i in patch for v in (int(rank[i]), i - first[int(rank[i])])]
    d = T.parallel_solver(MaterialDeform(Input=arrays, Selection=IDSelectionSource(IDs=ids, FieldType='CELL')))
    d.BendingStiffness = ['POINTS', 'Bend']
    d.AnchorRotations = [0, 1, 0, 50, 0, 0, 1, -70]
    d.AnchorScales = [1.2, 1.0]
    d.PinnedAnchors = [1]
    out = T.fetch(d)
    X = np.array(out.Points, dtype=float)
    d.AnchorRotations = [0, 1, 0, 20, 1, 0, 0, 30]  # rotation only: the factors are re-used
    X2 = np.array(T.fetch(d).Points, dtype=float)
    d.UpdatePropertyInformation()
    result = dict(rest=np.array(tagged.Points, dtype=float), X=X, X2=X2,
                  cent=cent, anchor=np.array(out.CellData["AnchorId"]),
                  factorizations=d.GetPropertyValue("FactorizationCount"))
    if parallel:
        T.check_solver_in_use(d)
        result["in_cells"] = T.cells_per_rank(arrays, 2)
        result["out_cells"] = T.cells_per_rank(d, 2)
    return result


try:
    Connect("127.0.0.1", port)
    LoadPlugin(plugin, remote=True, ns=globals())
    par = pipeline(True)
    Disconnect()
finally:
    try:
        server.wait(timeout=5)  # pvserver exits when its client disconnects...
    except subprocess.TimeoutExpired:
        server.terminate()  # ...or is stopped here (our own child, by its pid)
        server.wait(timeout=30)
Connect()  # builtin: the serial reference
LoadPlugin(plugin, remote=False, ns=globals())
ser = pipeline(False)
pm = T.match(T.keys(par["rest"]), T.keys(ser["rest"]))
cm = T.match(T.keys(par["cent"]), T.keys(ser["cent"]))
e = T.relative_difference(par["X"], ser["X"][pm])
e2 = T.relative_difference(par["X2"], ser["X2"][pm])
print(f"pvserver (2 ranks, {T.PARALLEL_SOLVER}) vs builtin: max relative difference {e:.3e}, update {e2:.3e}")
print("cells per server rank: input", par["in_cells"].tolist(), "output", par["out_cells"].tolist())
check(e < 1e-9 and e2 < 1e-9, "pvserver result equals the serial one (1e-9 relative), after an update too")
check(par["factorizations"] == 1, f"the rotation change re-used the factorizations (count {par['factorizations']})")
check(np.array_equal(par["anchor"], ser["anchor"][cm]) and par["anchor"].max() == 1, "same anchors")
check(np.array_equal(par["in_cells"], par["out_cells"]) and (par["in_cells"] > 0).all(),
      "each server rank's output has its input piece's cells")
T.finish()
