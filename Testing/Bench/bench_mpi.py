"""MPI memory and time of MaterialDeform, ParallelSolver Gather against Distributed (MUMPS).

Driver (plain python3; runs one fresh `mpiexec pvbatch` job per row, so each rank's VmHWM is
that row's peak):

    python3 Testing/Bench/bench_mpi.py <MaterialDeformation.so> [--faces 1000000] [--ranks 1,2]
        [--repeat R]   (R fresh jobs per row, interleaved; then each rank count's peak ratio)

One row (what the driver runs): mpiexec -np N pvbatch bench_mpi.py <plugin.so> --row SOLVER FACES

A row: a sphere of about FACES faces made in parallel (each rank generates its own piece), two
pinned anchors, the preparation (first UpdatePipeline: gather, weights, both factorizations, one
solve) and UPDATES rotation-only updates (one solve each, no refactorization). Per rank: the peak
resident set (VmHWM of /proc/self/status at the end). Prints the table with the load average.
"""
import json
import os
import statistics
import subprocess
import sys
import time

UPDATES = 5


def row(plugin, solver, faces):
    import paraview.simple as simple
    from paraview.simple import LoadPlugin, Sphere, IDSelectionSource, ProgrammableFilter
    from paraview import servermanager as sm
    from vtkmodules.numpy_interface import dataset_adapter as dsa
    import numpy as np

    LoadPlugin(os.path.abspath(plugin), remote=False)
    # Sphere: 2 R (R - 2) triangles for R = Theta = Phi resolution.
    resolution = int(round(1 + (1 + faces / 2) ** 0.5))
    mesh = Sphere(ThetaResolution=resolution, PhiResolution=resolution, Radius=1.0)
    d = simple.MaterialDeform(Input=mesh, Selection=IDSelectionSource(IDs=[-1, 0, -1, 1], FieldType='CELL'))
    d.ParallelSolver = solver
    d.PinnedAnchors = [0]
    d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 10]
    t0 = time.perf_counter()
    d.UpdatePipeline()
    prepare = time.perf_counter() - t0
    times = []
    for i in range(UPDATES):
        d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 11 + i]
        t0 = time.perf_counter()
        d.UpdatePipeline()
        times.append(time.perf_counter() - t0)
    d.UpdatePropertyInformation()
    info = dict(solver=solver, prepare=prepare, update=statistics.median(times),
                factorizations=d.GetPropertyValue("FactorizationCount"),
                distributed=d.GetPropertyValue("ParallelSolverInUse"),
                faces=d.GetDataInformation().GetNumberOfCells())
    # One point per rank with its VmHWM (kB), fetched (appended) to rank 0.
    hwm = ProgrammableFilter(Input=d)
    hwm.Script = """
from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray
from vtkmodules.vtkParallelCore import vtkMultiProcessController
c = vtkMultiProcessController.GetGlobalController()
kb = [int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM')][0]
out = self.GetOutputDataObject(0)
p = vtkPoints(); p.InsertNextPoint(0, 0, 0); out.SetPoints(p)
for name, v in (('HWM', kb), ('Rank', c.GetLocalProcessId() if c else 0)):
    a = vtkDoubleArray(); a.SetName(name); a.InsertNextValue(v); out.GetPointData().AddArray(a)
"""
    data = dsa.WrapDataObject(sm.Fetch(hwm))
    order = np.argsort(np.asarray(data.PointData["Rank"]))
    info["hwm_mb"] = [float(v) / 1024.0 for v in np.asarray(data.PointData["HWM"])[order]]
    print("ROW " + json.dumps(info), flush=True)


def driver(plugin, faces, ranks, repeat):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PMI_"))}
    rows = []
    # Repeats interleave (Gather, Distributed, Gather, ...): a rank's peak moves from job to job
    # with where the allocator's per-thread arenas put an update's buffers.
    for n, solver in [(n, solver) for _ in range(repeat) for n in ranks for solver in ("Gather", "Distributed")]:
        cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-np", str(n), "pvbatch",
               "--force-offscreen-rendering", os.path.abspath(__file__), os.path.abspath(plugin),
               "--row", solver, str(faces)]
        load = os.getloadavg()[0]
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=3600)
        lines = [l for l in r.stdout.splitlines() if l.startswith("ROW ")]
        if r.returncode != 0 or not lines:
            sys.stdout.write(r.stdout[-3000:] + r.stderr[-3000:])
            raise RuntimeError(f"np {n} {solver} failed ({r.returncode})")
        info = json.loads(lines[-1][4:])
        info.update(ranks=n, load=load)
        rows.append(info)
        print(f"np {n} {solver}: done", file=sys.stderr, flush=True)
    print(f"{'ranks':>5} {'solver':>12} {'faces':>8} {'MUMPS':>5} {'prepare s':>9} {'update s':>8} "
          f"{'factorizations':>14}  peak RSS per rank (MB)   load before")
    for r in rows:
        print(f"{r['ranks']:>5} {r['solver']:>12} {r['faces']:>8} {r['distributed']:>5} {r['prepare']:>9.2f} "
              f"{r['update']:>8.3f} {r['factorizations']:>14}  {' '.join(f'{m:.0f}' for m in r['hwm_mb']):<22}"
              f"   {r['load']:.2f}")
    print(f"load average after: {os.getloadavg()[0]:.2f} (1 min)")
    for n in ranks:
        gather = [r["hwm_mb"][0] for r in rows if r["ranks"] == n and r["solver"] == "Gather"]
        dist = [max(r["hwm_mb"]) for r in rows if r["ranks"] == n and r["solver"] == "Distributed"]
        if n > 1 and gather and dist:
            ratios = [d / statistics.median(gather) for d in dist]
            print(f"np {n}: largest Distributed rank {statistics.median(dist):.0f} MB (median of {len(dist)}, "
                  f"{min(dist):.0f}-{max(dist):.0f}) / Gather's rank 0 {statistics.median(gather):.0f} MB "
                  f"(median of {len(gather)}) = {statistics.median(ratios):.3f} "
                  f"({min(ratios):.3f}-{max(ratios):.3f})")


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--row" in args:
        i = args.index("--row")
        row(args[0], args[i + 1], int(args[i + 2]))
    else:
        faces = int(args[args.index("--faces") + 1]) if "--faces" in args else 1000000
        ranks = [int(x) for x in args[args.index("--ranks") + 1].split(",")] if "--ranks" in args else [1, 2]
        repeat = int(args[args.index("--repeat") + 1]) if "--repeat" in args else 1
        driver(args[0], faces, ranks, repeat)
