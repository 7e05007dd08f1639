// MaterialDeformer invariants: identity, rigid motions, stiffness scaling, a 720-degree
// twist, pinned targets, the translation gauge, the region of interest and the caches; the
// problem's labels and validation.
#include "ProblemValidation.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

using namespace mdtest;

namespace
{
struct MeshSetup
{
  std::string name;
  TriangleMesh mesh;
  Eigen::VectorXi anchor;
  int k;
};

std::vector<MeshSetup> setups()
{
  std::vector<MeshSetup> all;
  {
    TriangleMesh box = make_box(4, 2, 1, 4, 2, 2);
    Eigen::VectorXi anchor = anchors_where(box,
      { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
        [](const Eigen::RowVector3d& x) { return x.x() == 4.0; },
        [](const Eigen::RowVector3d& x) { return x.z() == 1.0 && x.x() >= 2.0 && x.x() <= 3.0 && x.y() >= 1.0; } });
    all.push_back({ "box", box, anchor, 3 });
  }
  {
    std::mt19937 rng(8);
    const int nAround = 8, nAlong = 6;
    TriangleMesh tube = make_tube(5.0, random_vector(rng, nAlong + 1, 0.6, 1.4), nAround, nAlong, true);
    Eigen::VectorXi anchor = Eigen::VectorXi::Constant(tube.F.rows(), -1);
    const int side = 2 * nAround * nAlong;
    for (int j = 0; j < nAround; ++j)
    {
      anchor[side + 2 * j] = 0;
      anchor[side + 2 * j + 1] = 1;
    }
    all.push_back({ "tube", tube, anchor, 2 });
  }
  return all;
}

std::vector<AnchorTransform> random_transforms(std::mt19937& rng, int k)
{
  std::vector<AnchorTransform> T(k);
  for (auto& t : T)
  {
    t = random_transform(rng);
  }
  return T;
}

Eigen::Matrix3d eigen_transform(const AnchorTransform& t)
{
  return t.scale * Eigen::AngleAxisd(t.angleDegrees * M_PI / 180.0, t.axis.normalized()).toRotationMatrix();
}
} // namespace

TEST(MaterialDeformer, IdentityTransformsReproduceTheRestMesh)
{
  std::mt19937 rng(1);
  for (const MeshSetup& s : setups())
  {
    SCOPED_TRACE(s.name);
    for (int pins = 0; pins < 3; ++pins)
    {
      std::vector<char> pinned(s.k, 0);
      for (int a = 0; a < pins; ++a)
      {
        pinned[a] = 1;
      }
      const Eigen::VectorXd psi = random_vector(rng, s.mesh.F.rows(), 0.1, 10.0);
      const auto duals = dual_edges(s.mesh.F, static_cast<int>(s.mesh.V.rows()));
      const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 0.1, 10.0);
      MaterialDeformer d;
      const Report prep = d.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, psi, phi));
      ASSERT_TRUE(prep.ok) << prep.error;
      Points X;
      ASSERT_TRUE(d.deform(std::vector<AnchorTransform>(s.k), X).ok);
      EXPECT_LT(max_abs_diff(X, s.mesh.V) / diagonal(s.mesh.V), 1e-9) << pins << " pinned";
    }
  }
}

TEST(MaterialDeformer, CommonRotationAndScaleIsARigidMotionUpToTranslation)
{
  std::mt19937 rng(2);
  for (const MeshSetup& s : setups())
  {
    SCOPED_TRACE(s.name);
    const Eigen::VectorXd psi = random_vector(rng, s.mesh.F.rows(), 0.1, 10.0);
    const auto duals = dual_edges(s.mesh.F, static_cast<int>(s.mesh.V.rows()));
    const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 0.1, 10.0);
    MaterialDeformer d;
    ASSERT_TRUE(d.prepare(make_problem(s.mesh, s.anchor, s.k, {}, psi, phi)).ok);
    for (int draw = 0; draw < 4; ++draw)
    {
      AnchorTransform common = random_transform(rng);
      std::vector<AnchorTransform> T = random_transforms(rng, s.k);
      for (auto& t : T)
      {
        // Same rotation and scale everywhere (the axis may be given at another length);
        // translations differ but are unused without pins.
        const double length = std::uniform_real_distribution<double>(0.5, 2.0)(rng);
        t.axis = length * common.axis;
        t.angleDegrees = common.angleDegrees;
        t.scale = common.scale;
      }
      Points X;
      ASSERT_TRUE(d.deform(T, X).ok);
      const Eigen::Matrix3d M = eigen_transform(common);
      const Eigen::RowVector3d restMean = s.mesh.V.colwise().mean(), mean = X.colwise().mean();
      const Points rigid = (s.mesh.V.rowwise() - restMean) * M.transpose();
      const Points centred = X.rowwise() - mean;
      EXPECT_LT(max_abs_diff(centred, rigid) / diagonal(s.mesh.V), 1e-8);
      // The gauge puts the translation where anchor 0's centroid stays: X = c0 + T (x - c0).
      const Eigen::Vector3d c0 = centroid(s.mesh.V, anchor_points(s.mesh.F, s.anchor, 0));
      const Points expect = ((s.mesh.V.rowwise() - c0.transpose()) * M.transpose()).rowwise() + c0.transpose();
      EXPECT_LT(max_abs_diff(X, expect) / diagonal(s.mesh.V), 1e-8);
    }
  }
}

