// SparseSPDSolver, every test on every backend of the build (the test names end in the
// backend's name): the solves against Eigen's SimplicialLDLT, the reuse of an analysis,
// singular and indefinite matrices.
#include "TestHelpers.h"

#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <set>

using namespace mdtest;

namespace
{
// Weighted graph Laplacian of a ring plus random chords on n nodes (connected), plus
// dirichlet[i] on the diagonal (the Dirichlet rows of a harmonic problem).
SparseMatrix laplacian(std::mt19937& rng, int n, int chords, const Eigen::VectorXd& dirichlet, bool lowerOnly = false)
{
  std::uniform_real_distribution<double> weight(0.1, 10.0);
  std::uniform_int_distribution<int> node(0, n - 1);
  std::set<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
  {
    edges.emplace(std::min(i, (i + 1) % n), std::max(i, (i + 1) % n));
  }
  for (int c = 0; c < chords; ++c)
  {
    const int a = node(rng), b = node(rng);
    if (a != b)
    {
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  }
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& [a, b] : edges)
  {
    const double w = weight(rng);
    t.emplace_back(a, a, w);
    t.emplace_back(b, b, w);
    t.emplace_back(b, a, -w);
    if (!lowerOnly)
    {
      t.emplace_back(a, b, -w);
    }
  }
  for (int i = 0; i < n; ++i)
  {
    if (dirichlet[i] != 0.0)
    {
      t.emplace_back(i, i, dirichlet[i]);
    }
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Eigen::VectorXd some_dirichlet(std::mt19937& rng, int n, int count)
{
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  std::uniform_int_distribution<int> node(0, n - 1);
  for (int c = 0; c < count; ++c)
  {
    d[node(rng)] = std::uniform_real_distribution<double>(0.5, 5.0)(rng);
  }
  return d;
}

// 5-point Laplacian of an nx by ny grid with random positive edge weights plus a Dirichlet row
// at node 0 (positive definite); lower triangle and full.
SparseMatrix grid_laplacian(std::mt19937& rng, int nx, int ny)
{
  std::uniform_real_distribution<double> weight(0.1, 10.0);
  std::vector<Eigen::Triplet<double>> t;
  const auto edge = [&](int a, int b)
  {
    const double w = weight(rng);
    t.emplace_back(a, a, w);
    t.emplace_back(b, b, w);
    t.emplace_back(std::max(a, b), std::min(a, b), -w);
    t.emplace_back(std::min(a, b), std::max(a, b), -w);
  };
  for (int y = 0; y < ny; ++y)
  {
    for (int x = 0; x < nx; ++x)
    {
      if (x + 1 < nx)
      {
        edge(y * nx + x, y * nx + x + 1);
      }
      if (y + 1 < ny)
      {
        edge(y * nx + x, (y + 1) * nx + x);
      }
    }
  }
  t.emplace_back(0, 0, 1.0);
  SparseMatrix A(nx * ny, nx * ny);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// D A D with a random positive diagonal D: another positive definite matrix, same pattern.
SparseMatrix rescaled(std::mt19937& rng, const SparseMatrix& A)
{
  std::uniform_real_distribution<double> scale(0.2, 5.0);
  Eigen::VectorXd d(A.rows());
  for (Eigen::Index i = 0; i < d.size(); ++i)
  {
    d[i] = scale(rng);
  }
  return d.asDiagonal() * A * d.asDiagonal();
}

/// A test on one backend: GetParam().
class SolverTest : public testing::TestWithParam<SparseSPDSolver::Backend>
{
};

std::string backend_test_name(const testing::TestParamInfo<SparseSPDSolver::Backend>& info)
{
  return SparseSPDSolver::backend_name(info.param);
}
} // namespace

INSTANTIATE_TEST_SUITE_P(SparseSPDSolver,
  SolverTest,
  testing::ValuesIn(SparseSPDSolver::available_backends()),
  backend_test_name);

TEST(SparseSPDSolver, Backends)
{
  const std::vector<SparseSPDSolver::Backend> all = SparseSPDSolver::available_backends();
  ASSERT_GE(all.size(), 2u);
  EXPECT_EQ(all[0], SparseSPDSolver::Backend::Builtin);
  EXPECT_EQ(SparseSPDSolver::default_backend(), SparseSPDSolver::Backend::Builtin);
  EXPECT_TRUE(SparseSPDSolver::available(SparseSPDSolver::Backend::SimplicialLDLT));
  std::set<std::string> names;
  for (const auto backend :
    { SparseSPDSolver::Backend::Builtin, SparseSPDSolver::Backend::Cholmod, SparseSPDSolver::Backend::SimplicialLDLT })
  {
    names.insert(SparseSPDSolver::backend_name(backend));
    const bool listed = std::find(all.begin(), all.end(), backend) != all.end();
    EXPECT_EQ(SparseSPDSolver::available(backend), listed);
    SparseSPDSolver solver(backend);
    EXPECT_EQ(solver.backend(), backend);
    if (!listed)
    {
      // A backend this build lacks: says so, and cannot become the default.
      EXPECT_FALSE(SparseSPDSolver::set_default_backend(backend));
      EXPECT_FALSE(solver.factorize(SparseMatrix(Eigen::MatrixXd::Identity(3, 3).sparseView())));
      EXPECT_NE(solver.error().find("this build has no"), std::string::npos) << solver.error();
    }
  }
  EXPECT_EQ(names.size(), 3u);
}

TEST(SparseSPDSolver, MumpsNeedsASession)
{
  // MUMPS runs over the ranks of an MPI run (DistributedSolver.h): never a solver of one
  // process, so not listed, and outside a DistributedSession it fails with one message.
  using Backend = SparseSPDSolver::Backend;
  const std::vector<Backend> all = SparseSPDSolver::available_backends();
  EXPECT_EQ(std::find(all.begin(), all.end(), Backend::Mumps), all.end());
  EXPECT_STREQ(SparseSPDSolver::backend_name(Backend::Mumps), "Mumps");
  EXPECT_FALSE(SparseSPDSolver::concurrent_solves(Backend::Mumps));
  EXPECT_TRUE(SparseSPDSolver(Backend::Builtin).concurrentSolves());
  SparseSPDSolver solver(Backend::Mumps);
  EXPECT_FALSE(solver.concurrentSolves());
  EXPECT_FALSE(solver.factorize(SparseMatrix(Eigen::MatrixXd::Identity(3, 3).sparseView())));
  const std::string expected =
    SparseSPDSolver::available(Backend::Mumps) ? "only be used during a parallel execution" : "this build has no Mumps";
  EXPECT_NE(solver.error().find(expected), std::string::npos) << solver.error();
  EXPECT_EQ(SparseSPDSolver::default_backend(), Backend::Builtin);
}

TEST_P(SolverTest, Solve3MatchesSimplicialLDLT)
{
  std::mt19937 rng(31);
  for (int n : { 1, 2, 7, 60, 500 })
  {
    SCOPED_TRACE(n);
    const SparseMatrix A = laplacian(rng, n, 2 * n, some_dirichlet(rng, n, 1 + n / 20));
    SparseSPDSolver solver(GetParam());
    ASSERT_TRUE(solver.factorize(A)) << solver.error();
    EXPECT_EQ(solver.size(), n);
    EXPECT_TRUE(solver.error().empty());
    const Points B = Points::Random(n, 3);
    Points X = B;
    solver.solve3(X);
    Eigen::SimplicialLDLT<SparseMatrix> reference(A);
    ASSERT_EQ(reference.info(), Eigen::Success);
    const Eigen::MatrixX3d expect = reference.solve(Eigen::MatrixX3d(B));
    EXPECT_LT((Eigen::MatrixX3d(X) - expect).norm() / expect.norm(), 1e-10);
    // And it actually solves the system.
    EXPECT_LT((A * Eigen::MatrixX3d(X) - Eigen::MatrixX3d(B)).norm() / B.norm(), 1e-10);
  }
}

TEST_P(SolverTest, SolveAnyColumnCount)
{
  std::mt19937 rng(32);
  const int n = 120;
  const SparseMatrix A = laplacian(rng, n, 200, some_dirichlet(rng, n, 4));
  SparseSPDSolver solver(GetParam());
  ASSERT_TRUE(solver.factorize(A)) << solver.error();
  Eigen::SimplicialLDLT<SparseMatrix> reference(A);
  for (int k : { 1, 2, 3, 4, 5, 7 })
  {
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, k);
    Eigen::MatrixXd X = B;
    solver.solve(X);
    const Eigen::MatrixXd expect = reference.solve(B);
    EXPECT_LT((X - expect).norm() / expect.norm(), 1e-10) << k << " columns";
  }
}

TEST_P(SolverTest, ReadsTheLowerTriangle)
{
  std::mt19937 rngFull(33), rngLower(33);
  const int n = 80;
  const Eigen::VectorXd d = some_dirichlet(rngFull, n, 3);
  some_dirichlet(rngLower, n, 3);
  const SparseMatrix full = laplacian(rngFull, n, 100, d);
  const SparseMatrix lower = laplacian(rngLower, n, 100, d, true);
  ASSERT_EQ(Eigen::MatrixXd(full).triangularView<Eigen::Lower>().toDenseMatrix(), Eigen::MatrixXd(lower));
  SparseSPDSolver a(GetParam()), b(GetParam());
  ASSERT_TRUE(a.factorize(full));
  ASSERT_TRUE(b.factorize(lower));
  const Points B = Points::Random(n, 3);
  Points Xa = B, Xb = B;
  a.solve3(Xa);
  b.solve3(Xb);
  EXPECT_LT((Xa - Xb).norm() / Xa.norm(), 1e-13);
}

TEST_P(SolverTest, SingularLaplacianIsRejected)
{
  if (GetParam() == SparseSPDSolver::Backend::Cholmod)
  {
    GTEST_SKIP() << "CHOLMOD has no pivot backstop (see below): it factors these singular matrices";
  }
  std::mt19937 rng(34);
  for (int n : { 2, 10, 50, 200 })
  {
    for (int trial = 0; trial < 3; ++trial)
    {
      const SparseMatrix A = laplacian(rng, n, 3 * n, Eigen::VectorXd::Zero(n));
      SparseSPDSolver solver(GetParam());
      EXPECT_FALSE(solver.factorize(A)) << "pure Laplacian, n = " << n << ", trial " << trial;
      EXPECT_FALSE(solver.error().empty());
    }
  }
}

// The pivot test (min pivot > 1e-14 max pivot) is a backstop, not the singularity check: the
// round-off left in the last pivot of a singular Laplacian grows with n (measured min/max pivot
// ratios of 1e-14 to 5e-14 at n = 2000 and 3e-13 at n = 4000), and no threshold separates those
// from the legitimately small pivots of a large, stiffness-contrasted mesh. So the callers never
// hand the solver a singular matrix: blend_weights and MaterialDeformer::prepare find the
// components without an anchor / pinned point on the graph first (TestBlendWeights,
// UnanchoredComponentOfAnySize). Up to n = 200 the backstop holds, as tested above, in the
// backends that see their pivots (built-in, SimplicialLDLT); CHOLMOD, kept for comparison, has
// none.

TEST_P(SolverTest, IndefiniteMatrixIsRejected)
{
  std::mt19937 rng(35);
  const int n = 40;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  d[3] = -50.0; // 1^T A 1 = sum(d) = -49 < 0: indefinite
  d[7] = 1.0;
  const SparseMatrix A = laplacian(rng, n, 60, d);
  SparseSPDSolver solver(GetParam());
  EXPECT_FALSE(solver.factorize(A));
  EXPECT_FALSE(solver.error().empty());
}

// Several matrices of one pattern (the anisotropic blend weights' three Laplacians): one
// symbolic analysis, one numeric factorization each, the same solutions as factoring from
// scratch. Sizes on both sides of the nested-dissection threshold (20000).
TEST_P(SolverTest, NumericRefactorizationReusesTheAnalysis)
{
  std::mt19937 rng(37);
  const auto backend = GetParam();
  for (const auto& [nx, ny] : { std::pair<int, int>{ 9, 7 }, { 40, 30 }, { 150, 150 } })
  {
    SCOPED_TRACE(testing::Message() << "grid " << nx << "x" << ny);
    const SparseMatrix A = grid_laplacian(rng, nx, ny);
    SparseSPDSolver shared(backend);
    ASSERT_TRUE(shared.analyzePattern(A)) << shared.error();
    for (int field = 0; field < 3; ++field)
    {
      const SparseMatrix Af = field == 0 ? A : rescaled(rng, A);
      ASSERT_TRUE(shared.factorizeNumeric(Af)) << shared.error();
      SparseSPDSolver fresh(backend);
      ASSERT_TRUE(fresh.factorize(Af)) << fresh.error();
      const Points B = Points::Random(Af.rows(), 3);
      Points X = B, Y = B;
      shared.solve3(X);
      fresh.solve3(Y);
      EXPECT_EQ(shared.size(), Af.rows());
      EXPECT_LT((X - Y).norm() / Y.norm(), 1e-12);
      EXPECT_LT((Af * Eigen::MatrixX3d(X) - Eigen::MatrixX3d(B)).norm() / B.norm(), 1e-9);
    }
    EXPECT_EQ(shared.analysisCount(), 1);
    EXPECT_EQ(shared.numericFactorizationCount(), 3);
  }
}

TEST_P(SolverTest, NumericRefactorizationChecksThePattern)
{
  std::mt19937 rng(38);
  SparseSPDSolver solver(GetParam());
  const SparseMatrix A = grid_laplacian(rng, 6, 5);
  EXPECT_FALSE(solver.factorizeNumeric(A));
  EXPECT_NE(solver.error().find("no symbolic analysis"), std::string::npos) << solver.error();
  ASSERT_TRUE(solver.analyzePattern(A));
  // One more off-diagonal pair (2, 17): another pattern.
  SparseMatrix B = A;
  B.coeffRef(17, 2) = -0.5;
  B.coeffRef(2, 17) = -0.5;
  B.coeffRef(2, 2) += 0.5;
  B.coeffRef(17, 17) += 0.5;
  EXPECT_FALSE(solver.factorizeNumeric(B));
  EXPECT_NE(solver.error().find("does not have the analyzed sparsity pattern"), std::string::npos) << solver.error();
  EXPECT_FALSE(solver.factorizeNumeric(grid_laplacian(rng, 5, 6).topLeftCorner(29, 29)));
  // As many entries in every column, one of them in another row: another pattern too.
  std::vector<Eigen::Triplet<double>> moved;
  bool once = false;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      const bool move = !once && it.row() > j && it.row() + 1 < A.rows() && A.coeff(it.row() + 1, j) == 0.0;
      once = once || move;
      moved.emplace_back(move ? it.row() + 1 : it.row(), j, it.value());
    }
  }
  ASSERT_TRUE(once);
  SparseMatrix D(A.rows(), A.cols());
  D.setFromTriplets(moved.begin(), moved.end());
  EXPECT_EQ(D.nonZeros(), A.nonZeros());
  EXPECT_FALSE(solver.factorizeNumeric(D));
  EXPECT_NE(solver.error().find("does not have the analyzed sparsity pattern"), std::string::npos) << solver.error();
  // Not positive definite, right pattern: rejected, and the analysis is still usable.
  SparseMatrix C = A;
  C.coeffRef(0, 0) = -100.0;
  EXPECT_FALSE(solver.factorizeNumeric(C));
  // No factorization: the solves change nothing.
  Points X = Points::Ones(A.rows(), 3);
  solver.solve3(X);
  EXPECT_EQ(X, Points::Ones(A.rows(), 3));
  EXPECT_TRUE(solver.factorizeNumeric(A)) << solver.error();
  EXPECT_EQ(solver.analysisCount(), 1);
  EXPECT_EQ(solver.numericFactorizationCount(), 1);
}
