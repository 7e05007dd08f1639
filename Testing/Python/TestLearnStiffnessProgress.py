"""LearnStiffness reports progress across the poses (also while it visits the time steps of a
temporal source) and an abort stops it cleanly: empty output, no crash, the next run works."""
import numpy as np

import LearnStiffnessTesting as L
import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
work = L.scratch_dir("learn_progress")
V, F = L.tube(n_around=48, n_along=90, length=3.0)  # 8.7k faces
rest = XMLPolyDataReader(FileName=[L.write_vtp(f"{work}/rest.vtp", V, F)])
files = L.write_series(work, "pose", L.finger_poses(V, 8, 3), F)

for mode in ("time series", "connections"):
    poses = [OpenDataFile(files)] if mode == "time series" else [XMLPolyDataReader(FileName=[f]) for f in files]
    learn = simple.LearnStiffness(Input=rest, Poses=poses)
    algorithm = learn.GetClientSideObject()
    progress = []
    abort_at = [None]

    def on_progress(obj, event):
        progress.append(obj.GetProgress())
        if abort_at[0] is not None and obj.GetProgress() >= abort_at[0]:
            obj.SetAbortExecuteAndUpdateTime()

    algorithm.AddObserver("ProgressEvent", on_progress)
    out = T.fetch(learn)
    learn.UpdatePropertyInformation()
    check(learn.GetPropertyValue("NumberOfPosesLearned") == 8, f"{mode}: 8 poses learned")
    inner = [p for p in progress if 0.0 < p < 1.0]
    check(len(inner) >= 16, f"{mode}: progress within the run ({len(inner)} events, at least 2 per pose)")
    check(all(b >= a for a, b in zip(progress, progress[1:])), f"{mode}: progress is monotone")
    check(progress[-1] == 1.0, f"{mode}: progress ends at 1")
    reference = np.array(out.CellData["BendingStiffness"])

    # Abort in the middle (after ~3 of the 8 poses).
    progress.clear()
    abort_at[0] = 0.35
    learn.Percentile = 2.0
    out = T.fetch(learn)
    learn.UpdatePropertyInformation()
    check(out.GetNumberOfPoints() == 0 and out.GetCellData().GetNumberOfArrays() == 0,
          f"{mode}: an aborted run gives an empty output")
    after = [p for p in progress if abort_at[0] < p < 1.0]
    check(len(after) <= 1, f"{mode}: the run stops at the abort (progress after it: {after})")
    check(learn.GetPropertyValue("NumberOfPosesLearned") == 0, f"{mode}: nothing learned from an aborted run")

    # The next run (abort cleared) completes, with the same numbers as before the abort.
    abort_at[0] = None
    algorithm.SetAbortExecute(0)
    learn.Percentile = 1.0
    out = T.fetch(learn)
    learn.UpdatePropertyInformation()
    again = np.array(out.CellData["BendingStiffness"]) if out.GetNumberOfPoints() else None
    check(again is not None and np.array_equal(again, reference) and learn.GetPropertyValue("NumberOfPosesLearned") == 8,
          f"{mode}: the run after an abort completes and reproduces the fields")
T.finish()