TEST(MaterialDeformer, ScalingAllStiffnessChangesNothing)
{
  std::mt19937 rng(3);
  for (const MeshSetup& s : setups())
  {
    SCOPED_TRACE(s.name);
    const Eigen::VectorXd psi = random_vector(rng, s.mesh.F.rows(), 0.1, 10.0);
    const auto duals = dual_edges(s.mesh.F, static_cast<int>(s.mesh.V.rows()));
    const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 0.1, 10.0);
    for (int pins = 0; pins < 2; ++pins)
    {
      std::vector<char> pinned(s.k, 0);
      pinned[0] = static_cast<char>(pins);
      MaterialDeformer base, both, shearOnly, bendingOnly, skewed;
      ASSERT_TRUE(base.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, psi, phi)).ok);
      ASSERT_TRUE(both.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, 37.5 * psi, 37.5 * phi)).ok);
      ASSERT_TRUE(shearOnly.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, 1e-3 * psi, phi)).ok);
      ASSERT_TRUE(bendingOnly.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, psi, 250.0 * phi)).ok);
      Eigen::VectorXd skew = psi;
      skew.head(skew.size() / 2) *= 20.0;
      ASSERT_TRUE(skewed.prepare(make_problem(s.mesh, s.anchor, s.k, pinned, skew, phi)).ok);
      for (int draw = 0; draw < 3; ++draw)
      {
        const auto T = random_transforms(rng, s.k);
        Points X0, X1, X2, X3, X4;
        ASSERT_TRUE(base.deform(T, X0).ok);
        ASSERT_TRUE(both.deform(T, X1).ok);
        ASSERT_TRUE(shearOnly.deform(T, X2).ok);
        ASSERT_TRUE(bendingOnly.deform(T, X3).ok);
        ASSERT_TRUE(skewed.deform(T, X4).ok);
        const double scale = diagonal(s.mesh.V);
        EXPECT_LT(max_abs_diff(X0, X1) / scale, 1e-9);
        EXPECT_LT(max_abs_diff(X0, X2) / scale, 1e-9);
        EXPECT_LT(max_abs_diff(X0, X3) / scale, 1e-9);
        // A non-uniform change is visible, so the equalities above are not vacuous.
        EXPECT_GT(max_abs_diff(X0, X4) / scale, 1e-4);
      }
    }
  }
}

