// Shared Eigen types of the VTK-free numerical core.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <string>
#include <vector>

namespace mdcore
{
/// #V by 3 point coordinates, row-major so a VTK double point buffer maps directly.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F by 3 triangle point indices (counter-clockwise), row-major.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using SparseMatrix = Eigen::SparseMatrix<double>;
/// #F by k blend weights, row-major: one face's weights are contiguous.
using Weights = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Progress callback: fraction in [0, 1]; return false to abort the computation.
using ProgressFunction = std::function<bool(double)>;

/// Outcome of a core computation: ok, or an error that names the culprit; warnings either way.
struct Report
{
  bool ok = true;
  bool aborted = false;
  std::string error;
  std::vector<std::string> warnings;

  Report& fail(std::string message)
  {
    this->ok = false;
    this->error = std::move(message);
    return *this;
  }
};
} // namespace mdcore
