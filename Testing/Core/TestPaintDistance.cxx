// Geodesic distance from source faces (SurfaceDistance.h), against exact distances where
// the surface is developable: a flat grid (geodesic = Euclidean) and a cylinder unrolled.
#include "SurfaceDistance.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

using namespace mdtest;

namespace
{
/// Distance from p to the 2D triangle (a, b, c).
double PointTriangle2D(const Eigen::Vector2d& p,
  const Eigen::Vector2d& a,
  const Eigen::Vector2d& b,
  const Eigen::Vector2d& c)
{
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double s0 = cross(b - a, p - a), s1 = cross(c - b, p - b), s2 = cross(a - c, p - c);
  if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0))
  {
    return 0.0;
  }
  const auto segment = [&](const Eigen::Vector2d& u, const Eigen::Vector2d& v)
  {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({ segment(a, b), segment(b, c), segment(c, a) });
}

/// Exact distance of every point (2D coordinates U, #V by 2) to the union of the flagged
/// faces; `period` > 0 makes the first coordinate periodic (an unrolled cylinder).
Eigen::VectorXd ExactDistance(const Eigen::MatrixX2d& U, const Faces& F, const std::vector<char>& flags, double period)
{
  Eigen::VectorXd D = Eigen::VectorXd::Constant(U.rows(), std::numeric_limits<double>::infinity());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    if (!flags[f])
    {
      continue;
    }
    Eigen::Vector2d a = U.row(F(f, 0)), b = U.row(F(f, 1)), c = U.row(F(f, 2));
    if (period > 0)
    {
      // keep the triangle in one piece across the seam
      for (Eigen::Vector2d* q : { &b, &c })
      {
        if (q->x() - a.x() > period / 2)
          q->x() -= period;
        if (a.x() - q->x() > period / 2)
          q->x() += period;
      }
    }
    for (Eigen::Index p = 0; p < U.rows(); ++p)
    {
      for (int shift = (period > 0 ? -1 : 0); shift <= (period > 0 ? 1 : 0); ++shift)
      {
        const Eigen::Vector2d x = U.row(p).transpose() + Eigen::Vector2d(shift * period, 0.0);
        D[p] = std::min(D[p], PointTriangle2D(x, a, b, c));
      }
    }
  }
  return D;
}

struct ErrorStats
{
  double maxAbs = 0, maxRel = 0, meanRel = 0;
  int count = 0;
};

/// Errors of D against exact over the points with exact distance in [minDistance, maxDistance].
ErrorStats Compare(const Eigen::VectorXd& D, const Eigen::VectorXd& exact, double minDistance, double maxDistance)
{
  ErrorStats s;
  for (Eigen::Index p = 0; p < D.size(); ++p)
  {
    if (exact[p] < minDistance || exact[p] > maxDistance)
    {
      continue;
    }
    const double e = std::abs(D[p] - exact[p]);
    s.maxAbs = std::max(s.maxAbs, e);
    s.maxRel = std::max(s.maxRel, e / exact[p]);
    s.meanRel += e / exact[p];
    ++s.count;
  }
  s.meanRel /= std::max(1, s.count);
  return s;
}

std::vector<char> FacesWhere(const TriangleMesh& mesh, const std::function<bool(const Eigen::RowVector3d&)>& inside)
{
  std::vector<char> flags(mesh.F.rows(), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
  {
    const Eigen::RowVector3d c = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
    flags[f] = inside(c) ? 1 : 0;
  }
  return flags;
}
} // namespace