namespace
{
// Twist of each cross-section x = const of a box bar about its axis (y, z) = centre, in
// degrees, unwrapped along the bar from the x = 0 section (twist 0 there by definition of
// the reference: the rest mesh).
std::vector<double> section_twist(const Points& rest,
  const Points& X,
  int nx,
  double length,
  const Eigen::Vector2d& centre)
{
  std::map<int, std::vector<int>> sections;
  for (Eigen::Index p = 0; p < rest.rows(); ++p)
  {
    const Eigen::Vector2d r(rest(p, 1) - centre.x(), rest(p, 2) - centre.y());
    if (r.norm() > 1e-9)
    {
      sections[static_cast<int>(std::lround(rest(p, 0) * nx / length))].push_back(static_cast<int>(p));
    }
  }
  std::vector<double> twist;
  double previous = 0.0;
  for (int i = 0; i <= nx; ++i)
  {
    const std::vector<int>& pts = sections.at(i);
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    for (int p : pts)
    {
      mid += Eigen::Vector2d(X(p, 1), X(p, 2));
    }
    mid /= static_cast<double>(pts.size());
    double sum = 0.0;
    for (int p : pts)
    {
      const double a0 = std::atan2(rest(p, 2) - centre.y(), rest(p, 1) - centre.x());
      const double a1 = std::atan2(X(p, 2) - mid.y(), X(p, 1) - mid.x());
      double d = a1 - a0;
      d += 2.0 * M_PI * std::round((previous - d) / (2.0 * M_PI));
      sum += d;
    }
    previous = sum / static_cast<double>(pts.size());
    twist.push_back(previous * 180.0 / M_PI);
  }
  return twist;
}

struct TwistResult
{
  std::vector<double> twist;
  bool ok = false;
};

TwistResult twist_bar(bool pinFarEnd)
{
  const double L = 12.0;
  const int nx = 48;
  const TriangleMesh bar = make_box(L, 1, 1, nx, 3, 3);
  const Eigen::VectorXi anchor = anchors_where(bar,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [L](const Eigen::RowVector3d& x) { return x.x() == L; } });
  MaterialDeformer d;
  TwistResult result;
  const Report prep = d.prepare(make_problem(bar, anchor, 2, { 1, static_cast<char>(pinFarEnd ? 1 : 0) }));
  EXPECT_TRUE(prep.ok) << prep.error;
  if (!prep.ok)
  {
    return result;
  }
  std::vector<AnchorTransform> T(2);
  T[1].axis = Eigen::Vector3d::UnitX();
  T[1].angleDegrees = 720.0;
  Points X;
  const Report r = d.deform(T, X);
  EXPECT_TRUE(r.ok) << r.error;
  result.ok = r.ok;
  result.twist = section_twist(bar.V, X, nx, L, Eigen::Vector2d(0.5, 0.5));
  return result;
}
} // namespace

TEST(MaterialDeformer, TwistOf720DegreesWithBothEndsPinned)
{
  const TwistResult r = twist_bar(true);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.twist.size(), 49u);
  EXPECT_NEAR(r.twist.front(), 0.0, 1e-9);
  EXPECT_NEAR(r.twist.back(), 720.0, 0.5);
  for (size_t i = 1; i < r.twist.size(); ++i)
  {
    EXPECT_GT(r.twist[i], r.twist[i - 1]) << "section " << i;
  }
  // Mid-bar, by the symmetry of the set-up, half the twist.
  EXPECT_NEAR(r.twist[24], 360.0, 1.0);
}

TEST(MaterialDeformer, TwistOf720DegreesWithTheTwistingEndFree)
{
  const TwistResult r = twist_bar(false);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.twist.front(), 0.0, 1e-9);
  EXPECT_NEAR(r.twist.back(), 720.0, 0.05 * 720.0);
  for (size_t i = 1; i < r.twist.size(); ++i)
  {
    EXPECT_GT(r.twist[i], r.twist[i - 1]) << "section " << i;
  }
}

TEST(MaterialDeformer, PinnedTargetsAndSharedPinnedPoints)
{
  // Grid 4 x 2: anchors 0 and 1 are the adjacent quads (0,0) and (1,0) (they share the points
  // (1,0) and (1,1)), anchor 2 is quad (3,1), unpinned.
  const TriangleMesh grid = make_grid(4, 2, 4, 2);
  const Eigen::VectorXi anchor = anchors_where(grid,
    { [](const Eigen::RowVector3d& x) { return x.x() <= 1.0 && x.y() <= 1.0; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 1.0 && x.x() <= 2.0 && x.y() <= 1.0; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 3.0 && x.y() >= 1.0; } });
  ASSERT_EQ((anchor.array() == 0).count(), 2);
  ASSERT_EQ((anchor.array() == 1).count(), 2);
  ASSERT_EQ((anchor.array() == 2).count(), 2);
  std::mt19937 rng(7);
  MaterialDeformer d;
  ASSERT_TRUE(d.prepare(make_problem(grid, anchor, 3, { 1, 1, 0 })).ok);
  std::vector<std::vector<int>> pts(3);
  std::vector<Eigen::Vector3d> c(3);
  for (int a = 0; a < 3; ++a)
  {
    pts[a] = anchor_points(grid.F, anchor, a);
    ASSERT_EQ(pts[a].size(), 4u);
    c[a] = centroid(grid.V, pts[a]);
    EXPECT_LT((d.anchorCentroids()[a] - c[a]).norm(), 1e-15) << "anchor " << a;
  }
  for (int draw = 0; draw < 5; ++draw)
  {
    const auto T = random_transforms(rng, 3);
    Points X;
    ASSERT_TRUE(d.deform(T, X).ok);
    std::map<int, std::vector<Eigen::Vector3d>> targets;
    for (int a = 0; a < 2; ++a)
    {
      for (int p : pts[a])
      {
        targets[p].push_back(c[a] + T[a].translation + eigen_transform(T[a]) * (grid.V.row(p).transpose() - c[a]));
      }
    }
    int shared = 0;
    for (const auto& [p, list] : targets)
    {
      Eigen::Vector3d expect = Eigen::Vector3d::Zero();
      for (const auto& t : list)
      {
        expect += t;
      }
      expect /= static_cast<double>(list.size());
      shared += list.size() == 2 ? 1 : 0;
      EXPECT_LT((X.row(p).transpose() - expect).norm(), 1e-12) << "point " << p;
    }
    EXPECT_EQ(shared, 2);
    // The unpinned anchor's translation is unused.
    auto T2 = T;
    T2[2].translation += Eigen::Vector3d(5, -3, 2);
    Points Y;
    ASSERT_TRUE(d.deform(T2, Y).ok);
    EXPECT_EQ(max_abs_diff(X, Y), 0.0);
  }
}

