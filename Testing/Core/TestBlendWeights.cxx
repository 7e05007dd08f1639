// Step 1 (docs/method.md, Step 1: blend weights): blend weights on the dual graph.
#include "TestHelpers.h"

#include <gtest/gtest.h>

using namespace mdtest;

namespace
{
struct BoxCase
{
  TriangleMesh mesh = make_box(6, 2, 2, 6, 2, 2);
  Eigen::VectorXi anchor;
  std::vector<DualEdge> duals;
  BoxCase()
  {
    // Three anchors: both end caps and a patch on top in the middle.
    this->anchor = anchors_where(this->mesh,
      { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
        [](const Eigen::RowVector3d& x) { return x.x() == 6.0; },
        [](const Eigen::RowVector3d& x) { return x.z() == 2.0 && x.x() >= 3.0 && x.x() <= 4.0; } });
    this->duals = dual_edges(this->mesh.F, static_cast<int>(this->mesh.V.rows()));
  }
};
} // namespace

TEST(BlendWeights, BarycentricOneHotAndHarmonic)
{
  BoxCase c;
  const int m = static_cast<int>(c.mesh.F.rows());
  for (int a = 0; a < 3; ++a)
  {
    ASSERT_GT((c.anchor.array() == a).count(), 0) << "anchor " << a;
  }
  std::mt19937 rng(5);
  const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(c.duals.size()), 0.05, 20.0);
  Weights W;
  const Report r = blend_weights(m, c.duals, phi, c.anchor, 3, {}, {}, W);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  ASSERT_EQ(W.rows(), m);
  ASSERT_EQ(W.cols(), 3);
  int freeFaces = 0;
  for (int f = 0; f < m; ++f)
  {
    if (c.anchor[f] >= 0)
    {
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_EQ(W(f, a), a == c.anchor[f] ? 1.0 : 0.0) << "anchor face " << f;
      }
      continue;
    }
    ++freeFaces;
    EXPECT_GE(W.row(f).minCoeff(), -1e-12) << "face " << f;
    EXPECT_NEAR(W.row(f).sum(), 1.0, 1e-12) << "face " << f;
    // Some weight of every anchor reaches every free face (connected dual graph).
    EXPECT_GT(W.row(f).minCoeff(), 0.0) << "face " << f;
  }
  EXPECT_GT(freeFaces, 0);

  // Harmonic: at each free face, sum_j phi_ij (w_i - w_j) = 0 over dual edges not between
  // two anchor faces.
  Weights residual = Weights::Zero(m, 3);
  for (size_t e = 0; e < c.duals.size(); ++e)
  {
    const int i = c.duals[e].face[0], j = c.duals[e].face[1];
    if (c.anchor[i] >= 0 && c.anchor[j] >= 0)
    {
      continue;
    }
    residual.row(i) += phi[e] * (W.row(i) - W.row(j));
    residual.row(j) += phi[e] * (W.row(j) - W.row(i));
  }
  for (int f = 0; f < m; ++f)
  {
    if (c.anchor[f] < 0)
    {
      EXPECT_LT(residual.row(f).cwiseAbs().maxCoeff(), 1e-11) << "face " << f;
    }
  }
}

TEST(BlendWeights, StripIsAResistorChain)
{
  // make_grid(n, 1, n, 1): the dual graph is the path 1, 0, 3, 2, 5, 4, ... (faces 2q, 2q + 1
  // share the quad's diagonal; face 2q and 2q + 3 share the edge between quads q and q + 1).
  // With anchors on the first and the last quad, w_last(face) is the resistance (1/phi)
  // from the first anchor to the face over the total: a known closed form.
  const int n = 7;
  const TriangleMesh strip = make_grid(n, 1, n, 1);
  const int m = 2 * n;
  const auto duals = dual_edges(strip.F, static_cast<int>(strip.V.rows()));
  ASSERT_EQ(static_cast<int>(duals.size()), m - 1);
  std::vector<int> position(m);
  for (int q = 0; q < n; ++q)
  {
    position[2 * q + 1] = 2 * q;
    position[2 * q] = 2 * q + 1;
  }
  std::mt19937 rng(17);
  const Eigen::VectorXd phi = random_vector(rng, m - 1, 0.1, 10.0);
  std::vector<double> resistance(m, 0.0); // resistance of the path link (p, p + 1)
  for (size_t e = 0; e < duals.size(); ++e)
  {
    const int p0 = position[duals[e].face[0]], p1 = position[duals[e].face[1]];
    ASSERT_EQ(std::abs(p0 - p1), 1) << "not a path";
    resistance[std::min(p0, p1)] = 1.0 / phi[e];
  }
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(m, -1);
  anchor[0] = anchor[1] = 0;
  anchor[m - 2] = anchor[m - 1] = 1;
  Weights W;
  const Report r = blend_weights(m, duals, phi, anchor, 2, {}, {}, W);
  ASSERT_TRUE(r.ok) << r.error;
  // Dirichlet values at positions 1 (face 0, anchor 0) and m - 2 (face m - 1, anchor 1).
  double total = 0.0;
  for (int p = 1; p < m - 2; ++p)
  {
    total += resistance[p];
  }
  for (int f = 2; f < m - 2; ++f)
  {
    double upTo = 0.0;
    for (int p = 1; p < position[f]; ++p)
    {
      upTo += resistance[p];
    }
    EXPECT_NEAR(W(f, 1), upTo / total, 1e-13) << "face " << f;
    EXPECT_NEAR(W(f, 0), 1.0 - upTo / total, 1e-13) << "face " << f;
  }
}

