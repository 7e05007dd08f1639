// Girth (local radius, Girth.h): exact on a sphere and a cylinder, follows a tapering tentacle.
#include "Girth.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mdtest;

namespace
{
/// UV sphere of radius R.
TriangleMesh Sphere(double R, int nu, int nv)
{
  TriangleMesh m;
  m.V.resize(2 + nu * (nv - 1), 3);
  m.V.row(0) << 0, 0, R;
  m.V.row(1) << 0, 0, -R;
  for (int j = 1; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      const double t = M_PI * j / nv, p = 2 * M_PI * i / nu;
      m.V.row(2 + (j - 1) * nu + i) << R * std::sin(t) * std::cos(p), R * std::sin(t) * std::sin(p), R * std::cos(t);
    }
  }
  std::vector<Eigen::RowVector3i> f;
  const auto id = [&](int j, int i) { return 2 + (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i)
  {
    f.emplace_back(0, id(1, i), id(1, i + 1));
    f.emplace_back(1, id(nv - 1, i + 1), id(nv - 1, i));
    for (int j = 1; j + 1 < nv; ++j)
    {
      f.emplace_back(id(j, i), id(j + 1, i), id(j + 1, i + 1));
      f.emplace_back(id(j, i), id(j + 1, i + 1), id(j, i + 1));
    }
  }
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t k = 0; k < f.size(); ++k)
  {
    m.F.row(static_cast<Eigen::Index>(k)) = f[k];
  }
  return m;
}
} // namespace

TEST(PaintGirth, SphereRadius)
{
  const TriangleMesh s = Sphere(2.0, 48, 24);
  Eigen::VectorXd r;
  ASSERT_TRUE(girth(s.V, s.F, r).ok);
  std::printf("sphere R = 2: girth min %.4f max %.4f\n", r.minCoeff(), r.maxCoeff());
  EXPECT_NEAR(r.minCoeff(), 2.0, 0.1); // the point normals of a faceted sphere are not exact
  EXPECT_NEAR(r.maxCoeff(), 2.0, 0.02);
  // Inward-facing faces give the same radii (orientation from the signed volume).
  TriangleMesh flipped = s;
  flipped.F.col(1).swap(flipped.F.col(2));
  Eigen::VectorXd r2;
  ASSERT_TRUE(girth(flipped.V, flipped.F, r2).ok);
  EXPECT_LT((r - r2).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PaintGirth, TaperingTentacleFollowsRadius)
{
  // A tentacle along x: open at its base (where it joins a body), radius 1 there tapering to
  // 0.15 at a tip closed by a fan.
  const int around = 24, along = 60;
  Eigen::VectorXd ring(along + 1);
  for (int i = 0; i <= along; ++i)
  {
    ring[i] = 1.0 - 0.85 * i / along;
  }
  TriangleMesh t = make_tube(10.0, ring, around, along, false);
  const int tip = static_cast<int>(t.V.rows());
  t.V.conservativeResize(tip + 1, 3);
  t.V.row(tip) << 10.0, 0.0, 0.0;
  t.F.conservativeResize(t.F.rows() + around, 3);
  for (int j = 0; j < around; ++j)
  {
    t.F.row(t.F.rows() - around + j) << tip, along * around + j, along * around + (j + 1) % around;
  }
  Eigen::VectorXd r;
  ASSERT_TRUE(girth(t.V, t.F, r).ok);
  Eigen::VectorXd truth(t.V.rows());
  for (Eigen::Index p = 0; p < t.V.rows(); ++p)
  {
    truth[p] = p < tip ? ring[p / around] : ring[along];
  }
  const double rho = spearman_correlation(r, truth);
  // Away from the tip the radius is the ring's (a cone's inscribed ball is a bit larger).
  double worst = 0;
  for (Eigen::Index p = 0; p < (along - 3) * around; ++p)
  {
    worst = std::max(worst, std::abs(r[p] / truth[p] - 1.0));
  }
  std::printf(
    "tentacle: Spearman(girth, ring radius) = %.4f; worst relative error away from the tip %.4f\n", rho, worst);
  EXPECT_GT(rho, 0.9);
  EXPECT_LT(worst, 0.07); // the worst is the open base ring, whose normals see one side only

  // Closed by a flat cap at the base too: the inscribed ball near a flat end is limited by
  // the end (within one radius of it), which lowers the rank correlation.
  const TriangleMesh capped = make_tube(10.0, ring, around, along, true);
  ASSERT_TRUE(girth(capped.V, capped.F, r).ok);
  Eigen::VectorXd truthCapped(capped.V.rows());
  for (Eigen::Index p = 0; p < capped.V.rows(); ++p)
  {
    truthCapped[p] = p < tip ? ring[p / around] : ring[p == tip ? 0 : along];
  }
  const double rhoCapped = spearman_correlation(r, truthCapped);
  std::printf("tentacle with a flat base cap: Spearman = %.4f\n", rhoCapped);
  EXPECT_GT(rhoCapped, 0.8);
}

TEST(PaintGirth, AbortAndErrors)
{
  const TriangleMesh s = Sphere(1.0, 32, 16);
  Eigen::VectorXd r;
  int calls = 0;
  Report rep = girth(s.V, s.F, r, {}, [&](double) { return ++calls < 2; });
  EXPECT_TRUE(rep.aborted);
  rep = girth(Points(0, 3), Faces(0, 3), r);
  EXPECT_FALSE(rep.ok);
  Points flat(3, 3);
  flat << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  Faces one(1, 3);
  one << 0, 1, 2;
  rep = girth(flat, one, r);
  EXPECT_FALSE(rep.ok);
  EXPECT_TRUE(contains(rep.error, "degenerate")) << rep.error;
}

TEST(PaintGirth, SpearmanOfMonotoneMapsIsOne)
{
  Eigen::VectorXd a(5), b(5);
  a << 1, 2, 3, 4, 5;
  b << 10, 20, 20, 40, 1000;
  EXPECT_NEAR(spearman_correlation(a, a.array().exp().matrix()), 1.0, 1e-12);
  EXPECT_NEAR(spearman_correlation(a, -a), -1.0, 1e-12);
  EXPECT_GT(spearman_correlation(a, b), 0.95);
}