TEST(MaterialDeformer, GaugeKeepsTheLowestAnchorCentroid)
{
  std::mt19937 rng(4);
  for (const MeshSetup& s : setups())
  {
    SCOPED_TRACE(s.name);
    const Eigen::VectorXd psi = random_vector(rng, s.mesh.F.rows(), 0.1, 10.0);
    const auto duals = dual_edges(s.mesh.F, static_cast<int>(s.mesh.V.rows()));
    const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 0.1, 10.0);
    MaterialDeformer d;
    ASSERT_TRUE(d.prepare(make_problem(s.mesh, s.anchor, s.k, {}, psi, phi)).ok);
    const std::vector<int> pts = anchor_points(s.mesh.F, s.anchor, 0);
    const Eigen::Vector3d c0 = centroid(s.mesh.V, pts);
    for (int draw = 0; draw < 4; ++draw)
    {
      Points X;
      ASSERT_TRUE(d.deform(random_transforms(rng, s.k), X).ok);
      EXPECT_LT((centroid(X, pts) - c0).norm() / diagonal(s.mesh.V), 1e-9);
      // Anchor 1's centroid does move (the gauge is not a by-product of the set-up).
      const std::vector<int> p1 = anchor_points(s.mesh.F, s.anchor, 1);
      EXPECT_GT((centroid(X, p1) - centroid(s.mesh.V, p1)).norm() / diagonal(s.mesh.V), 1e-3);
    }
  }
}

TEST(MaterialDeformer, GaugeIsPerConnectedComponent)
{
  // Component A: a box with anchor 1 at both ends... component B: a tube with anchors 0 and 2.
  // Each component keeps the centroid of its own lowest-numbered anchor: 1 in A, 0 in B.
  const TriangleMesh box = make_box(3, 1, 1, 3, 1, 1);
  TriangleMesh tube = make_tube(3.0, Eigen::VectorXd::Ones(4), 6, 3, true);
  tube.V.col(1).array() += 5.0;
  const TriangleMesh both = concatenate(box, tube);
  const int mb = static_cast<int>(box.F.rows());
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(both.F.rows(), -1);
  const Eigen::VectorXi boxAnchor = anchors_where(box,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [](const Eigen::RowVector3d& x) { return x.x() == 3.0; } });
  for (int f = 0; f < mb; ++f)
  {
    anchor[f] = boxAnchor[f] == 0 ? 3 : (boxAnchor[f] == 1 ? 1 : -1);
  }
  const int side = 2 * 6 * 3;
  for (int j = 0; j < 6; ++j)
  {
    anchor[mb + side + 2 * j] = 2;
    anchor[mb + side + 2 * j + 1] = 0;
  }
  std::mt19937 rng(6);
  MaterialDeformer d;
  const Report prep = d.prepare(make_problem(both, anchor, 4));
  ASSERT_TRUE(prep.ok) << prep.error;
  EXPECT_TRUE(prep.warnings.empty()) << joined(prep.warnings);
  for (int draw = 0; draw < 3; ++draw)
  {
    Points X;
    ASSERT_TRUE(d.deform(random_transforms(rng, 4), X).ok);
    for (int a : { 1, 0 })
    {
      const std::vector<int> pts = anchor_points(both.F, anchor, a);
      EXPECT_LT((centroid(X, pts) - centroid(both.V, pts)).norm() / diagonal(both.V), 1e-9) << "anchor " << a;
    }
  }
}

