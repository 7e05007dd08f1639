// The stiffness paint brush: blend a target field into an existing one near a selection.
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
/// How the target combines with the existing value (before the falloff blend).
enum class PaintMode
{
  Set = 0,      ///< the target
  Multiply = 1, ///< existing * target
  Min = 2,      ///< min(existing, target)
  Max = 3       ///< max(existing, target)
};

/// How values between the selection and the falloff distance are interpolated.
enum class FalloffBlend
{
  Linear = 0,   ///< old + w (new − old)
  Geometric = 1 ///< old^(1 − w) new^w: even steps in the stiffness ratio
};

/// Weight of the stroke at distance d from the selection: 1 at d = 0, 0 at d >= falloff,
/// smoothstep in between (C1, monotone). falloff 0: a hard edge (1 only at d == 0).
double falloff_weight(double d, double falloff);

/// Paints one field (points or cells, any count k):
///   old       k existing values (> 0)
///   target    k target values (> 0; e.g. all Value)
///   selected  k flags: weight 1 there, whatever the distance
///   distance  k distances along the surface from the selection (infinity: unreached);
///             empty: no falloff, only the selected elements change
///   falloff   >= 0
/// Output k values: new = blend(old, mode(old, target), w). Where w is 0 the old value is
/// returned bit for bit; where w is 1 the mode's value is.
Eigen::VectorXd paint(const Eigen::VectorXd& old,
  const Eigen::VectorXd& target,
  const std::vector<char>& selected,
  const Eigen::VectorXd& distance,
  double falloff,
  PaintMode mode,
  FalloffBlend blend);

/// Linear remap of values from inRange [a, b] to outRange [c, d], clamped to the range
/// (a > b inverts the map; a == b maps values >= a to d and the others to c).
Eigen::VectorXd remap(const Eigen::VectorXd& values, const double inRange[2], const double outRange[2]);
} // namespace mdcore
