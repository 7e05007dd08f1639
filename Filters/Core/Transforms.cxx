#include "Transforms.h"

#include <cmath>
#include <sstream>

namespace mdcore
{
std::string validate_transform(const AnchorTransform& t)
{
  std::ostringstream why;
  if (!t.axis.allFinite() || !std::isfinite(t.angleDegrees))
  {
    why << "axis/angle is not finite";
  }
  else if (t.axis.norm() == 0.0 && t.angleDegrees != 0.0)
  {
    why << "rotation axis is zero (with angle " << t.angleDegrees << " degrees)";
  }
  else if (!(std::isfinite(t.scale) && t.scale > 0.0))
  {
    why << "scale " << t.scale << " is not > 0";
  }
  else if (!t.translation.allFinite())
  {
    why << "translation is not finite";
  }
  return why.str();
}

LogTransform log_transform(const AnchorTransform& t)
{
  LogTransform l;
  l.logScale = std::log(t.scale);
  const double n = t.axis.norm();
  if (n > 0.0)
  {
    l.rotationVector = (t.angleDegrees * M_PI / 180.0 / n) * t.axis;
  }
  return l;
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& r)
{
  const double theta2 = r.squaredNorm();
  double a, b; // R = I + a [r]x + b [r]x^2
  if (theta2 < 1e-12)
  {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  }
  else
  {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  Eigen::Matrix3d K;
  K << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return Eigen::Matrix3d::Identity() + a * K + b * (K * K);
}
} // namespace mdcore
