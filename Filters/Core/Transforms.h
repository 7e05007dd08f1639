// Anchor transforms and their log-domain blend (docs/method.md, Log-domain blending; Alexa's
// linear combination).
#pragma once

#include "MeshTypes.h"

#include <Eigen/Geometry>

namespace mdcore
{
/// T_a = scale * R(axis, angle). angleDegrees is not wrapped: 720 is two full turns.
/// translation is used only when the anchor is pinned.
struct AnchorTransform
{
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angleDegrees = 0.0;
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// log T = logScale * I + [rotationVector]x, with rotationVector = angle(rad) * unit axis.
struct LogTransform
{
  double logScale = 0.0;
  Eigen::Vector3d rotationVector = Eigen::Vector3d::Zero();
};

/// Validates one transform; returns an empty string or the reason it is invalid.
/// A zero axis is accepted only with a zero angle (it then means identity).
std::string validate_transform(const AnchorTransform& t);

/// log of a valid transform (no principal-branch wrap).
LogTransform log_transform(const AnchorTransform& t);

/// Rodrigues' formula for the rotation vector r (any length; stable near 0).
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& r);

/// exp(log T) for rotation + uniform scale: exp(logScale) * Rodrigues(rotationVector).
inline Eigen::Matrix3d exp_transform(const LogTransform& l)
{
  return std::exp(l.logScale) * rotation_from_vector(l.rotationVector);
}

/// Matrix of a valid transform, s * R.
inline Eigen::Matrix3d transform_matrix(const AnchorTransform& t)
{
  return exp_transform(log_transform(t));
}

/// A rotation as a unit axis and an angle in degrees (the AnchorRotations table's entry).
struct AxisAngleDegrees
{
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angleDegrees = 0.0;
};

/// ParaView's box widget orientation (and vtkTransform's GetOrientation): Euler angles in
/// degrees euler = (rx, ry, rz) applied as RotateZ(rz), RotateX(rx), RotateY(ry), i.e.
/// R = Rz(rz) Rx(rx) Ry(ry). Returns R.
Eigen::Matrix3d rotation_from_euler_zxy_degrees(const Eigen::Vector3d& euler);

/// The axis-angle of R = Rz(rz) Rx(rx) Ry(ry) (euler as above): a unit axis and an angle in
/// [0, 180] degrees; the identity gives axis (0, 0, 1), angle 0. Non-finite input gives
/// non-finite output.
AxisAngleDegrees axis_angle_from_euler_zxy_degrees(const Eigen::Vector3d& euler);

/// The inverse: Euler angles (rx, ry, rz) in degrees with Rz(rz) Rx(rx) Ry(ry) equal to the
/// rotation of `angleDegrees` about `axis` (any length, normalized here; a zero axis means the
/// identity). rx is in [-90, 90], ry and rz in [-180, 180]. At gimbal lock (rx = +-90, where
/// only rz + ry or rz - ry is defined) ry is 0 and rz carries the rotation.
Eigen::Vector3d euler_zxy_degrees_from_axis_angle(const Eigen::Vector3d& axis, double angleDegrees);
} // namespace mdcore