TEST(PaintDistance, FlatGridDiscIsEuclidean)
{
  const TriangleMesh grid = make_grid(1.0, 1.0, 100, 100); // h = 0.01
  const auto flags =
    FacesWhere(grid, [](const Eigen::RowVector3d& c) { return (c - Eigen::RowVector3d(0.5, 0.5, 0)).norm() < 0.1; });
  const std::vector<int> sources = points_of_faces(grid.F, flags);
  Eigen::VectorXd D;
  ASSERT_TRUE(surface_distance_from_faces(grid.V, grid.F, flags, std::numeric_limits<double>::infinity(), D).ok);
  const Eigen::VectorXd exact = ExactDistance(grid.V.leftCols<2>(), grid.F, flags, 0.0);
  const ErrorStats s = Compare(D, exact, 0.05, 0.3);
  const ErrorStats dijkstra = Compare(edge_distance(grid.V, grid.F, sources), exact, 0.05, 0.3);
  std::printf("flat grid, disc source, 0.05 <= d <= 0.3 (%d points): FMM max rel %.4f mean rel %.4f max abs %.5f; "
              "edge Dijkstra max rel %.4f mean rel %.4f\n",
    s.count,
    s.maxRel,
    s.meanRel,
    s.maxAbs,
    dijkstra.maxRel,
    dijkstra.meanRel);
  EXPECT_GT(s.count, 1000);
  EXPECT_LT(s.maxRel, 0.01);
  EXPECT_GT(dijkstra.maxRel, 3 * s.maxRel); // the edge graph's metrication error
}

TEST(PaintDistance, FlatGridRectangleWithCorners)
{
  const TriangleMesh grid = make_grid(1.0, 1.0, 100, 100);
  const auto flags = FacesWhere(
    grid, [](const Eigen::RowVector3d& c) { return std::abs(c.x() - 0.5) < 0.1 && std::abs(c.y() - 0.5) < 0.05; });
  const std::vector<int> sources = points_of_faces(grid.F, flags);
  Eigen::VectorXd D;
  ASSERT_TRUE(surface_distance_from_faces(grid.V, grid.F, flags, std::numeric_limits<double>::infinity(), D).ok);
  const Eigen::VectorXd exact = ExactDistance(grid.V.leftCols<2>(), grid.F, flags, 0.0);
  const ErrorStats s = Compare(D, exact, 0.05, 0.3);
  std::printf("flat grid, rectangle source: FMM max rel %.4f mean rel %.4f max abs %.5f (%d points)\n",
    s.maxRel,
    s.meanRel,
    s.maxAbs,
    s.count);
  EXPECT_LT(s.maxRel, 0.02);
}

TEST(PaintDistance, JitteredGridStaysClose)
{
  TriangleMesh grid = make_grid(1.0, 1.0, 80, 80);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3 / 80, 0.3 / 80);
  for (Eigen::Index p = 0; p < grid.V.rows(); ++p)
  {
    const double x = grid.V(p, 0), y = grid.V(p, 1);
    if (x > 0 && x < 1 && y > 0 && y < 1)
    {
      grid.V(p, 0) += jitter(rng);
      grid.V(p, 1) += jitter(rng);
    }
  }
  const auto flags =
    FacesWhere(grid, [](const Eigen::RowVector3d& c) { return (c - Eigen::RowVector3d(0.3, 0.4, 0)).norm() < 0.08; });
  Eigen::VectorXd D;
  ASSERT_TRUE(surface_distance_from_faces(grid.V, grid.F, flags, std::numeric_limits<double>::infinity(), D).ok);
  const ErrorStats s = Compare(D, ExactDistance(grid.V.leftCols<2>(), grid.F, flags, 0.0), 0.05, 0.4);
  std::printf(
    "jittered grid (30 %% of h), disc source: max rel %.4f mean rel %.5f (%d points)\n", s.maxRel, s.meanRel, s.count);
  EXPECT_LT(s.maxRel, 0.04); // obtuse triangles fall back to first-order updates
  EXPECT_LT(s.meanRel, 0.002);
}

