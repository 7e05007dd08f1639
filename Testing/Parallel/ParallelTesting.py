"""Helpers for the MPI tests (pvbatch under mpiexec, the script runs on rank 0).

Each test script runs twice: under `mpiexec -np 2 pvbatch script.py plugin.so` (the parallel
run) and, started from that run, as `pvpython script.py plugin.so --serial out.npz` (the
serial reference, computed by the plugin's serial code path in a separate process; the MPI
environment variables are removed so that pvpython does not try to join the MPI job). The
parallel run compares its results with the serial ones, matched by rest position (points) and
rest centroid (cells), since the distributed mesh numbers points and cells differently."""
import os
import subprocess
import sys
import tempfile

import numpy as np

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import vtk_to_numpy

SERIAL = "--serial" in sys.argv
# The parallel solve under test (ParallelSolver) and the ranks expected (CMakeLists.txt sets them).
PARALLEL_SOLVER = os.environ.get("MD_PARALLEL_SOLVER", "Gather")
RANKS = int(os.environ.get("MD_MPI_RANKS", "2"))


def parallel_solver(proxy):
    """Sets the filter's ParallelSolver to the one under test; returns the proxy."""
    proxy.ParallelSolver = PARALLEL_SOLVER
    return proxy


def check_solver_in_use(proxy):
    """With Distributed (in parallel): the last execution really used MUMPS."""
    if SERIAL or PARALLEL_SOLVER != "Distributed":
        return
    proxy.UpdatePropertyInformation()
    check(proxy.GetPropertyValue("ParallelSolverInUse") == 1, "the solve was distributed (MUMPS)")


def load_plugin():
    import paraview.simple as simple
    plugin = [a for a in sys.argv[1:] if a.endswith(".so")]
    if plugin:
        LoadPlugin(plugin[0], remote=False)
    if not hasattr(simple, "MaterialDeform"):
        raise RuntimeError("MaterialDeformation plugin is not loaded: pass its .so")
    return simple


def number_of_ranks():
    return sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()


def serial_output_path():
    return sys.argv[sys.argv.index("--serial") + 1]


def run_serial_reference(script):
    """Runs `script` serially in a child pvpython and returns its saved arrays (npz)."""
    out = os.path.join(tempfile.mkdtemp(prefix="md-mpi-"), "serial.npz")
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PMI_", "HYDRA_"))}
    plugin = [a for a in sys.argv[1:] if a.endswith(".so")]
    cmd = ["pvpython", "--force-offscreen-rendering", script] + plugin + ["--serial", out]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    sys.stdout.write(r.stdout)
    if r.returncode != 0:
        sys.stdout.write(r.stderr)
        raise RuntimeError(f"serial reference run failed ({r.returncode})")
    return dict(np.load(out))


def fetch(proxy):
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy))


def rank_tag(source):
    """Adds cell and point array 'Rank' (the rank that holds the cell or point)."""
    pf = ProgrammableFilter(Input=source)
    pf.Script = """
import numpy as np
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.numpy_interface import dataset_adapter as dsa
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
c = vtkMultiProcessController.GetGlobalController()
r = c.GetLocalProcessId() if c else 0
o = dsa.WrapDataObject(out)
o.CellData.append(np.full(inp.GetNumberOfCells(), r, dtype=np.int32), 'Rank')
o.PointData.append(np.full(inp.GetNumberOfPoints(), r, dtype=np.int32), 'Rank')
"""
    return pf


def cells_per_rank(source, ranks):
    data = fetch(rank_tag(source))
    if data.GetNumberOfCells() == 0:
        return np.zeros(ranks, dtype=int)
    return np.bincount(np.asarray(data.CellData["Rank"]).astype(int), minlength=ranks)


def connectivity(data):
    polys = data.VTKObject.GetPolys()
    return vtk_to_numpy(polys.GetConnectivityArray()).astype(np.int64), \
        vtk_to_numpy(polys.GetOffsetsArray()).astype(np.int64)


def centroids(data):
    X = np.array(data.Points, dtype=float)
    conn, off = connectivity(data)
    out = np.zeros((len(off) - 1, 3))
    for c in range(len(off) - 1):
        out[c] = X[conn[off[c]:off[c + 1]]].mean(axis=0)
    return out


def keys(X, digits=9):
    return [tuple(row) for row in np.round(np.asarray(X, dtype=float), digits)]


def match(par_keys, ser_keys):
    """Index into the serial rows for every parallel row (by equal rounded keys)."""
    where = {k: i for i, k in enumerate(ser_keys)}
    missing = [k for k in par_keys if k not in where]
    if missing:
        raise RuntimeError(f"{len(missing)} parallel rows have no serial counterpart (first {missing[0]})")
    return np.array([where[k] for k in par_keys])


def relative_difference(par, ser):
    par = np.asarray(par, dtype=float)
    ser = np.asarray(ser, dtype=float)
    scale = np.max([np.abs(ser).max(), 1e-300])
    return float(np.abs(par - ser).max() / scale)


failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def finish():
    if failures:
        print(f"{len(failures)} check(s) failed", flush=True)
        sys.exit(1)
    print("all checks passed", flush=True)


def write_pieces(directory, stem, V, F, piece_of_face, ranks=2):
    """Writes V, F as a .pvtp with one .vtp piece per rank (faces by piece_of_face; each piece has
    the points of its faces, in increasing global order, so shared points are duplicated like a
    parallel writer would) and the whole mesh as <stem>_full.vtp. Returns (pvtp, full vtp)."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import LearnStiffnessTesting as L
    names = []
    for r in range(ranks):
        faces = F[piece_of_face == r]
        used = np.unique(faces.ravel())
        local = np.full(len(V), -1, dtype=np.int64)
        local[used] = np.arange(len(used))
        names.append(L.write_vtp(os.path.join(directory, f"{stem}_p{r}.vtp"), V[used], local[faces]))
    pvtp = os.path.join(directory, f"{stem}.pvtp")
    with open(pvtp, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PPolyData" version="0.1" byte_order="LittleEndian">\n'
                '<PPolyData GhostLevel="0">\n<PPoints><PDataArray type="Float64" NumberOfComponents="3"/></PPoints>\n')
        for name in names:
            f.write(f'<Piece Source="{os.path.basename(name)}"/>\n')
        f.write('</PPolyData>\n</VTKFile>\n')
    full = L.write_vtp(os.path.join(directory, f"{stem}_full.vtp"), V, F)
    return pvtp, full
