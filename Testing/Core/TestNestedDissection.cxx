// The ordering of large systems: from NestedDissectionOnlyThreshold unknowns on, nested
// dissection alone (minimum degree is not tried). The orders are permutations, the factor's
// work is a fraction of a banded order's, and the solve has a backward error near round-off.
#include "Ordering.h"
#include "SparseSPDSolver.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace mdcore;

namespace
{
/// True if order holds each of 0 .. n-1 once.
bool is_permutation(const std::vector<int>& order, int n)
{
  if (static_cast<int>(order.size()) != n)
  {
    return false;
  }
  std::vector<char> seen(static_cast<size_t>(n), 0);
  for (const int v : order)
  {
    if (v < 0 || v >= n || seen[v])
    {
      return false;
    }
    seen[v] = 1;
  }
  return true;
}

/// 5-point Laplacian of a side by side grid, random edge weights in [0.1, 10], plus
/// screening * I (positive definite, a screened-Poisson system); lower triangle only.
SparseMatrix screened_grid(int side, double screening)
{
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> weight(0.1, 10.0);
  const int n = side * side;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(n) * 7);
  const auto edge = [&](int a, int b)
  {
    const double w = weight(rng);
    t.emplace_back(a, a, w);
    t.emplace_back(b, b, w);
    t.emplace_back(b, a, -w); // b > a: lower triangle
  };
  for (int i = 0; i < n; ++i)
  {
    t.emplace_back(i, i, screening);
    if (i % side + 1 < side)
    {
      edge(i, i + 1);
    }
    if (i + side < n)
    {
      edge(i, i + side);
    }
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// The graph (n, start, adjacent) of random components: paths, cycles, stars, grids and
/// isolated vertices, concatenated.
ordering::Graph components(std::mt19937& rng)
{
  std::vector<std::vector<int>> adjacency;
  const auto add = [&](int a, int b)
  {
    adjacency[a].push_back(b);
    adjacency[b].push_back(a);
  };
  std::uniform_int_distribution<int> size(1, 60), kind(0, 4);
  for (int c = 0; c < 30; ++c)
  {
    const int first = static_cast<int>(adjacency.size()), m = size(rng), k = kind(rng);
    adjacency.resize(adjacency.size() + m);
    for (int i = 1; i < m; ++i)
    {
      if (k == 0 || k == 1)
      {
        add(first + i - 1, first + i); // a path (closed into a cycle below)
      }
      else if (k == 2)
      {
        add(first, first + i); // star
      }
      else if (k == 3 && i >= 6)
      {
        add(first + i - 6, first + i); // a grid 6 wide: the edge to the row above
      }
      if (k == 3 && i % 6 != 0)
      {
        add(first + i - 1, first + i); // and the one along the row
      }
    }
    if (k == 1 && m > 2)
    {
      add(first, first + m - 1);
    }
  }
  ordering::Graph G;
  G.n = static_cast<int>(adjacency.size());
  G.start.push_back(0);
  for (const auto& list : adjacency)
  {
    G.adjacent.insert(G.adjacent.end(), list.begin(), list.end());
    G.start.push_back(static_cast<int>(G.adjacent.size()));
  }
  return G;
}
} // namespace

// The nested-dissection-only path on a 152,100-unknown grid (just above the threshold).
TEST(NestedDissection, OnlyPathOrdersAndSolvesALargeGrid)
{
  int side = 1;
  while (side * side < ordering::NestedDissectionOnlyThreshold)
  {
    ++side;
  }
  side += 2;
  const SparseMatrix A = screened_grid(side, 1e-3);
  const int n = static_cast<int>(A.rows());
  ASSERT_GE(n, ordering::NestedDissectionOnlyThreshold);

  const ordering::Symbolic S = ordering::fill_reducing_analysis(A);
  ASSERT_TRUE(is_permutation(S.order, n));
  for (int k = 0; k < n; ++k)
  {
    ASSERT_EQ(S.position[S.order[k]], k);
    ASSERT_TRUE(S.parent[k] == -1 || S.parent[k] > k) << "pivot " << k; // a postordered tree
  }
  // It is nested dissection's order (minimum degree was not tried)...
  const ordering::Graph G = ordering::symmetric_graph(A);
  const std::vector<int> nd = ordering::nested_dissection(G, ordering::NestedDissectionLeafSize);
  ASSERT_TRUE(is_permutation(nd, n));
  EXPECT_EQ(ordering::symbolic_analysis(G, nd).order, S.order);
  // ... and it cuts the work: the banded (natural) order needs about n side^2 / 2 operations,
  // nested dissection O(n^1.5) with a larger constant; here more than 20 times fewer.
  std::vector<int> natural(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    natural[i] = i;
  }
  const double bandedFlops = ordering::symbolic_analysis(G, natural).flops;
  EXPECT_LT(S.flops, bandedFlops / 20) << S.flops << " vs banded " << bandedFlops;

  // The built-in backend factors with this ordering: its factor stores exactly the column
  // counts (fundamental supernodes, no explicit zeros).
  SparseSPDSolver solver(SparseSPDSolver::Backend::Builtin);
  ASSERT_TRUE(solver.factorize(A)) << solver.error();
  long long counted = 0;
  for (const int c : S.count)
  {
    counted += c;
  }
  EXPECT_EQ(solver.factorNonZeros(), counted);
  // Backward error |A x - b| / (|A| |x| + |b|) (infinity norms): Cholesky is backward stable,
  // within gamma(c) of round-off for the largest column count c (a few hundred here), so 1e-12
  // holds with room; a wrong permutation or factor gives O(1).
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Points B(n, 3);
  for (Eigen::Index i = 0; i < B.size(); ++i)
  {
    B.data()[i] = uniform(rng);
  }
  Points X = B;
  solver.solve3(X);
  const SparseMatrix full = A.selfadjointView<Eigen::Lower>();
  double normA = 0.0;
  for (int j = 0; j < n; ++j)
  {
    normA = std::max(normA, full.col(j).cwiseAbs().sum()); // symmetric: column sums = row sums
  }
  const Eigen::MatrixX3d residual = full * Eigen::MatrixX3d(X) - Eigen::MatrixX3d(B);
  for (int c = 0; c < 3; ++c)
  {
    const double backward =
      residual.col(c).cwiseAbs().maxCoeff() / (normA * X.col(c).cwiseAbs().maxCoeff() + B.col(c).cwiseAbs().maxCoeff());
    EXPECT_LT(backward, 1e-12) << "column " << c;
  }
}

// Disconnected graphs, stars (level sets without a usable separator), paths and small grids,
// with leaves small enough that every case is dissected.
TEST(NestedDissection, OrdersAreValidPermutations)
{
  std::mt19937 rng(53);
  for (int trial = 0; trial < 5; ++trial)
  {
    const ordering::Graph G = components(rng);
    for (const int leafSize : { 1, 4, 16, 1000 })
    {
      SCOPED_TRACE(testing::Message() << "trial " << trial << ", leaf size " << leafSize);
      const std::vector<int> order = ordering::nested_dissection(G, leafSize);
      EXPECT_TRUE(is_permutation(order, G.n));
      const ordering::Symbolic S = ordering::symbolic_analysis(G, order);
      EXPECT_TRUE(is_permutation(S.order, G.n));
    }
  }
}
