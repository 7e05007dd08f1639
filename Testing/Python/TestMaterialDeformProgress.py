"""Progress is reported during preparation and solve; an abort stops the run cleanly and the
next run still works."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
mesh = Sphere(ThetaResolution=128, PhiResolution=128)
d = simple.MaterialDeform(Input=mesh, Selection=IDSelectionSource(IDs=[0, 3, 0, 9000], FieldType='CELL'))
d.PinnedAnchors = [0]
d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 60]
algorithm = d.GetClientSideObject()
progress = []
abort_at = [None]


def on_progress(obj, event):
    progress.append(obj.GetProgress())
    if abort_at[0] is not None and obj.GetProgress() >= abort_at[0]:
        obj.SetAbortExecuteAndUpdateTime()


algorithm.AddObserver("ProgressEvent", on_progress)
d.UpdatePipeline()
check(len(progress) >= 6, f"preparation reports progress ({len(progress)} events)")
check(all(b >= a for a, b in zip(progress, progress[1:])), "progress is monotone")
check(progress[-1] == 1.0, "progress ends at 1")

# Abort in the middle of the preparation: empty output, no crash, nothing cached.
progress.clear()
abort_at[0] = 0.3
d.PinnedAnchors = [0, 1]
d.UpdatePipeline()
out = T.fetch(d)
check(out.GetNumberOfPoints() == 0, "aborted run gives an empty output")
print("progress after abort:", progress)
after = [p for p in progress if abort_at[0] < p < 1.0]
check(len(after) <= 1, f"run stopped after the abort (progress {progress})")

# Next run (abort cleared) completes and re-prepares.
abort_at[0] = None
algorithm.SetAbortExecute(0)
d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 61]
out = T.fetch(d)
X = np.array(out.Points, dtype=float)
check(out.GetNumberOfPoints() > 0 and np.isfinite(X).all(), "the run after an abort completes")
T.finish()
