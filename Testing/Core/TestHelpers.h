// Shared helpers of the core unit tests: meshes, anchor selection, random fields.
#pragma once

#include "MaterialDeformer.h"
#include "Shapes.h"
#include "Stiffness.h"

#include <Eigen/Dense>

#include <functional>
#include <random>

namespace mdtest
{
using namespace mdcore;

/// Anchor of each face: the first predicate (anchor index = position in the list) that all
/// three of the face's rest points satisfy, or -1.
inline Eigen::VectorXi anchors_where(const TriangleMesh& mesh,
  const std::vector<std::function<bool(const Eigen::RowVector3d&)>>& select)
{
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(mesh.F.rows(), -1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
  {
    for (size_t a = 0; a < select.size(); ++a)
    {
      bool all = true;
      for (int c = 0; c < 3; ++c)
      {
        all = all && select[a](mesh.V.row(mesh.F(f, c)));
      }
      if (all)
      {
        anchor[f] = static_cast<int>(a);
        break;
      }
    }
  }
  return anchor;
}

/// A problem with unit stiffness unless shear/bending are given.
inline DeformProblem make_problem(const TriangleMesh& mesh,
  const Eigen::VectorXi& anchorOfFace,
  int numAnchors,
  std::vector<char> pinned = {},
  Eigen::VectorXd shear = {},
  Eigen::VectorXd bending = {})
{
  DeformProblem p;
  p.rest = mesh.V;
  p.faces = mesh.F;
  p.duals = dual_edges(mesh.F, static_cast<int>(mesh.V.rows()));
  p.shear = shear.size() ? shear : Eigen::VectorXd::Ones(mesh.F.rows());
  p.bending = bending.size() ? bending : Eigen::VectorXd::Ones(static_cast<Eigen::Index>(p.duals.size()));
  p.anchorOfFace = anchorOfFace;
  p.numAnchors = numAnchors;
  p.pinned = pinned.empty() ? std::vector<char>(numAnchors, 0) : pinned;
  return p;
}

inline Eigen::VectorXd random_vector(std::mt19937& rng, Eigen::Index size, double lo, double hi)
{
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i)
  {
    v[i] = u(rng);
  }
  return v;
}

/// Three draws in a fixed order, z first, then y, then x. `Eigen::Vector3d(d(rng), d(rng), d(rng))`
/// leaves the order of the draws to the compiler (gcc draws right to left, clang left to right),
/// so the tests' random data, and the thresholds measured on it, depended on the compiler; this
/// is gcc's order, which the measured numbers come from.
template<typename Draw>
Eigen::Vector3d draw_zyx(Draw&& draw)
{
  const double z = draw();
  const double y = draw();
  const double x = draw();
  return { x, y, z };
}

inline Eigen::Vector3d random_unit(std::mt19937& rng)
{
  std::normal_distribution<double> g;
  Eigen::Vector3d v;
  do
  {
    v = draw_zyx([&] { return g(rng); });
  } while (v.norm() < 1e-3);
  return v.normalized();
}

/// A random transform: random (not normalised) axis, angle in [-200, 200] degrees, scale in
/// [0.5, 2], translation in [-1, 1]^3.
inline AnchorTransform random_transform(std::mt19937& rng)
{
  std::uniform_real_distribution<double> angle(-200.0, 200.0), logScale(std::log(0.5), std::log(2.0)), shift(-1.0, 1.0),
    length(0.3, 3.0);
  AnchorTransform t;
  const Eigen::Vector3d unit = random_unit(rng); // before the length (see draw_zyx)
  t.axis = length(rng) * unit;
  t.angleDegrees = angle(rng);
  t.scale = std::exp(logScale(rng));
  t.translation = draw_zyx([&] { return shift(rng); });
  return t;
}

/// Length of the bounding-box diagonal of the points.
inline double diagonal(const Points& V)
{
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

inline double max_abs_diff(const Points& a, const Points& b)
{
  return (a - b).cwiseAbs().maxCoeff();
}

/// Distinct points of the faces of one anchor.
inline std::vector<int> anchor_points(const Faces& F, const Eigen::VectorXi& anchorOfFace, int a)
{
  std::vector<char> seen;
  std::vector<int> points;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    if (anchorOfFace[f] != a)
    {
      continue;
    }
    for (int c = 0; c < 3; ++c)
    {
      const int p = F(f, c);
      if (static_cast<int>(seen.size()) <= p)
      {
        seen.resize(p + 1, 0);
      }
      if (!seen[p])
      {
        seen[p] = 1;
        points.push_back(p);
      }
    }
  }
  return points;
}

inline Eigen::Vector3d centroid(const Points& V, const std::vector<int>& points)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int p : points)
  {
    c += V.row(p).transpose();
  }
  return c / static_cast<double>(points.size());
}

/// Two meshes side by side in one (the second's indices shifted).
inline TriangleMesh concatenate(const TriangleMesh& a, const TriangleMesh& b)
{
  TriangleMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

inline bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

inline std::string joined(const std::vector<std::string>& lines)
{
  std::string all;
  for (const auto& l : lines)
  {
    all += l + "\n";
  }
  return all;
}
} // namespace mdtest
