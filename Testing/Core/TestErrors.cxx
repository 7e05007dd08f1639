// Validation: every failure names its culprit (docs/method.md, Validation).
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <limits>

using namespace mdtest;

namespace
{
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double Inf = std::numeric_limits<double>::infinity();

// Grid 3 x 2 (12 faces), anchors: faces with x <= 1 (0) and x >= 2 (1); cell labels 100 + f.
struct GridCase
{
  TriangleMesh mesh = make_grid(3, 2, 3, 2);
  Eigen::VectorXi anchor;
  GridCase() { this->relabel(); }
  void relabel()
  {
    this->anchor = anchors_where(this->mesh,
      { [](const Eigen::RowVector3d& x) { return x.x() <= 1.0; },
        [](const Eigen::RowVector3d& x) { return x.x() >= 2.0; } });
  }
  DeformProblem problem(int k = 2) const
  {
    DeformProblem p = make_problem(this->mesh, this->anchor, k);
    p.faceLabel.resize(this->mesh.F.rows());
    for (Eigen::Index f = 0; f < this->mesh.F.rows(); ++f)
    {
      p.faceLabel[f] = 100 + f;
    }
    return p;
  }
  void add_face(int a, int b, int c)
  {
    const Eigen::Index m = this->mesh.F.rows();
    this->mesh.F.conservativeResize(m + 1, 3);
    this->mesh.F.row(m) = Eigen::RowVector3i(a, b, c);
    this->relabel();
  }
};

// prepare() must fail, leave the deformer unprepared and mention every part.
void expect_prepare_fails(const DeformProblem& p, const std::vector<std::string>& parts)
{
  MaterialDeformer d;
  const Report r = d.prepare(p);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(d.prepared());
  for (const auto& part : parts)
  {
    EXPECT_TRUE(contains(r.error, part)) << "'" << r.error << "' does not mention '" << part << "'";
  }
  Points X;
  EXPECT_FALSE(d.deform(std::vector<AnchorTransform>(std::max(p.numAnchors, 0)), X).ok);
}
} // namespace

TEST(Errors, ValidProblemPasses)
{
  // The baseline the failure cases below modify.
  const GridCase g;
  MaterialDeformer d;
  const Report r = d.prepare(g.problem());
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
}

TEST(Errors, NoTriangles)
{
  TriangleMesh empty;
  empty.V = Points::Zero(3, 3);
  empty.F.resize(0, 3);
  expect_prepare_fails(make_problem(empty, Eigen::VectorXi(0), 1), { "no triangles" });
}

TEST(Errors, NoAnchors)
{
  const GridCase g;
  DeformProblem p = g.problem(0);
  p.anchorOfFace.setConstant(-1);
  expect_prepare_fails(p, { "no anchors" });
}

TEST(Errors, AnchorIdOutOfRange)
{
  const GridCase g;
  DeformProblem p = g.problem();
  p.anchorOfFace[5] = 2;
  expect_prepare_fails(p, { "cell 105", "anchor id 2" });
}

TEST(Errors, AnchorWithoutFaces)
{
  const GridCase g;
  DeformProblem p = g.problem();
  p.anchorOfFace = (p.anchorOfFace.array() == 1).select(-1, p.anchorOfFace);
  expect_prepare_fails(p, { "anchor 1 selects no cells" });
}

TEST(Errors, InvalidShearStiffness)
{
  const GridCase g;
  for (double bad : { 0.0, -2.0, NaN, Inf, -Inf })
  {
    SCOPED_TRACE(bad);
    DeformProblem p = g.problem();
    p.shear[7] = bad;
    expect_prepare_fails(p, { "shear", "cell 107" });
  }
}

TEST(Errors, InvalidBendingStiffness)
{
  const GridCase g;
  for (double bad : { 0.0, -2.0, NaN, Inf })
  {
    SCOPED_TRACE(bad);
    DeformProblem p = g.problem();
    const size_t e = p.duals.size() / 2;
    p.bending[static_cast<Eigen::Index>(e)] = bad;
    expect_prepare_fails(p,
      { "bending",
        "cells " + std::to_string(100 + p.duals[e].face[0]) + " and " + std::to_string(100 + p.duals[e].face[1]) });
  }
}

TEST(Errors, NonFinitePoint)
{
  for (double bad : { NaN, Inf })
  {
    GridCase g;
    g.mesh.V(5, 1) = bad;
    expect_prepare_fails(g.problem(), { "point 5", "non-finite" });
  }
}

