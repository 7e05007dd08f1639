// The paint brush (Paint.h): exact values where selected, bit-identical elsewhere without a
// falloff; with one, monotone in the surface distance and the old value at the falloff.
#include "Paint.h"
#include "SurfaceDistance.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

using namespace mdtest;

TEST(PaintStiffness, HardEdgeSetsExactlyTheSelection)
{
  std::mt19937 rng(1);
  const Eigen::VectorXd old = random_vector(rng, 100, 0.5, 2.0);
  std::vector<char> selected(100, 0);
  for (int i = 10; i < 20; ++i)
  {
    selected[i] = 1;
  }
  for (PaintMode mode : { PaintMode::Set, PaintMode::Multiply, PaintMode::Min, PaintMode::Max })
  {
    const Eigen::VectorXd out =
      paint(old, Eigen::VectorXd::Constant(100, 3.0), selected, Eigen::VectorXd(), 0.0, mode, FalloffBlend::Linear);
    for (int i = 0; i < 100; ++i)
    {
      const double expect = !selected[i]                  ? old[i]
                            : mode == PaintMode::Set      ? 3.0
                            : mode == PaintMode::Multiply ? old[i] * 3.0
                            : mode == PaintMode::Min      ? std::min(old[i], 3.0)
                                                          : std::max(old[i], 3.0);
      EXPECT_EQ(out[i], expect) << i; // bit for bit
    }
  }
}

TEST(PaintStiffness, FalloffIsMonotoneAndReachesTheOldValue)
{
  const TriangleMesh grid = make_grid(1.0, 1.0, 100, 100);
  std::vector<char> faces(grid.F.rows(), 0);
  for (Eigen::Index f = 0; f < grid.F.rows(); ++f)
  {
    const Eigen::RowVector3d c = (grid.V.row(grid.F(f, 0)) + grid.V.row(grid.F(f, 1)) + grid.V.row(grid.F(f, 2))) / 3;
    faces[f] = (c - Eigen::RowVector3d(0.5, 0.5, 0)).norm() < 0.1;
  }
  const double falloff = 0.25;
  Eigen::VectorXd D;
  ASSERT_TRUE(surface_distance_from_faces(grid.V, grid.F, faces, falloff, D).ok);
  const std::vector<int> points = points_of_faces(grid.F, faces);
  std::vector<char> selected(grid.V.rows(), 0);
  for (int p : points)
  {
    selected[p] = 1;
  }
  const Eigen::VectorXd old = Eigen::VectorXd::Ones(grid.V.rows());
  for (FalloffBlend blend : { FalloffBlend::Linear, FalloffBlend::Geometric })
  {
    const Eigen::VectorXd out =
      paint(old, Eigen::VectorXd::Constant(old.size(), 10.0), selected, D, falloff, PaintMode::Set, blend);
    // Exact distance to the disc of faces ~ |x - c| - 0.1 (up to the staircase): check
    // against the radius from the centre, the values fall monotonically.
    std::vector<std::pair<double, double>> byDistance;
    int reached = 0, violations = 0;
    for (Eigen::Index p = 0; p < grid.V.rows(); ++p)
    {
      EXPECT_TRUE(std::isfinite(out[p]) && out[p] >= 1.0 && out[p] <= 10.0);
      if (selected[p])
      {
        EXPECT_EQ(out[p], 10.0);
      }
      if (!(D[p] < falloff))
      {
        EXPECT_EQ(out[p], 1.0); // bit-identical at and beyond the falloff
        ++reached;
      }
      byDistance.emplace_back(D[p], out[p]);
    }
    std::sort(byDistance.begin(), byDistance.end());
    for (size_t i = 1; i < byDistance.size(); ++i)
    {
      violations += byDistance[i].second > byDistance[i - 1].second * (1 + 1e-14); // round-off of the smoothstep
    }
    EXPECT_EQ(violations, 0);
    EXPECT_GT(reached, 0);
  }
  EXPECT_EQ(falloff_weight(0.0, 0.0), 1.0);
  EXPECT_EQ(falloff_weight(1e-9, 0.0), 0.0);
  EXPECT_EQ(falloff_weight(0.25, 0.25), 0.0);
  EXPECT_NEAR(falloff_weight(0.125, 0.25), 0.5, 1e-15);
  EXPECT_EQ(falloff_weight(std::numeric_limits<double>::infinity(), 1.0), 0.0);
}

TEST(PaintStiffness, GeometricBlendIsEvenInTheRatio)
{
  const Eigen::VectorXd old = Eigen::VectorXd::Ones(1);
  Eigen::VectorXd d(1);
  d << 0.5;
  const Eigen::VectorXd g =
    paint(old, Eigen::VectorXd::Constant(1, 100.0), { 0 }, d, 1.0, PaintMode::Set, FalloffBlend::Geometric);
  const Eigen::VectorXd l =
    paint(old, Eigen::VectorXd::Constant(1, 100.0), { 0 }, d, 1.0, PaintMode::Set, FalloffBlend::Linear);
  EXPECT_NEAR(g[0], 10.0, 1e-12); // w = 0.5: the geometric mean
  EXPECT_NEAR(l[0], 50.5, 1e-12);
}

TEST(PaintStiffness, RemapClampsAndInverts)
{
  Eigen::VectorXd v(5);
  v << -1, 0, 0.5, 1, 2;
  const double in[2] = { 0, 1 }, out[2] = { 0.1, 10 }, inverted[2] = { 1, 0 };
  const Eigen::VectorXd r = remap(v, in, out);
  EXPECT_EQ(r[0], 0.1);
  EXPECT_EQ(r[1], 0.1);
  EXPECT_NEAR(r[2], 5.05, 1e-12);
  EXPECT_EQ(r[3], 10.0);
  EXPECT_EQ(r[4], 10.0);
  const Eigen::VectorXd i = remap(v, inverted, out);
  EXPECT_EQ(i[0], 10.0);
  EXPECT_EQ(i[4], 0.1);
}
