// The stiffness rules (docs/method.md, Stiffness rules).
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mdtest;

namespace
{
// make_grid(1, 1, 1, 1): points 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1); faces (0,1,3) and
// (0,3,2); the shared edge (0, 3) is slot 2 of face 0 and slot 0 of face 1.
TriangleMesh one_quad()
{
  return make_grid(1.0, 1.0, 1, 1);
}
} // namespace

TEST(Stiffness, QuadLayoutAssumedByTheRuleTests)
{
  const TriangleMesh q = one_quad();
  Faces expect(2, 3);
  expect << 0, 1, 3, 0, 3, 2;
  ASSERT_EQ(q.F, expect);
  const auto duals = dual_edges(q.F, 4);
  ASSERT_EQ(duals.size(), 1u);
  EXPECT_EQ(duals[0].slot[0], 2);
  EXPECT_EQ(duals[0].slot[1], 0);
}

TEST(Stiffness, Rule1PerFaceEdgeIsMeanOfTheTwoSlots)
{
  const TriangleMesh q = one_quad();
  const auto duals = dual_edges(q.F, 4);
  Eigen::MatrixX3d perFaceEdge(2, 3);
  perFaceEdge << 10, 20, 30, 40, 50, 60;
  const Eigen::VectorXd phi = bending_from_face_edges(duals, perFaceEdge);
  ASSERT_EQ(phi.size(), 1);
  EXPECT_DOUBLE_EQ(phi[0], 35.0); // (30 + 40) / 2
}

TEST(Stiffness, Rule2PointDataIsMeanOverTheSharedEdge)
{
  const TriangleMesh q = one_quad();
  const auto duals = dual_edges(q.F, 4);
  Eigen::VectorXd p(4);
  p << 1.0, 100.0, 1000.0, 5.0;
  const Eigen::VectorXd phi = bending_from_points(duals, p);
  ASSERT_EQ(phi.size(), 1);
  EXPECT_DOUBLE_EQ(phi[0], 3.0); // (p0 + p3) / 2
}

TEST(Stiffness, Rule3CellDataIsMeanOfTheTwoFaces)
{
  const TriangleMesh box = make_box(3, 2, 2, 3, 2, 2);
  const auto duals = dual_edges(box.F, static_cast<int>(box.V.rows()));
  std::mt19937 rng(3);
  const Eigen::VectorXd c = random_vector(rng, box.F.rows(), 0.1, 10.0);
  const Eigen::VectorXd phi = bending_from_faces(duals, c);
  ASSERT_EQ(phi.size(), static_cast<Eigen::Index>(duals.size()));
  for (size_t e = 0; e < duals.size(); ++e)
  {
    EXPECT_EQ(phi[e], 0.5 * (c[duals[e].face[0]] + c[duals[e].face[1]]));
  }
}

TEST(Stiffness, ShearFromPointsIsMeanOfTheThreePoints)
{
  const TriangleMesh q = one_quad();
  Eigen::VectorXd p(4);
  p << 3.0, 6.0, 12.0, 9.0;
  const Eigen::VectorXd psi = shear_from_points(q.F, p);
  ASSERT_EQ(psi.size(), 2);
  EXPECT_DOUBLE_EQ(psi[0], 6.0); // (3 + 6 + 9) / 3
  EXPECT_DOUBLE_EQ(psi[1], 8.0); // (3 + 9 + 12) / 3
}

TEST(Stiffness, FaceEdgesRoundTripIsExactOnManifoldEdges)
{
  for (const TriangleMesh& mesh : { make_box(3, 2, 2, 3, 2, 2), make_torus(2.0, 0.5, 7, 5), make_grid(2, 1, 4, 3) })
  {
    const int m = static_cast<int>(mesh.F.rows());
    const auto duals = dual_edges(mesh.F, static_cast<int>(mesh.V.rows()));
    std::mt19937 rng(11);
    const Eigen::VectorXd phi = random_vector(rng, static_cast<Eigen::Index>(duals.size()), 0.01, 1.0);
    const Eigen::MatrixX3d slots = face_edges_from_bending(duals, phi, m);
    ASSERT_EQ(slots.rows(), m);
    const Eigen::VectorXd back = bending_from_face_edges(duals, slots);
    ASSERT_EQ(back.size(), phi.size());
    for (Eigen::Index e = 0; e < phi.size(); ++e)
    {
      EXPECT_EQ(back[e], phi[e]) << "dual edge " << e;
    }
    // Boundary slots hold 1.
    const auto count = dual_edge_count_per_slot(duals, m);
    for (int f = 0; f < m; ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        if (count(f, c) == 0)
        {
          EXPECT_EQ(slots(f, c), 1.0);
        }
      }
    }
  }
}

TEST(Stiffness, FaceEdgesOnANonManifoldEdgeHoldTheMeanOfTheirDualEdges)
{
  Faces F(3, 3);
  F << 0, 1, 2, 3, 1, 0, 4, 0, 1; // the edge (0, 1) in slots 0, 1, 1
  const auto duals = dual_edges(F, 5);
  ASSERT_EQ(duals.size(), 3u); // pairs (0,1), (0,2), (1,2)
  Eigen::VectorXd phi(3);
  phi << 1.0, 2.0, 4.0;
  const Eigen::MatrixX3d slots = face_edges_from_bending(duals, phi, 3);
  EXPECT_DOUBLE_EQ(slots(0, 0), 1.5); // pairs (0,1), (0,2)
  EXPECT_DOUBLE_EQ(slots(1, 1), 2.5); // pairs (0,1), (1,2)
  EXPECT_DOUBLE_EQ(slots(2, 1), 3.0); // pairs (0,2), (1,2)
  EXPECT_EQ(slots(0, 1), 1.0);        // boundary
  EXPECT_EQ(slots(2, 2), 1.0);        // boundary
}

TEST(Stiffness, FirstInvalidStiffness)
{
  Eigen::ArrayXd v = Eigen::ArrayXd::Constant(5, 0.5);
  EXPECT_EQ(first_invalid_stiffness(v), -1);
  v[4] = 1e-300; // tiny but > 0 is valid
  EXPECT_EQ(first_invalid_stiffness(v), -1);
  for (double bad : { 0.0,
         -0.0,
         -1.0,
         std::numeric_limits<double>::quiet_NaN(),
         std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity() })
  {
    Eigen::ArrayXd w = v;
    w[3] = bad;
    w[4] = bad;
    EXPECT_EQ(first_invalid_stiffness(w), 3) << "value " << bad;
  }
}