TEST(Errors, InvalidTransformsInDeform)
{
  const GridCase g;
  MaterialDeformer d;
  ASSERT_TRUE(d.prepare(g.problem()).ok);
  Points X;
  for (double bad : { 0.0, -1.0, NaN, Inf })
  {
    std::vector<AnchorTransform> T(2);
    T[1].scale = bad;
    const Report r = d.deform(T, X);
    EXPECT_FALSE(r.ok) << "scale " << bad;
    EXPECT_TRUE(contains(r.error, "anchor 1")) << r.error;
    EXPECT_TRUE(contains(r.error, "scale")) << r.error;
  }
  {
    std::vector<AnchorTransform> T(2);
    T[0].axis = Eigen::Vector3d::Zero();
    T[0].angleDegrees = 30.0;
    const Report r = d.deform(T, X);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "anchor 0")) << r.error;
    EXPECT_TRUE(contains(r.error, "axis is zero")) << r.error;
  }
  {
    std::vector<AnchorTransform> T(2);
    T[0].axis = Eigen::Vector3d(NaN, 0, 1);
    EXPECT_FALSE(d.deform(T, X).ok);
  }
  {
    // A zero axis with a zero angle is the identity.
    std::vector<AnchorTransform> T(2);
    T[0].axis = Eigen::Vector3d::Zero();
    T[1].axis = Eigen::Vector3d::Zero();
    const Report r = d.deform(T, X);
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_LT(max_abs_diff(X, g.mesh.V), 1e-12);
  }
  {
    std::vector<AnchorTransform> T(3);
    EXPECT_FALSE(d.deform(T, X).ok) << "wrong number of transforms";
  }
}

TEST(Errors, DeformBeforePrepare)
{
  MaterialDeformer d;
  Points X;
  EXPECT_FALSE(d.deform(std::vector<AnchorTransform>(1), X).ok);
}

TEST(Errors, DegenerateFacesWarnWithCountAndFirstCell)
{
  GridCase g;
  // Points 0, 1, 2 (bottom row) and 8, 9, 10 (top row) are collinear: two zero-area faces.
  g.add_face(0, 1, 2);
  g.add_face(8, 9, 10);
  MaterialDeformer d;
  const Report r = d.prepare(g.problem());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  EXPECT_TRUE(contains(r.warnings[0], "2 degenerate")) << r.warnings[0];
  EXPECT_TRUE(contains(r.warnings[0], "cell 112")) << r.warnings[0];
  EXPECT_EQ(d.statistics().degenerateFaces, 2);
  ASSERT_EQ(d.degenerate().size(), 14u);
  for (int f = 0; f < 14; ++f)
  {
    EXPECT_EQ(d.degenerate()[f], f >= 12 ? 1 : 0) << "face " << f;
  }
  // The solve still works and the identity still reproduces the rest mesh.
  Points X;
  ASSERT_TRUE(d.deform(std::vector<AnchorTransform>(2), X).ok);
  EXPECT_LT(max_abs_diff(X, g.mesh.V), 1e-12);
}

TEST(Errors, FreePointWithOnlyDegenerateFacesIsCarried)
{
  // Point n lies on the grid edge (1, 2) and only on the zero-area face (1, n, 2): it is
  // carried by the nearest face of positive area, through its closest point, which is n
  // itself (on that face's edge): n must end on the deformed edge, half way.
  GridCase g;
  const int n = static_cast<int>(g.mesh.V.rows());
  g.mesh.V.conservativeResize(n + 1, 3);
  g.mesh.V.row(n) = Eigen::RowVector3d(1.5, 0.0, 0.0);
  g.add_face(1, n, 2);
  DeformProblem p = g.problem();
  p.pinned[0] = 1;
  MaterialDeformer d;
  const Report r = d.prepare(p);
  ASSERT_TRUE(r.ok) << r.error;
  const std::string w = joined(r.warnings);
  EXPECT_TRUE(contains(w, "1 point lies only on degenerate (zero-area) faces, the first point " + std::to_string(n)))
    << w;
  ASSERT_EQ(d.carried().size(), 1u);
  std::vector<AnchorTransform> t(2);
  t[1].axis = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
  t[1].angleDegrees = 50.0;
  t[1].scale = 1.3;
  Points X;
  ASSERT_TRUE(d.deform(t, X).ok);
  ASSERT_TRUE(X.allFinite());
  EXPECT_LT((X.row(n) - 0.5 * (X.row(1) + X.row(2))).norm(), 1e-12);
  EXPECT_GT((X.row(n) - p.rest.row(n)).norm(), 1e-3); // it moved
}

TEST(Errors, DegenerateFacesAreLeftOutOfThePositionSolve)
{
  // A zero-area face inside anchor 0 (points 0, 4, 8 on the line x = 0) touches only anchor
  // faces in the dual graph, so step 1 is unchanged; left out of step 2, it must not change
  // the result at all.
  const GridCase base;
  GridCase g;
  g.add_face(0, 4, 8);
  ASSERT_EQ(g.anchor[12], 0);
  std::mt19937 rng(41);
  for (char pin : { 0, 1 })
  {
    MaterialDeformer a, b;
    DeformProblem pa = base.problem(), pb = g.problem();
    pa.pinned[0] = pb.pinned[0] = pin;
    ASSERT_TRUE(a.prepare(pa).ok);
    const Report r = b.prepare(pb);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_TRUE(contains(joined(r.warnings), "cell 112")) << joined(r.warnings);
    for (int draw = 0; draw < 3; ++draw)
    {
      std::vector<AnchorTransform> T = { random_transform(rng), random_transform(rng) };
      Points Xa, Xb;
      ASSERT_TRUE(a.deform(T, Xa).ok);
      ASSERT_TRUE(b.deform(T, Xb).ok);
      EXPECT_LT(max_abs_diff(Xa, Xb), 1e-12);
    }
  }
}