TEST(BlendWeights, ComponentWithoutAnchorGetsZeroRowsAndAWarning)
{
  const TriangleMesh box = make_box(2, 1, 1, 2, 1, 1);
  const TriangleMesh torus = make_torus(2.0, 0.5, 6, 4);
  const TriangleMesh both = concatenate(box, torus);
  const int m = static_cast<int>(both.F.rows());
  const int first = static_cast<int>(box.F.rows());
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(m, -1);
  anchor.head(first) = anchors_where(box,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [](const Eigen::RowVector3d& x) { return x.x() == 2.0; } });
  const auto duals = dual_edges(both.F, static_cast<int>(both.V.rows()));
  std::vector<long long> label(m);
  for (int f = 0; f < m; ++f)
  {
    label[f] = 1000 + f;
  }
  Weights W;
  const Report r =
    blend_weights(m, duals, Eigen::VectorXd::Ones(static_cast<Eigen::Index>(duals.size())), anchor, 2, {}, label, W);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  const std::string& w = r.warnings[0];
  EXPECT_TRUE(contains(w, std::to_string(torus.F.rows()) + " faces")) << w;
  EXPECT_TRUE(contains(w, "1 dual-graph component without an anchor")) << w;
  EXPECT_TRUE(contains(w, "the first cell of each: " + std::to_string(1000 + first) + ")")) << w;
  for (int f = first; f < m; ++f)
  {
    EXPECT_EQ(W.row(f).cwiseAbs().maxCoeff(), 0.0) << "face " << f;
  }
  for (int f = 0; f < first; ++f)
  {
    EXPECT_NEAR(W.row(f).sum(), 1.0, 1e-12) << "face " << f;
  }
}

// The solver's pivot test cannot see singularity at this size (TestSparseSPDSolver); the graph
// test finds the unanchored component whatever its size: a 12,000-face torus with no anchor next
// to an anchored box gets zero rows and the warning, and the box's weights stay a partition of 1.
TEST(BlendWeights, UnanchoredComponentOfAnySize)
{
  const TriangleMesh box = make_box(2, 1, 1, 4, 2, 2);
  const TriangleMesh torus = make_torus(4.0, 1.0, 100, 60);
  const TriangleMesh both = concatenate(box, torus);
  const int m = static_cast<int>(both.F.rows());
  const int first = static_cast<int>(box.F.rows());
  ASSERT_EQ(m - first, 12000);
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(m, -1);
  anchor.head(first) = anchors_where(box,
    { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
      [](const Eigen::RowVector3d& x) { return x.x() == 2.0; } });
  const auto duals = dual_edges(both.F, static_cast<int>(both.V.rows()));
  std::mt19937 rng(41);
  const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 1e-4, 1.0);
  Weights W;
  const Report r = blend_weights(m, duals, phi, anchor, 2, {}, {}, W);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  EXPECT_TRUE(contains(r.warnings[0], "12000 faces")) << r.warnings[0];
  EXPECT_EQ(W.bottomRows(m - first).cwiseAbs().maxCoeff(), 0.0);
  for (int f = 0; f < first; ++f)
  {
    EXPECT_NEAR(W.row(f).sum(), 1.0, 1e-12) << "face " << f;
  }
}

TEST(BlendWeights, ScalingAllBendingChangesNothing)
{
  BoxCase c;
  const int m = static_cast<int>(c.mesh.F.rows());
  std::mt19937 rng(23);
  const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(c.duals.size()), 0.05, 20.0);
  Weights W1, W2, W3;
  ASSERT_TRUE(blend_weights(m, c.duals, phi, c.anchor, 3, {}, {}, W1).ok);
  ASSERT_TRUE(blend_weights(m, c.duals, 1234.5 * phi, c.anchor, 3, {}, {}, W2).ok);
  ASSERT_TRUE(blend_weights(m, c.duals, 1e-3 * phi, c.anchor, 3, {}, {}, W3).ok);
  EXPECT_LT((W1 - W2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((W1 - W3).cwiseAbs().maxCoeff(), 1e-12);
  // ... but a non-uniform change does change them (the test can see a difference).
  Eigen::VectorXd skew = phi;
  skew.head(skew.size() / 2) *= 10.0;
  Weights W4;
  ASSERT_TRUE(blend_weights(m, c.duals, skew, c.anchor, 3, {}, {}, W4).ok);
  EXPECT_GT((W1 - W4).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(BlendWeights, InactiveFacesGetZeroRowsAndDoNotCouple)
{
  // Region of interest: only the first half of the strip; the inactive half must not feed
  // the active weights, so they equal those of the strip cut at the region's end.
  const int n = 8;
  const TriangleMesh strip = make_grid(n, 1, n, 1);
  const int m = 2 * n;
  const auto duals = dual_edges(strip.F, static_cast<int>(strip.V.rows()));
  Eigen::VectorXi anchor = Eigen::VectorXi::Constant(m, -1);
  anchor[0] = anchor[1] = 0;
  anchor[8] = anchor[9] = 1; // quad 4
  anchor[m - 2] = anchor[m - 1] = 1;
  std::vector<char> active(m, 0);
  for (int f = 0; f < 10; ++f)
  {
    active[f] = 1;
  }
  const Eigen::VectorXd phi = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(duals.size()));
  Weights W;
  ASSERT_TRUE(blend_weights(m, duals, phi, anchor, 2, active, {}, W).ok);
  for (int f = 10; f < m; ++f)
  {
    EXPECT_EQ(W.row(f).cwiseAbs().maxCoeff(), 0.0) << "inactive face " << f;
  }
  // Active path: positions 1 (face 0) .. 8 (face 9): 7 unit links, w_1 = (pos - 1) / 7.
  for (int f = 2; f < 8; ++f)
  {
    const int pos = (f % 2 == 0) ? f + 1 : f - 1;
    EXPECT_NEAR(W(f, 1), (pos - 1) / 7.0, 1e-13) << "face " << f;
  }
}
