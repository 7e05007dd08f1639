// Principal axes of a triangulated surface, for orientation-independent anisotropic frames.
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
/// Principal axes of the surface (area-weighted second moments, exact per triangle).
/// Inputs: V #V by 3, F #F by 3. Output: rows are the unit axes, largest moment first.
/// Signs: each of the first two axes points where the area-weighted third moment of the
/// face centroids is positive; the third is their cross product (right-handed). Rotating the
/// mesh by R rotates the axes by R, unless the shape is symmetric: then `warning` says
/// which axis is ambiguous (equal moments, or no third moment to fix a sign).
Eigen::Matrix3d principal_axes(const Points& V, const Faces& F, std::string* warning = nullptr);
} // namespace mdcore
