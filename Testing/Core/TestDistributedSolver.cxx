// The MUMPS backend under mpiexec (DistributedSolver.h), without ParaView: rank 0 holds a
// DistributedSession and solves, every other rank serves. Every test runs on every rank in the
// same order; rank 0 checks, and a rank whose session or service did not end would hang the
// test (ctest's timeout fails it).
#include "DistributedSolver.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <Eigen/Dense>

#include <cmath>

namespace mdcore
{
namespace
{
MPI_Comm World = MPI_COMM_WORLD;

int rank()
{
  int r = 0;
  MPI_Comm_rank(World, &r);
  return r;
}

/// The 5-point Laplacian of an n x n grid plus `shift` on the diagonal (SPD for shift > 0), both
/// triangles stored if `full`, else the lower one only.
SparseMatrix grid_laplacian(int n, double shift, bool full)
{
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      t.emplace_back(id(i, j), id(i, j), 4.0 + shift);
      for (const auto& [di, dj] : { std::pair<int, int>{ 1, 0 }, std::pair<int, int>{ 0, 1 } })
      {
        if (i + di < n && j + dj < n)
        {
          t.emplace_back(id(i + di, j + dj), id(i, j), -1.0);
          if (full)
          {
            t.emplace_back(id(i, j), id(i + di, j + dj), -1.0);
          }
        }
      }
    }
  }
  SparseMatrix A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

/// Runs `onRankZero` inside a session on rank 0 while the other ranks serve it.
void on_rank_zero(const std::function<void()>& onRankZero)
{
  if (rank() == 0)
  {
    DistributedSession session(&World);
    onRankZero();
  }
  else
  {
    distributed_serve(&World);
  }
}

/// The same on every rank (an integer).
bool same_on_every_rank(int value)
{
  int low = 0, high = 0;
  MPI_Allreduce(&value, &low, 1, MPI_INT, MPI_MIN, World);
  MPI_Allreduce(&value, &high, 1, MPI_INT, MPI_MAX, World);
  return low == high;
}

TEST(DistributedSolver, SolvesAsTheBuiltInBackendAndRefactorsOnOneAnalysis)
{
  for (bool full : { false, true }) // the values handed over as they are, or copied
  {
    on_rank_zero(
      [&]()
      {
        const SparseMatrix A = grid_laplacian(40, 0.01, full);
        Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(
          A.rows(), 3, [](Eigen::Index i, Eigen::Index j) { return std::sin(0.37 * double(i) + 1.3 * double(j)); });
        SparseSPDSolver mumps(SparseSPDSolver::Backend::Mumps), builtin(SparseSPDSolver::Backend::Builtin);
        ASSERT_TRUE(mumps.analyzePattern(A)) << mumps.error();
        ASSERT_TRUE(mumps.factorizeNumeric(A)) << mumps.error();
        ASSERT_TRUE(builtin.factorize(A)) << builtin.error();
        Eigen::MatrixXd x = B, reference = B;
        mumps.solve(x);
        builtin.solve(reference);
        EXPECT_LT((x - reference).norm() / reference.norm(), 1e-12) << (full ? "full" : "lower");
        EXPECT_GT(mumps.factorNonZeros(), A.nonZeros() / (full ? 2 : 1));
        // Twice the matrix on the same analysis: half the solution.
        const SparseMatrix twice = 2.0 * A;
        ASSERT_TRUE(mumps.factorizeNumeric(twice)) << mumps.error();
        Eigen::MatrixXd half = B;
        mumps.solve(half);
        EXPECT_LT((2.0 * half - reference).norm() / reference.norm(), 1e-12);
        EXPECT_EQ(mumps.analysisCount(), 1);
        EXPECT_EQ(mumps.numericFactorizationCount(), 2);
      });
    EXPECT_TRUE(same_on_every_rank(distributed_instances()));
  }
}

/// The n by n grid's Laplacian with free (Neumann) sides plus shift on the diagonal: its
/// condition number grows like 8 / shift.
SparseMatrix free_grid_laplacian(int n, double shift)
{
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      t.emplace_back(i * n + j, i * n + j, shift);
      for (const auto& [di, dj] : { std::pair<int, int>{ 1, 0 }, std::pair<int, int>{ 0, 1 } })
      {
        if (i + di < n && j + dj < n)
        {
          const int a = i * n + j, b = (i + di) * n + j + dj;
          t.emplace_back(a, a, 1.0);
          t.emplace_back(b, b, 1.0);
          t.emplace_back(b, a, -1.0);
        }
      }
    }
  }
  SparseMatrix A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

