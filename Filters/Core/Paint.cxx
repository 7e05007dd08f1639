#include "Paint.h"

#include <algorithm>
#include <cmath>

namespace mdcore
{
double falloff_weight(double d, double falloff)
{
  if (d <= 0.0)
  {
    return 1.0;
  }
  if (!(falloff > 0.0) || !(d < falloff)) // also d = infinity
  {
    return 0.0;
  }
  const double u = d / falloff;
  return 1.0 - u * u * (3.0 - 2.0 * u);
}

Eigen::VectorXd paint(const Eigen::VectorXd& old,
  const Eigen::VectorXd& target,
  const std::vector<char>& selected,
  const Eigen::VectorXd& distance,
  double falloff,
  PaintMode mode,
  FalloffBlend blend)
{
  Eigen::VectorXd out = old;
  for (Eigen::Index i = 0; i < old.size(); ++i)
  {
    const double w = selected[static_cast<size_t>(i)] ? 1.0
                     : distance.size() > 0            ? falloff_weight(distance[i], falloff)
                                                      : 0.0;
    if (w == 0.0)
    {
      continue;
    }
    const double t = target[i];
    const double painted = mode == PaintMode::Set        ? t
                           : mode == PaintMode::Multiply ? old[i] * t
                           : mode == PaintMode::Min      ? std::min(old[i], t)
                                                         : std::max(old[i], t);
    if (w == 1.0)
    {
      out[i] = painted;
    }
    else if (blend == FalloffBlend::Geometric)
    {
      out[i] = old[i] * std::pow(painted / old[i], w);
    }
    else
    {
      out[i] = old[i] + w * (painted - old[i]);
    }
  }
  return out;
}

Eigen::VectorXd remap(const Eigen::VectorXd& values, const double inRange[2], const double outRange[2])
{
  Eigen::VectorXd out(values.size());
  const double span = inRange[1] - inRange[0];
  for (Eigen::Index i = 0; i < values.size(); ++i)
  {
    double u = span != 0.0 ? (values[i] - inRange[0]) / span : (values[i] >= inRange[0] ? 1.0 : 0.0);
    u = std::clamp(u, 0.0, 1.0);
    out[i] = u == 1.0 ? outRange[1] : outRange[0] + u * (outRange[1] - outRange[0]);
  }
  return out;
}
} // namespace mdcore
