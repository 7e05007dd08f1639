"""LearnStiffness bad input: each case gets a clear error naming the pose (index or time) and
the first offending point or cell; nothing crashes; no output arrays are left behind (not even
those of an earlier successful run)."""
import builtins
import os

import numpy as np

import LearnStiffnessTesting as L
import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()
watched = set()


def run(proxy, expect, what):
    """Updates proxy; checks that the messages contain every string of expect and that both
    outputs are empty."""
    if proxy.GetGlobalIDAsString() not in watched:
        messages.watch(proxy)
        watched.add(proxy.GetGlobalIDAsString())
    proxy.UpdatePipeline()
    text = messages.take()
    outs = [T.fetch(proxy) if port == 0 else T.dsa.WrapDataObject(T.sm.Fetch(proxy, idx=1)) for port in (0, 1)]
    messages.take()
    empty = builtins.all(o.GetNumberOfPoints() == 0 and o.GetNumberOfCells() == 0 and o.GetCellData().GetNumberOfArrays() == 0
                and o.GetPointData().GetNumberOfArrays() == 0 for o in outs)
    ok = builtins.all(e in text for e in expect) and empty
    detail = "" if ok else f"\n     got ({'empty' if empty else 'NOT empty'}): {text.strip()[:700]}"
    check(ok, f"{what}: {expect}{detail}")
    first = [line.split("): ", 1)[-1] for line in text.splitlines() if line.startswith("vtkLearnStiffness (")]
    if ok and first:
        print("     message:", first[0][:240])


work = L.scratch_dir("learn_errors")
V, F = L.tube()
rest = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/rest.vtp", V, F)])
good = L.finger_poses(V, 3, 1)
good_files = L.write_series(work, "good", good, F)
good_readers = [XMLPolyDataReader(FileName=[f]) for f in good_files]

# A successful run first: the error cases below must clear its arrays.
learn = simple.LearnStiffness(Input=rest, Poses=good_readers)
messages.watch(learn)
watched.add(learn.GetGlobalIDAsString())
out = T.fetch(learn)
messages.take()
check(out.GetCellData().GetArray("BendingStiffness") is not None, "good poses: fields written")

# No pose at all.
learn.Poses = []
run(learn, ["No poses", "at least one pose"], "no poses")

# A pose with another point count (pose 1 of 3).
V2, F2 = L.tube(n_along=29)
short = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/short.vtp", V2, F2)])
learn.Poses = [good_readers[0], short, good_readers[2]]
run(learn, ["Pose 1 has", f"{len(V2)} points; the reference has {len(V)}", f"point {len(V2)} is the first one missing"],
    "other point count")

# Other triangles: cell 57 uses another point.
F3 = F.copy()
F3[57, 2] = F3[57, 2] + 1
other = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/other.vtp", good[0], F3)])
learn.Poses = [good_readers[0], good_readers[1], other]
run(learn, ["Pose 2: cell 57 is the triangle", f"the reference's cell 57 is ({F[57, 0]}, {F[57, 1]}, {F[57, 2]})"],
    "other triangles")
fewer = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/fewer.vtp", good[0], F[:-2])])
learn.Poses = [fewer]
run(learn, ["Pose 0 has", f"{len(F) - 2} triangles; the reference has {len(F)}"], "fewer triangles")

# A pose with a NaN point.
bad = good[1].copy()
bad[37, 1] = np.nan
nan_reader = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/nan.vtp", bad, F)])
learn.Poses = [good_readers[0], nan_reader]
run(learn, ["Pose 1: point 37 is not finite", "nan"], "NaN point")

# The same NaN pose inside a time series: named by its time value.
series_files = L.write_series(work, "series", [good[0], good[1], bad, good[2]], F)
series = OpenDataFile(series_files)
learn.Poses = [series]
run(learn, ["Pose at time 2 (step 3 of 4): point 37 is not finite"], "NaN point in a time series")

# A time step that fails to load: a truncated file in the series, then a missing one.
broken_files = L.write_series(work, "broken", [good[0], good[1], good[2], good[0]], F)
with open(broken_files[1], "r+b") as f:
    f.truncate(200)
learn.Poses = [OpenDataFile(broken_files)]
run(learn, ["Pose at time 1 (step 2 of 4)", "load"], "truncated file in a time series")
missing_files = L.write_series(work, "missing", [good[0], good[1], good[2]], F)
missing = OpenDataFile(missing_files)
os.remove(missing_files[2])
learn.Poses = [missing]
run(learn, ["Pose at time 2 (step 3 of 3) failed to load"], "missing file in a time series")

# A missing file among several connections: the reader reports it and gives an empty pose.
gone_file = L.write_vtp(f"{work}/gone.vtp", good[0], F)
gone = XMLPolyDataReader(FileName=[gone_file])
messages.watch(gone)
os.remove(gone_file)
learn.Poses = [good_readers[0], gone]
run(learn, ["Pose 1 did not load"], "missing file among connections")

# A degenerate reference face (named by its cell id).
Vd = V.copy()
Vd[F[100, 2]] = 0.5 * (Vd[F[100, 0]] + Vd[F[100, 1]])
area = 0.5 * np.linalg.norm(np.cross(Vd[F[:, 1]] - Vd[F[:, 0]], Vd[F[:, 2]] - Vd[F[:, 0]]), axis=1)
first_flat = int(np.nonzero(area <= 1e-14 * np.sum((Vd.max(axis=0) - Vd.min(axis=0)) ** 2))[0][0])
flat_rest = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/flat.vtp", Vd, F)])
learn_flat = simple.LearnStiffness(Input=flat_rest, Poses=good_readers)
run(learn_flat, [f"Reference cell {first_flat} is degenerate"], "degenerate reference face")

# A reference with a quad, an empty reference, a reference of lines only.
quad = Plane(XResolution=3, YResolution=2)
run(simple.LearnStiffness(Input=quad, Poses=[quad]), ["The reference mesh: cell 0 has 4 points", "needs triangles", "Triangulate"],
    "quads in the reference")
empty = T.add_array(Sphere(), "x", "POINTS", "np.ones(n)")
empty.Script += "\nout.Initialize()\n"
run(simple.LearnStiffness(Input=empty, Poses=good_readers), ["reference mesh (Input) is empty"], "empty reference")
lines = ExtractEdges(Input=rest)
run(simple.LearnStiffness(Input=lines, Poses=good_readers), ["no triangles"], "lines only")

# Parameters out of range.
learn.Poses = good_readers
learn.Percentile = 101.0
run(learn, ["Percentile must be in [0, 100]", "101"], "Percentile 101")
learn.Percentile = 1.0
learn.Epsilon = 0.0
run(learn, ["Epsilon must be in (0, 1]"], "Epsilon 0")
learn.Epsilon = 0.01

# And after all that, the same filter works again.
out = T.fetch(learn)
learn.UpdatePropertyInformation()
check(out.GetCellData().GetArray("ShearStiffness") is not None and learn.GetPropertyValue("NumberOfPosesLearned") == 3,
      "the filter recovers after the errors")
T.finish()