TEST(DistributedSolver, ThreeColumnsRowMajorAsTheBuiltInBackend)
{
  on_rank_zero(
    [&]()
    {
      const SparseMatrix A = grid_laplacian(37, 0.01, false); // 1369 rows: odd, the transpose's cycles uneven
      Points B = Points::NullaryExpr(
        A.rows(), 3, [](Eigen::Index i, Eigen::Index j) { return std::cos(0.21 * double(i) - 0.7 * double(j)); });
      SparseSPDSolver mumps(SparseSPDSolver::Backend::Mumps), builtin(SparseSPDSolver::Backend::Builtin);
      ASSERT_TRUE(mumps.factorize(A)) << mumps.error();
      ASSERT_TRUE(builtin.factorize(A)) << builtin.error();
      Points x = B, reference = B;
      mumps.solve3(x);
      builtin.solve3(reference);
      EXPECT_LT((x - reference).norm() / reference.norm(), 1e-12);
      // A block of a larger matrix (outer stride 3, not at the start): only its rows change.
      Points wide = Points::Zero(A.rows() + 2, 3);
      wide.middleRows(1, A.rows()) = B;
      mumps.solve3(wide.middleRows(1, A.rows()));
      EXPECT_LT((wide.middleRows(1, A.rows()) - reference).norm() / reference.norm(), 1e-12);
      EXPECT_EQ(wide.row(0).norm() + wide.row(A.rows() + 1).norm(), 0.0);
    });
}

TEST(DistributedSolver, SinglePrecisionFactorRefinesToDoubleAccuracyOrFallsBackToDouble)
{
  on_rank_zero(
    [&]()
    {
      // Well conditioned: the single-precision factor, refined, as the built-in double one.
      const SparseMatrix A = grid_laplacian(40, 0.01, false);
      const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(
        A.rows(), 2, [](Eigen::Index i, Eigen::Index j) { return std::sin(0.37 * double(i) + 1.3 * double(j)); });
      SparseSPDSolver mumps(SparseSPDSolver::Backend::Mumps), builtin(SparseSPDSolver::Backend::Builtin);
      mumps.allowSinglePrecision(true);
      builtin.allowSinglePrecision(true); // ignored: the built-in backend factors in double
      ASSERT_TRUE(mumps.factorize(A)) << mumps.error();
      ASSERT_TRUE(builtin.factorize(A)) << builtin.error();
      EXPECT_TRUE(mumps.singlePrecision());
      EXPECT_FALSE(builtin.singlePrecision());
      Eigen::MatrixXd x = B, reference = B, unrefined = B;
      mumps.solve(unrefined);
      ASSERT_TRUE(mumps.solveRefined(A, x)) << mumps.error();
      ASSERT_TRUE(builtin.solveRefined(A, reference)) << builtin.error();
      EXPECT_GT((unrefined - reference).norm() / reference.norm(), 1e-9); // the factor is single
      EXPECT_LT((x - reference).norm() / reference.norm(), 1e-13);
      EXPECT_EQ(mumps.analysisCount(), 1);
      EXPECT_EQ(mumps.numericFactorizationCount(), 1);

      // Condition number near 1e11: beyond single precision; the solver factors again in double.
      const SparseMatrix hard = free_grid_laplacian(40, 1e-10);
      SparseSPDSolver hardMumps(SparseSPDSolver::Backend::Mumps), hardBuiltin(SparseSPDSolver::Backend::Builtin);
      hardMumps.allowSinglePrecision(true);
      ASSERT_TRUE(hardMumps.factorize(hard)) << hardMumps.error();
      ASSERT_TRUE(hardBuiltin.factorize(hard)) << hardBuiltin.error();
      Eigen::MatrixXd y = B, hardReference = B;
      ASSERT_TRUE(hardMumps.solveRefined(hard, y)) << hardMumps.error();
      ASSERT_TRUE(hardBuiltin.solveRefined(hard, hardReference)) << hardBuiltin.error();
      EXPECT_FALSE(hardMumps.singlePrecision());
      EXPECT_EQ(hardMumps.analysisCount(), 2);
      EXPECT_GE(hardMumps.numericFactorizationCount(), 1); // 2 if the single-precision one succeeded
      const Eigen::MatrixXd residual = B - hard.selfadjointView<Eigen::Lower>() * y;
      EXPECT_LT(residual.norm() / (8.0 * y.norm()), 1e-14); // backward stable: within u |A| |y| (|A| <= 8)
      EXPECT_LT((y - hardReference).norm() / hardReference.norm(), 1e-4);
    });
  EXPECT_TRUE(same_on_every_rank(distributed_instances()));
}

