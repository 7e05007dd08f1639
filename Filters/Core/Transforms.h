// Anchor transforms and their log-domain blend (DESIGN.md section 3, Alexa's linear combination).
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
} // namespace mdcore
