#include "Transforms.h"

#include <cmath>
#include <limits>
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

namespace
{
constexpr double kDegrees = 180.0 / M_PI;
constexpr double kRadians = M_PI / 180.0;

/// R = Rz Rx Ry as a quaternion (the product of Eigen's AngleAxis is one).
Eigen::Quaterniond quaternion_from_euler_zxy_degrees(const Eigen::Vector3d& euler)
{
  return Eigen::AngleAxisd(euler.z() * kRadians, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(euler.x() * kRadians, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(euler.y() * kRadians, Eigen::Vector3d::UnitY());
}
}

Eigen::Matrix3d rotation_from_euler_zxy_degrees(const Eigen::Vector3d& euler)
{
  return quaternion_from_euler_zxy_degrees(euler).toRotationMatrix();
}

AxisAngleDegrees axis_angle_from_euler_zxy_degrees(const Eigen::Vector3d& euler)
{
  AxisAngleDegrees r;
  if (!euler.allFinite())
  {
    r.axis.setConstant(std::numeric_limits<double>::quiet_NaN());
    r.angleDegrees = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // Via the quaternion, not the matrix: Eigen's matrix-free path is exact for 180-degree turns.
  const Eigen::AngleAxisd aa(quaternion_from_euler_zxy_degrees(euler));
  if (aa.angle() != 0.0)
  {
    r.axis = aa.axis();
    r.angleDegrees = aa.angle() * kDegrees;
  }
  return r;
}

Eigen::Vector3d euler_zxy_degrees_from_axis_angle(const Eigen::Vector3d& axis, double angleDegrees)
{
  if (!axis.allFinite() || !std::isfinite(angleDegrees))
  {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  AnchorTransform t;
  t.axis = axis;
  t.angleDegrees = angleDegrees;
  const Eigen::Matrix3d R = rotation_from_vector(log_transform(t).rotationVector);
  // R = Rz(c) Rx(a) Ry(b): row 2 is (-cos a sin b, sin a, cos a cos b); column 1 is
  // (-sin c cos a, cos c cos a, sin a).
  const double cosA = std::hypot(R(0, 1), R(1, 1));
  const double a = std::atan2(R(2, 1), cosA);
  // Gimbal lock (a = +-90): R(0, 0) = cos(c +- b), R(1, 0) = sin(c +- b); put it all in c.
  const double c = cosA > 1e-12 ? std::atan2(-R(0, 1), R(1, 1)) : std::atan2(R(1, 0), R(0, 0));
  // b from what is left, Ry(b) = Rx(a)^T Rz(c)^T R: near the lock c's error (about
  // 1e-16 / cos a) is a turn about nearly the same axis as b's, and this absorbs it.
  const Eigen::Matrix3d Ry =
    (Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .transpose() *
    R;
  const double b = std::atan2(Ry(0, 2), Ry(0, 0));
  return Eigen::Vector3d(a, b, c) * kDegrees;
}
} // namespace mdcore
