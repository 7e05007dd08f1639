"""Extended test on Sumner and Popovic's cat (../shared/data/sumner/cat-poses, next to the
repository; skipped visibly when absent: it prints SKIPPED and exits with 125, which ctest
reports as "Skipped"): the 9 poses open as one OBJ file series with OpenDataFile,
LearnStiffness runs over its time steps, the learned fields are finite, in range and
reproducible, the same as with 9 separate connections, and MaterialDeform reads them."""
import glob
import os
import sys
import time

import numpy as np

import MaterialDeformTesting as T

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
cat = os.path.join(root, "..", "shared", "data", "sumner", "cat-poses")
files = sorted(glob.glob(os.path.join(cat, "cat-0*.obj")))
if not os.path.isfile(os.path.join(cat, "cat-reference.obj")) or len(files) != 9:
    print(f"SKIPPED: the cat poses are not in {os.path.normpath(cat)}")
    sys.exit(125)  # ctest: SKIP_RETURN_CODE

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()

poses = OpenDataFile(files)
check(poses.GetXMLName() == "OBJSeriesReader", f"OpenDataFile([9 .obj]) uses the plugin's OBJ series reader "
      f"({poses.GetXMLName()})")
check(list(poses.TimestepValues) == [float(i) for i in range(9)], f"9 time steps ({poses.TimestepValues})")
reference = OpenDataFile(os.path.join(cat, "cat-reference.obj"))
learn = simple.LearnStiffness(Input=reference, Poses=[poses])
messages.watch(learn)
start = time.perf_counter()
out = T.fetch(learn)
seconds = time.perf_counter() - start
text = messages.take()
learn.UpdatePropertyInformation()
check(learn.GetPropertyValue("NumberOfPosesLearned") == 9, "9 poses learned")
check(not text, "no messages" + (f": {text[:300]}" if text else ""))
check(out.GetNumberOfPoints() == 7207 and out.GetNumberOfCells() == 14410, "the reference cat: 7207 points, 14410 faces")
B = np.array(out.CellData["BendingStiffness"])
S = np.array(out.CellData["ShearStiffness"])
P = np.array(out.PointData["BendingStiffness"])
print(f"cat: learned in {seconds * 1000:.0f} ms including reading 10 OBJ files; bending min {B.min():.4f} "
      f"mean {B.mean():.4f} median {np.median(B):.4f}; shear min {S.min():.4f} mean {S.mean():.4f}; "
      f"{(B < 0.5).mean() * 100:.1f} % of the face edges below 0.5")
ok_range = all(np.isfinite(a).all() and a.min() >= 0.01 and a.max() <= 1.0 for a in (B, S, P))
check(ok_range, "all fields finite and in [0.01, 1]")
check(B.shape == (14410, 3) and S.shape == (14410,) and P.shape == (7207,), "array shapes")
check(B.min() == 0.01 and S.min() == 0.01, "the most flexible values are exactly Epsilon")
check(B.std() > 0.01 and S.std() > 0.01, f"the fields vary (std bending {B.std():.4f}, shear {S.std():.4f})")

# Reproducible: re-running gives the same numbers bit for bit.
learn.Percentile = 2.0
learn.UpdatePipeline()
learn.Percentile = 1.0
again = T.fetch(learn)
check(np.array_equal(np.array(again.CellData["BendingStiffness"]), B) and
      np.array_equal(np.array(again.CellData["ShearStiffness"]), S), "a second run reproduces the fields exactly")

# The same poses as 9 connections.
readers = [OpenDataFile(f) for f in files]
learn9 = simple.LearnStiffness(Input=reference, Poses=readers)
out9 = T.fetch(learn9)
check(np.array_equal(np.array(out9.CellData["BendingStiffness"]), B), "9 connections give the same fields")
# The filter alone (the 9 readers keep their outputs): median of 5 re-executions.
runs = []
for r in range(5):
    learn9.Percentile = 1.0 + 0.1 * (r + 1)
    start = time.perf_counter()
    learn9.UpdatePipeline()
    runs.append(time.perf_counter() - start)
print(f"cat, 9 poses: LearnStiffness alone {np.median(runs) * 1000:.0f} ms (median of 5; readers cached)")
if os.environ.get("MATERIALDEFORM_SANITIZED"):
    print("skip the timing check: sanitized build (ASan + UBSan run several times slower)")
else:
    check(np.median(runs) < 1.0, "the filter alone takes well under a second (benchmark target: 200 ms for the core)")

# Feed into MaterialDeform directly (the array names it reads): a smoke run with two anchors.
deform = simple.MaterialDeform(Input=learn, Selection=IDSelectionSource(IDs=[0, 10, 0, 9000], FieldType="CELL"))
deform.BendingStiffness = ["CELLS", "BendingStiffness"]
deform.ShearStiffness = ["CELLS", "ShearStiffness"]
deform.PinnedAnchors = [0]
deform.AnchorRotations = [0, 0, 1, 0, 0, 0, 1, 30]
messages.watch(deform)
d = T.fetch(deform)
text = messages.take()
X = np.array(d.Points, dtype=float)
check(d.GetNumberOfPoints() == 7207 and np.isfinite(X).all() and "rror" not in text,
      "MaterialDeform runs on the learned cat" + (f": {text[:300]}" if "rror" in text else ""))
T.finish()