TEST(DistributedSolver, AnIndefiniteMatrixFailsWithOneMessageAndEveryRankGoesOn)
{
  on_rank_zero(
    [&]()
    {
      // A shift below minus the smallest eigenvalue (about 0.01 here): indefinite.
      const SparseMatrix A = grid_laplacian(20, -1.0, false);
      SparseSPDSolver mumps(SparseSPDSolver::Backend::Mumps);
      ASSERT_TRUE(mumps.analyzePattern(A)) << mumps.error();
      EXPECT_FALSE(mumps.factorizeNumeric(A));
      EXPECT_NE(mumps.error().find("distributed solver (MUMPS) factorization"), std::string::npos) << mumps.error();
      EXPECT_NE(mumps.error().find("not positive definite"), std::string::npos) << mumps.error();
      EXPECT_EQ(mumps.error().find('\n'), std::string::npos) << "one line";
    });
  // Both the failed solver and the session are gone on every rank: the next session works.
  EXPECT_TRUE(same_on_every_rank(distributed_instances()));
  on_rank_zero(
    [&]()
    {
      const SparseMatrix A = grid_laplacian(10, 0.5, false);
      SparseSPDSolver mumps(SparseSPDSolver::Backend::Mumps);
      EXPECT_TRUE(mumps.factorize(A)) << mumps.error();
      Eigen::MatrixXd x = Eigen::MatrixXd::Ones(A.rows(), 1);
      mumps.solve(x);
      const Eigen::MatrixXd residual = A.selfadjointView<Eigen::Lower>() * x - Eigen::MatrixXd::Ones(A.rows(), 1);
      EXPECT_LT(residual.norm(), 1e-12 * std::sqrt(double(A.rows())));
    });
  EXPECT_TRUE(same_on_every_rank(distributed_instances()));
}

TEST(DistributedSolver, ASolverThatOutlivesItsSessionIsEndedAtTheNext)
{
  std::unique_ptr<SparseSPDSolver> kept;
  on_rank_zero(
    [&]()
    {
      kept = std::make_unique<SparseSPDSolver>(SparseSPDSolver::Backend::Mumps);
      EXPECT_TRUE(kept->factorize(grid_laplacian(8, 0.5, false))) << kept->error();
    });
  EXPECT_TRUE(same_on_every_rank(distributed_instances()));
  EXPECT_GE(distributed_instances(), 1) << "the factorization outlives the session";
  kept.reset(); // outside a session: rank 0 only remembers it
  on_rank_zero([]() {});
  EXPECT_EQ(distributed_instances(), 0);
  EXPECT_TRUE(same_on_every_rank(distributed_instances()));
}
} // namespace
} // namespace mdcore

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (mdcore::rank() != 0)
  {
    // One report: rank 0's.
    ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int anyFailed = 0;
  MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return anyFailed;
}
