// Geodesic (along the surface) distance from a set of source points, by fast marching.
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
/// Distance along the surface of a triangle mesh from source points, by fast marching
/// (Kimmel and Sethian 1998): a Dijkstra-like sweep whose update inside a triangle is not
/// restricted to edge paths. Two updates: the planar wavefront through a triangle's two
/// accepted corners (exact for fronts from a line, first order for circular ones), and point
/// sources: every point keeps its 3 nearest source points reached by a straight line in the
/// unfolded triangles, so fronts around a source point or a convex corner of a source patch
/// are exact on developable surfaces (flat, cylinders). Measured in TestPaintDistance.cxx:
/// flat grid, patch of faces: max error 0.6 % (mean < 0.01 %); cylinder: < 0.01 %; 30 %
/// jittered grid: max 2.8 % (obtuse triangles), mean 0.06 %. Edge-Dijkstra: max 41 %,
/// mean 14 % on the same flat grid.
///
/// Inputs:
///   V        #V by 3 points
///   F        #F by 3 triangles
///   sources  indices into V with distance 0 (duplicates allowed; may be empty)
///   maxDistance  stop the sweep beyond this distance (infinity: the whole mesh)
///   progress optional; called with the fraction of points accepted, false aborts
/// Output:
///   D        #V distances; +infinity for points farther than maxDistance, in another
///            connected component than every source, or used by no triangle
/// Returns a Report: fails for a source index outside [0, #V); aborted if progress said so.
/// O(#F log #V) for the whole mesh; only the swept band when maxDistance is finite.
Report surface_distance(const Points& V,
  const Faces& F,
  const std::vector<int>& sources,
  double maxDistance,
  Eigen::VectorXd& D,
  const ProgressFunction& progress = {});

/// Distance from the union of the flagged faces (sourceFaces #F, non-zero = source): their
/// points are at 0 and the front leaves their boundary edges as a line, their corners as a
/// point. Same output and cost as surface_distance; fails if sourceFaces is not #F long.
Report surface_distance_from_faces(const Points& V,
  const Faces& F,
  const std::vector<char>& sourceFaces,
  double maxDistance,
  Eigen::VectorXd& D,
  const ProgressFunction& progress = {});

/// The same distance computed by Dijkstra on the mesh edges (for comparison only: its
/// metrication error does not vanish under refinement).
Eigen::VectorXd edge_distance(const Points& V, const Faces& F, const std::vector<int>& sources);

/// The distinct points of the flagged faces (faceFlags #F, non-zero = flagged), sorted.
std::vector<int> points_of_faces(const Faces& F, const std::vector<char>& faceFlags);

/// Per face, the distance at its centroid, i.e. the mean of its three point distances (the
/// linear interpolant); infinity if any of them is. Output #F.
Eigen::VectorXd face_distance(const Faces& F, const Eigen::VectorXd& D);
} // namespace mdcore