TEST(PaintDistance, CylinderIsTheUnrolledPlaneNotEuclidean)
{
  const int around = 64, along = 96;
  const double length = 6.0;
  const TriangleMesh tube = make_tube(length, Eigen::VectorXd::Ones(along + 1), around, along, false);
  // The faceted tube unrolls isometrically: ring point j at u = j * chord, v = x.
  const double chord = 2.0 * std::sin(M_PI / around), period = around * chord;
  Eigen::MatrixX2d U(tube.V.rows(), 2);
  for (Eigen::Index p = 0; p < tube.V.rows(); ++p)
  {
    U(p, 0) = static_cast<double>(p % around) * chord;
    U(p, 1) = tube.V(p, 0);
  }
  std::vector<char> flags(tube.F.rows(), 0);
  for (Eigen::Index f = 0; f < tube.F.rows(); ++f)
  {
    // the centroid in unrolled coordinates, across the seam too
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    const Eigen::Vector2d a = U.row(tube.F(f, 0));
    for (int k = 0; k < 3; ++k)
    {
      Eigen::Vector2d q = U.row(tube.F(f, k));
      if (q.x() - a.x() > period / 2)
        q.x() -= period;
      if (a.x() - q.x() > period / 2)
        q.x() += period;
      c += q / 3.0;
    }
    flags[f] = (c - Eigen::Vector2d(0.5 * period, 3.0)).norm() < 0.3 ? 1 : 0;
  }
  const std::vector<int> sources = points_of_faces(tube.F, flags);
  Eigen::VectorXd D;
  ASSERT_TRUE(surface_distance_from_faces(tube.V, tube.F, flags, std::numeric_limits<double>::infinity(), D).ok);
  const Eigen::VectorXd exact = ExactDistance(U, tube.F, flags, period);
  const ErrorStats s = Compare(D, exact, 0.05, 2.0);
  // Straight-line (3D) distance to the patch's points: what a Euclidean falloff would use.
  Eigen::VectorXd euclidean = Eigen::VectorXd::Constant(tube.V.rows(), std::numeric_limits<double>::infinity());
  for (Eigen::Index p = 0; p < tube.V.rows(); ++p)
  {
    for (int q : sources)
    {
      euclidean[p] = std::min(euclidean[p], (tube.V.row(p) - tube.V.row(q)).norm());
    }
  }
  const ErrorStats e = Compare(euclidean, exact, 0.05, 2.0);
  std::printf("cylinder r = 1, disc source r = 0.3, 0.05 <= d <= 2 (%d points): FMM max rel %.4f mean rel %.5f max abs "
              "%.5f; 3D Euclidean max rel %.4f\n",
    s.count,
    s.maxRel,
    s.meanRel,
    s.maxAbs,
    e.maxRel);
  EXPECT_LT(s.maxRel, 0.01);
  EXPECT_GT(e.maxRel, 0.05); // the surface is not flat: Euclidean distance is not geodesic
}

TEST(PaintDistance, MaxDistanceStopsTheSweep)
{
  const TriangleMesh grid = make_grid(1.0, 1.0, 50, 50);
  Eigen::VectorXd all, band;
  ASSERT_TRUE(surface_distance(grid.V, grid.F, { 0 }, std::numeric_limits<double>::infinity(), all).ok);
  ASSERT_TRUE(surface_distance(grid.V, grid.F, { 0 }, 0.3, band).ok);
  for (Eigen::Index p = 0; p < all.size(); ++p)
  {
    if (all[p] <= 0.3)
    {
      EXPECT_EQ(band[p], all[p]);
    }
    else
    {
      EXPECT_TRUE(std::isinf(band[p]));
    }
  }
  EXPECT_NEAR(all[grid.V.rows() - 1], std::sqrt(2.0), 1e-9); // a point source on a flat grid: exact
}

TEST(PaintDistance, ErrorsAndAbort)
{
  const TriangleMesh grid = make_grid(1.0, 1.0, 20, 20);
  Eigen::VectorXd D;
  Report r = surface_distance(grid.V, grid.F, { 5000 }, 1.0, D);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.error, "source point 5000")) << r.error;
  int calls = 0;
  r = surface_distance(grid.V, grid.F, { 0 }, 10.0, D, [&](double) { return ++calls < 3; });
  EXPECT_TRUE(r.aborted);
  EXPECT_EQ(calls, 3);
  // no source: every point unreachable
  ASSERT_TRUE(surface_distance(grid.V, grid.F, {}, 1.0, D).ok);
  EXPECT_TRUE(D.array().isInf().all());
}
