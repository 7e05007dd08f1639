#include "PrincipalAxes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>

namespace mdcore
{
Eigen::Matrix3d principal_axes(const Points& V, const Faces& F, std::string* warning)
{
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    area += A;
    first += (A / 3.0) * s;
    // Exact integral of x x^T over the triangle.
    second += (A / 12.0) * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  if (!(area > 0.0))
  {
    if (warning)
    {
      *warning = "the surface has no area: principal axes default to X, Y, Z";
    }
    return axes;
  }
  const Eigen::Vector3d mean = first / area;
  const Eigen::Matrix3d covariance = second / area - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Vector3d moments = eig.eigenvalues();  // ascending
  const Eigen::Matrix3d vectors = eig.eigenvectors(); // columns
  std::string ambiguous;
  const double scale = std::max(moments.cwiseAbs().maxCoeff(), 1e-300);
  if (moments[2] - moments[1] < 1e-6 * scale || moments[1] - moments[0] < 1e-6 * scale)
  {
    ambiguous = "two principal moments are equal (a symmetric shape)";
  }
  for (int r = 0; r < 2; ++r)
  {
    Eigen::Vector3d e = vectors.col(2 - r);
    double third = 0.0, norm3 = 0.0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
    {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const double A = 0.5 * (b - a).cross(c - a).norm();
      const double d = e.dot((a + b + c) / 3.0 - mean);
      third += A * d * d * d;
      norm3 += A * std::abs(d * d * d);
    }
    if (std::abs(third) <= 1e-9 * norm3 && ambiguous.empty())
    {
      ambiguous = "the shape is symmetric about a principal plane, so an axis' sign is arbitrary";
    }
    axes.row(r) = (third < 0.0 ? -e : e).transpose();
  }
  axes.row(2) = axes.row(0).cross(axes.row(1)).normalized();
  if (warning)
  {
    *warning = ambiguous.empty() ? std::string() : "principal axes are ambiguous: " + ambiguous;
  }
  return axes;
}
} // namespace mdcore