TEST(MaterialDeformer, ComponentWithoutAnchorKeepsItsRestPositions)
{
  const TriangleMesh box = make_box(3, 1, 1, 3, 1, 1);
  TriangleMesh torus = make_torus(2.0, 0.5, 8, 5);
  torus.V.col(2).array() += 4.0;
  const TriangleMesh both = concatenate(box, torus);
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(both.F.rows(), -1);
  anchor.head(box.F.rows()) = anchors_where(box,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [](const Eigen::RowVector3d& x) { return x.x() == 3.0; } });
  MaterialDeformer d;
  const Report prep = d.prepare(make_problem(both, anchor, 2));
  ASSERT_TRUE(prep.ok) << prep.error;
  EXPECT_TRUE(contains(joined(prep.warnings), "no anchor")) << joined(prep.warnings);
  std::mt19937 rng(9);
  Points X;
  ASSERT_TRUE(d.deform(random_transforms(rng, 2), X).ok);
  const Eigen::Index nb = box.V.rows();
  EXPECT_EQ(max_abs_diff(X.bottomRows(torus.V.rows()), both.V.bottomRows(torus.V.rows())), 0.0);
  EXPECT_GT(max_abs_diff(X.topRows(nb), both.V.topRows(nb)), 1e-3);
}

TEST(MaterialDeformer, RegionOfInterestBoundaryAndOutsideKeepRestPositions)
{
  // Bar along x; the region is the faces with x <= 6 of a 10-long bar; anchor 0 at x = 0
  // (pinned), anchor 1 the faces around x in [4, 5] on top (unpinned, rotated).
  const TriangleMesh bar = make_box(10, 1, 1, 10, 1, 1);
  const Eigen::VectorXi anchor = anchors_where(bar,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [](const Eigen::RowVector3d& x) { return x.z() == 1.0 && x.x() >= 4.0 && x.x() <= 5.0; } });
  DeformProblem p = make_problem(bar, anchor, 2, { 1, 0 });
  p.region.assign(bar.F.rows(), 0);
  std::vector<char> inside(bar.V.rows(), 0), outside(bar.V.rows(), 0);
  for (Eigen::Index f = 0; f < bar.F.rows(); ++f)
  {
    bool in = true;
    for (int c = 0; c < 3; ++c)
    {
      in = in && bar.V(bar.F(f, c), 0) <= 6.0;
    }
    p.region[f] = in ? 1 : 0;
    for (int c = 0; c < 3; ++c)
    {
      (in ? inside : outside)[bar.F(f, c)] = 1;
    }
  }
  MaterialDeformer d;
  const Report prep = d.prepare(p);
  ASSERT_TRUE(prep.ok) << prep.error;
  std::vector<AnchorTransform> T(2);
  T[1].axis = Eigen::Vector3d(0, 1, 0);
  T[1].angleDegrees = 40.0;
  T[1].scale = 1.3;
  Points X;
  ASSERT_TRUE(d.deform(T, X).ok);
  int kept = 0, moved = 0;
  for (Eigen::Index q = 0; q < bar.V.rows(); ++q)
  {
    if (outside[q])
    {
      // Outside, or on the region's boundary (inside and outside): rest position, exactly.
      EXPECT_EQ((X.row(q) - bar.V.row(q)).cwiseAbs().maxCoeff(), 0.0) << "point " << q;
      ++kept;
    }
    else if ((X.row(q) - bar.V.row(q)).norm() > 1e-3)
    {
      ++moved;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(moved, 0);
  // Region-outside faces get zero weights.
  for (Eigen::Index f = 0; f < bar.F.rows(); ++f)
  {
    if (!p.region[f])
    {
      EXPECT_EQ(d.weights().row(f).cwiseAbs().maxCoeff(), 0.0) << "face " << f;
    }
  }
}

TEST(MaterialDeformer, FactorizationsCountPreparesNotDeforms)
{
  const MeshSetup s = setups().front();
  MaterialDeformer d;
  EXPECT_EQ(d.statistics().factorizations, 0);
  ASSERT_TRUE(d.prepare(make_problem(s.mesh, s.anchor, s.k)).ok);
  EXPECT_EQ(d.statistics().factorizations, 1);
  EXPECT_GT(d.statistics().factorNonZeros, 0);
  std::mt19937 rng(10);
  Points first, X;
  ASSERT_TRUE(d.deform(random_transforms(rng, s.k), first).ok);
  for (int i = 0; i < 9; ++i)
  {
    ASSERT_TRUE(d.deform(random_transforms(rng, s.k), X).ok);
  }
  EXPECT_EQ(d.statistics().factorizations, 1);
  EXPECT_EQ(d.statistics().solves, 10);
  // A new anchor/pin set means a new factorization, once.
  ASSERT_TRUE(d.prepare(make_problem(s.mesh, s.anchor, s.k, { 1, 0, 0 })).ok);
  EXPECT_EQ(d.statistics().factorizations, 2);
  for (int i = 0; i < 4; ++i)
  {
    ASSERT_TRUE(d.deform(random_transforms(rng, s.k), X).ok);
  }
  EXPECT_EQ(d.statistics().factorizations, 2);
  EXPECT_EQ(d.statistics().solves, 14);
  // A failed prepare does not count.
  DeformProblem bad = make_problem(s.mesh, s.anchor, s.k);
  bad.shear[0] = -1.0;
  EXPECT_FALSE(d.prepare(bad).ok);
  EXPECT_EQ(d.statistics().factorizations, 2);
  EXPECT_FALSE(d.prepared());
}

TEST(MaterialDeformer, RepeatedDeformsAreIndependentOfHistory)
{
  // Back-substitution reuse must not leak state between deform() calls.
  const MeshSetup s = setups().back();
  MaterialDeformer d;
  ASSERT_TRUE(d.prepare(make_problem(s.mesh, s.anchor, s.k, { 1, 0 })).ok);
  std::mt19937 rng(12);
  const auto T = random_transforms(rng, s.k);
  Points A, B, C;
  ASSERT_TRUE(d.deform(T, A).ok);
  ASSERT_TRUE(d.deform(random_transforms(rng, s.k), B).ok);
  ASSERT_TRUE(d.deform(T, C).ok);
  EXPECT_EQ(max_abs_diff(A, C), 0.0);
  EXPECT_GT(max_abs_diff(A, B), 1e-3);
}

TEST(MaterialDeformer, UnusedPointsKeepRestPositionsAndDoNotSetTheDegenerateScale)
{
  // A tiny grid (face areas 5e-7) plus one point in no face, far away. The degenerate-face
  // threshold uses the bounding box of the points the triangles use; with the far point
  // (diagonal^2 ~ 1e12, threshold ~ 1e-2) every face would count as degenerate.
  TriangleMesh grid = make_grid(3e-3, 2e-3, 3, 2);
  const int n = static_cast<int>(grid.V.rows());
  grid.V.conservativeResize(n + 1, 3);
  grid.V.row(n) = Eigen::RowVector3d(1e6, -1e6, 5e5);
  const Eigen::VectorXi anchor = anchors_where(grid,
    { [](const Eigen::RowVector3d& x) { return x.x() <= 1e-3; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 2e-3 && x.x() < 1.0; } });
  MaterialDeformer d;
  const Report prep = d.prepare(make_problem(grid, anchor, 2));
  ASSERT_TRUE(prep.ok) << prep.error;
  EXPECT_TRUE(prep.warnings.empty()) << joined(prep.warnings);
  EXPECT_EQ(d.statistics().degenerateFaces, 0);
  std::vector<AnchorTransform> T(2);
  T[1].axis = Eigen::Vector3d(0, 1, 0);
  T[1].angleDegrees = 60.0;
  Points X;
  ASSERT_TRUE(d.deform(T, X).ok);
  EXPECT_EQ((X.row(n) - grid.V.row(n)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(max_abs_diff(X.topRows(n), grid.V.topRows(n)), 1e-4);
}

TEST(MaterialDeformer, AbortFromProgressLeavesTheDeformerUnprepared)
{
  const MeshSetup s = setups().front();
  for (double stopAt : { 0.0, 0.3, 0.5, 0.6 })
  {
    MaterialDeformer d;
    double last = -1.0;
    bool monotone = true;
    const Report r = d.prepare(make_problem(s.mesh, s.anchor, s.k),
      [&](double f)
      {
        monotone = monotone && f >= last && f <= 1.0;
        last = f;
        return f < stopAt;
      });
    EXPECT_FALSE(r.ok) << "stop at " << stopAt;
    EXPECT_TRUE(r.aborted) << "stop at " << stopAt;
    EXPECT_FALSE(d.prepared());
    EXPECT_EQ(d.statistics().factorizations, 0);
    EXPECT_TRUE(monotone);
  }
  MaterialDeformer d;
  std::vector<double> seen;
  const Report r = d.prepare(make_problem(s.mesh, s.anchor, s.k),
    [&](double f)
    {
      seen.push_back(f);
      return true;
    });
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.aborted);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
}

// docs/method.md, Anisotropic bending: with phi^1 = phi^2 = phi^3 = phi the anisotropic deformation is the
// isotropic one, in any frame; the three axes share one symbolic analysis.
TEST(MaterialDeformer, AnisotropicWithEqualFieldsIsIsotropic)
{
  std::mt19937 rng(41);
  for (const MeshSetup& s : setups())
  {
    SCOPED_TRACE(s.name);
    const Eigen::VectorXd psi = random_vector(rng, s.mesh.F.rows(), 0.5, 3.0);
    std::vector<char> pinned(s.k, 0);
    pinned[0] = 1;
    const DeformProblem iso = make_problem(s.mesh, s.anchor, s.k, pinned, psi);
    DeformProblem aniso = iso;
    aniso.bending = random_vector(rng, static_cast<Eigen::Index>(iso.duals.size()), 0.01, 1.0);
    DeformProblem isoPhi = iso;
    isoPhi.bending = aniso.bending;
    aniso.axisBending.assign(3, aniso.bending);
    MaterialDeformer a, b;
    ASSERT_TRUE(a.prepare(isoPhi).ok);
    ASSERT_TRUE(b.prepare(aniso).ok);
    EXPECT_EQ(a.statistics().weightAnalyses, 1);
    EXPECT_EQ(a.statistics().weightFactorizations, 1);
    EXPECT_EQ(b.statistics().weightAnalyses, 1);
    EXPECT_EQ(b.statistics().weightFactorizations, 3);
    ASSERT_TRUE(b.anisotropic());
    for (int trial = 0; trial < 3; ++trial)
    {
      const std::vector<AnchorTransform> T = random_transforms(rng, s.k);
      const Eigen::Matrix3d frame = trial == 0
                                      ? Eigen::Matrix3d(Eigen::Matrix3d::Identity())
                                      : Eigen::Matrix3d(rotation_from_vector(2.0 * random_unit(rng)).transpose());
      Points X, Y;
      ASSERT_TRUE(a.deform(T, X).ok);
      ASSERT_TRUE(b.deform(T, Y, frame).ok);
      EXPECT_LT(max_abs_diff(X, Y), 1e-9 * diagonal(X));
    }
  }
}

// Per-axis fields really act per axis: a rotation about the axis whose field is uniform spreads
// like the uniform isotropic material, whatever the other axes' fields are (no scales: those
// blend with the mean of the axes' weights).
TEST(MaterialDeformer, AnisotropicAxesAreIndependent)
{
  std::mt19937 rng(42);
  const MeshSetup s = setups().front();
  const DeformProblem uniform = make_problem(s.mesh, s.anchor, s.k, { 1, 0, 0 });
  DeformProblem aniso = uniform;
  const Eigen::Index nd = static_cast<Eigen::Index>(uniform.duals.size());
  aniso.axisBending = {
    Eigen::VectorXd::Ones(nd), random_vector(rng, nd, 0.01, 1.0), random_vector(rng, nd, 0.01, 1.0)
  };
  MaterialDeformer a, b;
  ASSERT_TRUE(a.prepare(uniform).ok);
  ASSERT_TRUE(b.prepare(aniso).ok);
  std::vector<AnchorTransform> T(s.k);
  T[1].axis = Eigen::Vector3d::UnitX();
  T[1].angleDegrees = 70.0;
  T[2].axis = Eigen::Vector3d::UnitX();
  T[2].angleDegrees = -40.0;
  Points X, Y;
  ASSERT_TRUE(a.deform(T, X).ok);
  ASSERT_TRUE(b.deform(T, Y).ok);
  EXPECT_LT(max_abs_diff(X, Y), 1e-9 * diagonal(X)) << "rotation about axis 1, whose field is uniform";
  T[1].axis = Eigen::Vector3d::UnitY();
  ASSERT_TRUE(a.deform(T, X).ok);
  ASSERT_TRUE(b.deform(T, Y).ok);
  EXPECT_GT(max_abs_diff(X, Y), 1e-3 * diagonal(X)) << "rotation about axis 2, whose field is not";
  // The same in a rotated frame: the field of the frame's first axis is uniform.
  const Eigen::Matrix3d frame = rotation_from_vector(Eigen::Vector3d(0.3, -0.7, 0.4)).transpose();
  T[1].axis = frame.row(0).transpose();
  T[2].axis = frame.row(0).transpose();
  ASSERT_TRUE(a.deform(T, X).ok);
  ASSERT_TRUE(b.deform(T, Y, frame).ok);
  EXPECT_LT(max_abs_diff(X, Y), 1e-9 * diagonal(X)) << "rotation about the frame's first axis";
}

// Faces and points are named by their labels where the problem has them (of the right size),
// else by their indices; a face is active without a region or where its flag is set.
TEST(MaterialDeformer, ProblemLabelsAndRegion)
{
  const TriangleMesh grid = make_grid(2, 1, 2, 1); // 6 points, 4 faces
  DeformProblem p = make_problem(grid, Eigen::VectorXi::Constant(4, -1), 1);
  EXPECT_EQ(p.num_points(), 6);
  EXPECT_EQ(p.num_faces(), 4);
  EXPECT_EQ(p.face_label(3), 3);
  EXPECT_EQ(p.point_label(5), 5);
  EXPECT_TRUE(p.active(2));
  p.faceLabel = { 10, 11, 12, 13 };
  p.pointLabel = { 20, 21, 22, 23, 24, 25 };
  p.region = { 1, 0, 1, 1 };
  EXPECT_EQ(p.face_label(3), 13);
  EXPECT_EQ(p.point_label(5), 25);
  EXPECT_TRUE(p.active(0));
  EXPECT_FALSE(p.active(1));
  p.faceLabel.pop_back();
  EXPECT_EQ(p.face_label(2), 2);
}

// validate_problem is prepare()'s check: what it rejects prepare() rejects with the same
// message (sizes before anything that names a cell), and its warnings are prepare()'s first.
TEST(MaterialDeformer, ValidateProblemIsPreparesCheck)
{
  const TriangleMesh grid = make_grid(4, 1, 4, 1);
  const Eigen::VectorXi anchor = anchors_where(grid,
    { [](const Eigen::RowVector3d& x) { return x.x() <= 1.0; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 3.0; } });
  const DeformProblem good = make_problem(grid, anchor, 2);
  Report r = validate_problem(good);
  EXPECT_TRUE(r.ok && r.warnings.empty()) << r.error;

  DeformProblem outside = good; // anchor 1 outside the region: a warning, not an error
  outside.region.assign(good.faces.rows(), 1);
  for (Eigen::Index f = 0; f < good.faces.rows(); ++f)
  {
    outside.region[f] = good.anchorOfFace[f] == 1 ? 0 : 1;
  }
  r = validate_problem(outside);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "anchor 1 has no cells inside the region of interest: it is ignored");
  MaterialDeformer d;
  const Report prepared = d.prepare(outside);
  ASSERT_FALSE(prepared.warnings.empty());
  EXPECT_EQ(prepared.warnings[0], r.warnings[0]);

  DeformProblem bad = good;
  bad.shear[2] = 0.0;
  bad.faceLabel = { 100, 101, 102 }; // too few labels: the size message comes first
  EXPECT_EQ(validate_problem(bad).error, "internal error: problem arrays have inconsistent sizes");
  bad.faceLabel.resize(static_cast<size_t>(good.faces.rows()), 0);
  bad.faceLabel[2] = 102;
  EXPECT_EQ(validate_problem(bad).error, "shear stiffness 0 of cell 102 is not a finite number > 0");
  EXPECT_EQ(d.prepare(bad).error, validate_problem(bad).error);
  EXPECT_FALSE(d.prepared());
  bad = good;
  bad.anchorOfFace[0] = 2;
  EXPECT_EQ(validate_problem(bad).error, "cell 0 has anchor id 2 but only 2 anchors are defined");
  bad = good;
  bad.axisBending.assign(2, good.bending);
  EXPECT_EQ(validate_problem(bad).error, "internal error: anisotropic bending needs three fields");
  bad.axisBending.assign(3, good.bending);
  bad.axisBending[1][0] = -1.0;
  EXPECT_TRUE(contains(validate_problem(bad).error, "bending stiffness about axis 2: -1 across the edge"))
    << validate_problem(bad).error;
}
