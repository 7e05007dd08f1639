// dual_edges and dual_edge_count_per_slot (docs/method.md, Notation).
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

using namespace mdtest;

namespace
{
// The slots of a dual edge must name the shared mesh edge (v_c, v_(c+1) mod 3) in each face.
void expect_slots_match(const Faces& F, const std::vector<DualEdge>& duals)
{
  for (const DualEdge& e : duals)
  {
    ASSERT_LT(e.point[0], e.point[1]);
    ASSERT_LT(e.face[0], e.face[1]);
    for (int s = 0; s < 2; ++s)
    {
      ASSERT_GE(e.slot[s], 0);
      ASSERT_LT(e.slot[s], 3);
      const int a = F(e.face[s], e.slot[s]), b = F(e.face[s], (e.slot[s] + 1) % 3);
      EXPECT_EQ(std::min(a, b), e.point[0]) << "face " << e.face[s] << " slot " << e.slot[s];
      EXPECT_EQ(std::max(a, b), e.point[1]) << "face " << e.face[s] << " slot " << e.slot[s];
    }
  }
}

// Brute force: every pair of distinct faces that share exactly two points, as (f0, f1, p0, p1).
std::set<std::tuple<int, int, int, int>> brute_force_pairs(const Faces& F)
{
  std::set<std::tuple<int, int, int, int>> pairs;
  for (int i = 0; i < F.rows(); ++i)
  {
    for (int j = i + 1; j < F.rows(); ++j)
    {
      std::vector<int> shared;
      for (int a = 0; a < 3; ++a)
      {
        for (int b = 0; b < 3; ++b)
        {
          if (F(i, a) == F(j, b))
          {
            shared.push_back(F(i, a));
          }
        }
      }
      if (shared.size() == 2)
      {
        pairs.emplace(i, j, std::min(shared[0], shared[1]), std::max(shared[0], shared[1]));
      }
    }
  }
  return pairs;
}
} // namespace

TEST(DualGraph, ClosedBoxHasThreeHalvesFDualEdges)
{
  const TriangleMesh box = make_box(3, 2, 2, 3, 2, 2);
  ASSERT_EQ(box.F.rows(), 4 * (3 * 2 + 2 * 2 + 2 * 3));
  const auto duals = dual_edges(box.F, static_cast<int>(box.V.rows()));
  EXPECT_EQ(static_cast<Eigen::Index>(duals.size()), 3 * box.F.rows() / 2);
  expect_slots_match(box.F, duals);

  // Every slot of a closed manifold takes part in exactly one dual edge.
  const auto count = dual_edge_count_per_slot(duals, static_cast<int>(box.F.rows()));
  EXPECT_EQ(count.minCoeff(), 1);
  EXPECT_EQ(count.maxCoeff(), 1);

  // Same set of pairs as a brute-force search.
  std::set<std::tuple<int, int, int, int>> found;
  for (const DualEdge& e : duals)
  {
    found.emplace(e.face[0], e.face[1], e.point[0], e.point[1]);
  }
  EXPECT_EQ(found.size(), duals.size()) << "a pair is listed twice";
  EXPECT_EQ(found, brute_force_pairs(box.F));
}

TEST(DualGraph, OrderIsByEdgeThenFacePair)
{
  const TriangleMesh tube = make_tube(2.0, Eigen::VectorXd::Ones(4), 5, 3, true);
  const auto duals = dual_edges(tube.F, static_cast<int>(tube.V.rows()));
  ASSERT_EQ(static_cast<Eigen::Index>(duals.size()), 3 * tube.F.rows() / 2);
  for (size_t i = 1; i < duals.size(); ++i)
  {
    const auto key = [&](size_t j)
    { return std::make_tuple(duals[j].point[0], duals[j].point[1], duals[j].face[0], duals[j].face[1]); };
    EXPECT_LT(key(i - 1), key(i)) << "dual edge " << i;
  }
}

TEST(DualGraph, GridBoundaryEdgesGiveNoDualEdge)
{
  const int nx = 3, ny = 2;
  const TriangleMesh grid = make_grid(3.0, 2.0, nx, ny);
  const auto duals = dual_edges(grid.F, static_cast<int>(grid.V.rows()));
  // Edges: nx (ny + 1) horizontal + ny (nx + 1) vertical + nx ny diagonals; 2 (nx + ny) on the boundary.
  const int interior = nx * (ny + 1) + ny * (nx + 1) + nx * ny - 2 * (nx + ny);
  EXPECT_EQ(static_cast<int>(duals.size()), interior);
  expect_slots_match(grid.F, duals);

  const auto count = dual_edge_count_per_slot(duals, static_cast<int>(grid.F.rows()));
  const auto onBoundary = [&](int a, int b)
  {
    const Eigen::RowVector3d pa = grid.V.row(a), pb = grid.V.row(b);
    return (pa.x() == 0.0 && pb.x() == 0.0) || (pa.x() == 3.0 && pb.x() == 3.0) || (pa.y() == 0.0 && pb.y() == 0.0) ||
           (pa.y() == 2.0 && pb.y() == 2.0);
  };
  int boundarySlots = 0;
  for (int f = 0; f < grid.F.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const bool boundary = onBoundary(grid.F(f, c), grid.F(f, (c + 1) % 3));
      boundarySlots += boundary ? 1 : 0;
      EXPECT_EQ(count(f, c), boundary ? 0 : 1) << "face " << f << " slot " << c;
    }
  }
  EXPECT_EQ(boundarySlots, 2 * (nx + ny));

  // A single quad: two triangles, one dual edge across the diagonal.
  const TriangleMesh quad = make_grid(1.0, 1.0, 1, 1);
  const auto one = dual_edges(quad.F, 4);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].face[0], 0);
  EXPECT_EQ(one[0].face[1], 1);
}

