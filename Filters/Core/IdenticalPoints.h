// Groups of points with identical coordinates: the exact pass of the filters' weld
// (MergePoints), ahead of VTK's tolerance locator.
#pragma once

#include "LargeBuffer.h"

#include <cstdint>
#include <vector>

namespace mdcore
{
/// The points of `xyz` (n rows x, y, z, row-major; every value finite) grouped by equal
/// coordinates (as `==` compares them, so +0 and -0 are equal).
/// Output: groupOfPoint (n) the group of every point, groups numbered in the order of their
/// first points; firstPoint (#groups, ascending) the lowest-numbered point of every group.
/// One open-addressing hash insertion per point: several times faster than vtkMergePoints on
/// triangle soups (the bench's "identical points" table), which is why it is hand-written.
/// groupOfPoint is a LargeVector: on huge pages, its first touch is cheaper.
template<typename Scalar>
void group_identical_points(const Scalar* xyz,
  long long n,
  LargeVector<int>& groupOfPoint,
  std::vector<long long>& firstPoint);

extern template void group_identical_points<float>(const float*, long long, LargeVector<int>&, std::vector<long long>&);
extern template void group_identical_points<double>(const double*,
  long long,
  LargeVector<int>&,
  std::vector<long long>&);
} // namespace mdcore
