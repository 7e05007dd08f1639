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
  else if (t.axis.stableNorm() == 0.0 && t.angleDegrees != 0.0)
  {
    why << "rotation axis is zero (with angle " << t.angleDegrees << " degrees)";
  }
  else if (std::abs(t.angleDegrees) > 1e15)
  {
    // Beyond 1e15 degrees one double step of the angle is more than 0.1 degree, and the
    // rotation vector's square overflows long before the blend would notice.
    why << "angle " << t.angleDegrees << " degrees is too large (|angle| must be <= 1e15)";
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
  double n = t.axis.norm();
  if (n == 0.0 || !std::isfinite(n))
  {
    n = t.axis.stableNorm(); // a tiny or huge axis whose squared norm under- or overflows
  }
  if (n > 0.0)
  {
    // Normalize first: angle / n overflows for a tiny (denormal) axis.
    l.rotationVector = (t.angleDegrees * M_PI / 180.0) * (t.axis / n);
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
