"""End-to-end pvpython timing: UpdatePipeline after a rotation change (cache hit), on
generated spheres of about 15k, 60k and 230k faces. Prints a table.

    pvpython --force-offscreen-rendering Testing/Bench/bench_pvpython.py <MaterialDeformation.so>
"""
import os
import statistics
import sys
import time

from paraview.simple import *  # noqa: F401,F403

# Absolute: ParaView 5.13 (Debian 13) does not load a plugin given by a relative path; 5.11 does.
LoadPlugin(os.path.abspath(sys.argv[1]), remote=False, ns=globals())
print(f"{'faces':>8} {'prepare ms':>11} {'update ms (median of 20)':>25} {'update ms (min)':>16}")
for resolution in (88, 174, 340):
    mesh = Sphere(ThetaResolution=resolution, PhiResolution=resolution)
    mesh.UpdatePipeline()
    faces = mesh.GetDataInformation().GetNumberOfCells()
    d = MaterialDeform(Input=mesh, Selection=IDSelectionSource(IDs=[0, 1, 0, faces // 2], FieldType='CELL'))
    d.PinnedAnchors = [0]
    t0 = time.perf_counter()
    d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 10]
    d.UpdatePipeline()
    prepare = (time.perf_counter() - t0) * 1e3
    times = []
    for i in range(20):
        d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 11 + i]
        t0 = time.perf_counter()
        d.UpdatePipeline()
        times.append((time.perf_counter() - t0) * 1e3)
    print(f"{faces:>8} {prepare:>11.1f} {statistics.median(times):>25.2f} {min(times):>16.2f}")
    Delete(d)
