// Girth: the local radius of a shape at each surface point (its distance to the skeleton).
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
struct GirthOptions
{
  /// Rounds of averaging each point's radius with its neighbours' afterwards (the radius of
  /// points on creases, e.g. the rim of a flat cap, is small and noisy).
  int smoothingIterations = 2;
};

/// Local radius at every point: the radius of the largest ball inside the shape that touches
/// the surface at the point (the inscribed medial ball; its centre lies on the medial axis,
/// the shape's skeleton), by the shrinking-ball algorithm of Ma, Bae and Choi (2012) over the
/// mesh points: start with a huge ball tangent at p (centre p + r m, m the inward normal),
/// shrink it through the point nearest to its centre while that point is inside, until no
/// point is. On a sphere or a cylinder of radius R this is R exactly at every point.
/// The inward normal is the area-weighted point normal, flipped if the mesh's signed volume
/// is negative (inward-facing faces).
///
/// Inputs:
///   V  #V by 3 points;  F  #F by 3 triangles (a closed, consistently oriented surface for
///      meaningful values; open or flat parts get the cap below)
/// Output:
///   radius  #V local radii, > 0, at most half the bounding-box diagonal (the cap where the
///           surface does not close around a point); points used by no triangle get the
///           mean of the others
/// Returns a Report: fails for an empty or all-degenerate mesh; aborted if progress said so.
/// O(#V log #V) (a few nearest-point queries per point in a k-d tree).
Report girth(const Points& V,
  const Faces& F,
  Eigen::VectorXd& radius,
  const GirthOptions& options = {},
  const ProgressFunction& progress = {});

/// Spearman's rank correlation of two equally long vectors (ties get their mean rank).
double spearman_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
} // namespace mdcore