TEST(DualGraph, NonManifoldEdgeWithThreeFacesGivesThreePairs)
{
  Faces F(3, 3);
  // Three triangles around the edge (0, 1), each with its own apex; the edge sits in
  // different slots of each face.
  F << 0, 1, 2, //  slot 0
    3, 1, 0,    //  slot 1 (v1, v2) = (1, 0)
    4, 0, 1;    //  slot 1 (v1, v2) = (0, 1)
  const auto duals = dual_edges(F, 5);
  ASSERT_EQ(duals.size(), 3u);
  const int expectFaces[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
  const int slotOfFace[3] = { 0, 1, 1 };
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(duals[i].face[0], expectFaces[i][0]);
    EXPECT_EQ(duals[i].face[1], expectFaces[i][1]);
    EXPECT_EQ(duals[i].point[0], 0);
    EXPECT_EQ(duals[i].point[1], 1);
    EXPECT_EQ(duals[i].slot[0], slotOfFace[expectFaces[i][0]]);
    EXPECT_EQ(duals[i].slot[1], slotOfFace[expectFaces[i][1]]);
  }
  expect_slots_match(F, duals);
  const auto count = dual_edge_count_per_slot(duals, 3);
  EXPECT_EQ(count(0, 0), 2);
  EXPECT_EQ(count(1, 1), 2);
  EXPECT_EQ(count(2, 1), 2);
  EXPECT_EQ(count.sum(), 6) << "the apex edges are boundary edges";
}

TEST(DualGraph, FourFacesOnAnEdgeGiveSixPairs)
{
  Faces F(4, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4, 5, 1, 0;
  const auto duals = dual_edges(F, 6);
  EXPECT_EQ(duals.size(), 6u);
  expect_slots_match(F, duals);
}

// open_edge_points against a brute-force count of the faces on every edge (odd: open).
TEST(DualGraph, OpenEdgePointsAreTheEndsOfEdgesNotSharedByTwoFaces)
{
  const auto brute_force = [](const Faces& F, int n)
  {
    std::map<std::pair<int, int>, int> facesOnEdge;
    std::vector<char> open(static_cast<size_t>(n), 0);
    for (int f = 0; f < F.rows(); ++f)
    {
      if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      {
        open[F(f, 0)] = open[F(f, 1)] = open[F(f, 2)] = 1;
        continue;
      }
      for (int c = 0; c < 3; ++c)
      {
        const int a = F(f, c), b = F(f, (c + 1) % 3);
        ++facesOnEdge[{ std::min(a, b), std::max(a, b) }];
      }
    }
    for (const auto& [edge, count] : facesOnEdge)
    {
      if (count % 2 == 1)
      {
        open[edge.first] = open[edge.second] = 1;
      }
    }
    return open;
  };
  // A closed torus: nothing open.
  const TriangleMesh torus = make_torus(3.0, 1.0, 12, 6);
  const int n = static_cast<int>(torus.V.rows());
  EXPECT_EQ(open_edge_points(torus.F, n), std::vector<char>(static_cast<size_t>(n), 0));
  // A grid: exactly its boundary points (2 (nx + ny) of them).
  const TriangleMesh grid = make_grid(3.0, 2.0, 3, 2);
  const std::vector<char> rim = open_edge_points(grid.F, static_cast<int>(grid.V.rows()));
  EXPECT_EQ(std::count(rim.begin(), rim.end(), 1), 2 * (3 + 2));
  EXPECT_EQ(rim, brute_force(grid.F, static_cast<int>(grid.V.rows())));
  // The torus with a fin on edge (F(0,0), F(0,1)) to a new point, a face with a repeated corner
  // and a point in no face: the fin's three points (its edge is non-manifold, its other two edges
  // boundary, 3 faces on the first) and the repeated face's two points, nothing else.
  Faces F(torus.F.rows() + 2, 3);
  F.topRows(torus.F.rows()) = torus.F;
  F.row(torus.F.rows()) << torus.F(0, 0), torus.F(0, 1), n;
  F.row(torus.F.rows() + 1) << torus.F(30, 0), torus.F(30, 0), torus.F(30, 1);
  const std::vector<char> open = open_edge_points(F, n + 2);
  EXPECT_EQ(std::count(open.begin(), open.end(), 1), 5);
  EXPECT_EQ(open[n], 1);
  EXPECT_EQ(open[n + 1], 0);
  EXPECT_EQ(open, brute_force(F, n + 2));
  // A second fin on the same edge to the same apex, reversed: the edge has 4 faces, an even
  // number, and the fins' other edges 2 each, so the fins' points are closed; only the
  // repeated face's two points stay open.
  Faces G(F.rows() + 1, 3);
  G.topRows(F.rows()) = F;
  G.row(F.rows()) << torus.F(0, 1), torus.F(0, 0), n;
  const std::vector<char> even = open_edge_points(G, n + 2);
  EXPECT_EQ(even, brute_force(G, n + 2));
  EXPECT_EQ(std::count(even.begin(), even.end(), 1), 2);
  EXPECT_EQ(even[n], 0);
}
