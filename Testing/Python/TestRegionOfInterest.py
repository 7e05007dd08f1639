"""RegionOfInterest (input port 2) of MaterialDeform and AnisotropicDeform: only the region's
faces are solved; its boundary points and everything outside keep their rest positions
exactly; a region of every cell changes nothing; the region is part of the cache key; a
region of nothing is an error; anchors outside it are ignored with a warning."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
messages = T.Messages()
mesh = Sphere(ThetaResolution=64, PhiResolution=64)
rest = T.fetch(mesh)
X0 = np.array(rest.Points, dtype=float)
conn = np.array(rest.GetPolys().GetConnectivityArray()).reshape(-1, 3)
centroid = X0[conn].mean(axis=1)
m = len(conn)


def ids(cells):
    return [v for c in cells for v in (0, int(c))]


# Anchors: a cap around the north pole (rotated) and a band below the equator (not pinned:
# without a region the gauge moves the whole sphere, with one the boundary holds it).
north = np.flatnonzero(centroid[:, 2] > 0.45)
band = np.flatnonzero((centroid[:, 2] > -0.12) & (centroid[:, 2] < -0.08))
anchors = IDSelectionSource(IDs=ids(north) + ids(band), FieldType='CELL')
upper = np.flatnonzero(centroid[:, 2] > -0.2)  # the region: everything above z = -0.2
roi = IDSelectionSource(IDs=ids(upper), FieldType='CELL')


def deform(kind, region):
    d = getattr(simple, kind)(Input=mesh, Selection=anchors)
    if region is not None:
        d.RegionOfInterest = region
    d.AnchorRotations = [1, 0, 0, 50, 0, 0, 1, 0]
    messages.watch(d)
    return d


def points(d):
    return np.array(T.fetch(d).Points, dtype=float)


in_region = np.zeros(len(X0), bool)
outside = np.zeros(len(X0), bool)
mask = np.zeros(m, bool)
mask[upper] = True
in_region[conn[mask].ravel()] = True
outside[conn[~mask].ravel()] = True
fixed = ~in_region | outside  # boundary points and points of no region face
interior = in_region & ~outside

for kind in ("MaterialDeform", "AnisotropicDeform"):
    d = deform(kind, roi)
    X = points(d)
    check(np.array_equal(X[fixed], X0[fixed]), f"{kind}: boundary and outside points keep their rest positions exactly "
          f"({fixed.sum()} points)")
    moved = np.linalg.norm(X - X0, axis=1)[interior].max()
    check(moved > 0.1, f"{kind}: the region's interior moves (max {moved:.3f})")
    check(not messages.take(), f"{kind}: no messages")

# A region of every cell is the whole mesh.
whole = deform("MaterialDeform", None)
every = deform("MaterialDeform", IDSelectionSource(IDs=ids(range(m)), FieldType='CELL'))
Xw, Xe = points(whole), points(every)
check(np.abs(Xw - Xe).max() <= 1e-12 * np.abs(Xw).max(), "a region of every cell gives the whole-mesh result")
moved_fixed = np.abs(Xw[fixed] - X0[fixed]).max()
check(moved_fixed > 1e-2, f"... and without the region the points it fixes move ({moved_fixed:.3f})")

# Cache: a transform change reuses the factorizations, a region change refactors once.
d = deform("MaterialDeform", roi)
d.UpdatePipeline()
d.UpdatePropertyInformation()
c0 = d.GetPropertyValue("FactorizationCount")
d.AnchorRotations = [1, 0, 0, 20, 0, 0, 1, 0]
d.UpdatePipeline()
d.UpdatePropertyInformation()
check(d.GetPropertyValue("FactorizationCount") == c0, "transform change with a region: no refactorization")
roi2 = IDSelectionSource(IDs=ids(np.flatnonzero(centroid[:, 2] > -0.3)), FieldType='CELL')
d.RegionOfInterest = roi2
d.UpdatePipeline()
d.UpdatePropertyInformation()
check(d.GetPropertyValue("FactorizationCount") == c0 + 1, "another region: one refactorization")
messages.take()

# A region of nothing: a clear error naming the input.
bad = deform("MaterialDeform", IDSelectionSource(IDs=[0, m + 10, 0, m + 20], FieldType='CELL'))
bad.UpdatePipeline()
text = messages.take()
check("RegionOfInterest selects no triangles" in text, f"empty region: error ({text.strip()[:120]})")

# An anchor outside the region: ignored with a warning naming it.
low = IDSelectionSource(IDs=ids(np.flatnonzero(centroid[:, 2] < -0.45)), FieldType='CELL')
d = simple.MaterialDeform(Input=mesh, Selection=AppendSelections(Input=[anchors, low]))
messages.watch(d)
d.RegionOfInterest = roi
d.AnchorRotations = [1, 0, 0, 50, 0, 0, 1, 0, 0, 0, 1, 90]
d.PinnedAnchors = [1]
X = points(d)
text = messages.take()
check("anchor 2 has no cells inside the region of interest" in text, f"outside anchor: warning ({text.strip()[:120]})")
check(np.array_equal(X[fixed], X0[fixed]), "... and the outside still keeps its rest positions")
T.finish()
