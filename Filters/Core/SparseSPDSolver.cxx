// The seam itself: what every backend needs (input checks, the analyzed pattern, counts, error
// text); the backends (SolverBackend.h) do the factorizations and solves.
#include "SparseSPDSolver.h"

#include "DistributedSolver.h"
#include "Hash.h"
#include "SolverBackend.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <string>

namespace mdcore
{
std::unique_ptr<SolverBackend> make_mumps_backend(); // DistributedSolver.cxx, not in the table

namespace
{
std::atomic<SparseSPDSolver::Backend> DefaultBackend{ SparseSPDSolver::Backend::Builtin };

/// A itself if it is compressed, else a compressed copy in storage.
const SparseMatrix& compressed(const SparseMatrix& A, SparseMatrix& storage)
{
  if (A.isCompressed())
  {
    return A;
  }
  storage = A;
  storage.makeCompressed();
  return storage;
}

/// A new backend of the kind; nullptr if this build lacks it.
std::unique_ptr<SolverBackend> make_backend(SparseSPDSolver::Backend backend)
{
  for (int i = 0; i < SolverBackendCount; ++i)
  {
    if (SolverBackends[i].backend == backend)
    {
      return SolverBackends[i].make();
    }
  }
  return backend == SparseSPDSolver::Backend::Mumps ? make_mumps_backend() : nullptr;
}

/// A 128-bit fingerprint of A's lower-triangle pattern (its size, then per column its rows and
/// its count), two independent chains of mix64: another pattern gets another fingerprint but
/// for a chance of about 2^-128, in 16 bytes instead of a copy of the pattern (which at 1M faces
/// was 18 MB held as long as the solver lived, for each system).
std::pair<std::uint64_t, std::uint64_t> pattern_fingerprint(const SparseMatrix& A)
{
  std::uint64_t a = 0x9e3779b97f4a7c15ULL, b = 0xc2b2ae3d27d4eb4fULL;
  const auto add = [&](std::uint64_t v)
  {
    a = mix64(a ^ (v + 0x165667b19e3779f9ULL));
    b = mix64(b + v * 0xd6e8feb86659fd93ULL + 0x27d4eb2f165667c5ULL);
  };
  add(static_cast<std::uint64_t>(A.rows()));
  add(static_cast<std::uint64_t>(A.cols()));
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
  {
    std::uint64_t count = 0;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() >= j)
      {
        add(static_cast<std::uint64_t>(it.row()));
        ++count;
      }
    }
    add(~count);
  }
  return { a, b };
}
} // namespace

struct SparseSPDSolver::Impl
{
  std::unique_ptr<SolverBackend> backend; ///< nullptr: this build lacks it
  bool factored = false;
  // The analyzed pattern, to check the matrices factorizeNumeric() gets.
  bool analyzed = false;
  Eigen::Index rows = 0;
  std::pair<std::uint64_t, std::uint64_t> pattern{ 0, 0 };

  void store_pattern(const SparseMatrix& A)
  {
    this->rows = A.rows();
    this->pattern = pattern_fingerprint(A);
  }

  bool has_pattern(const SparseMatrix& A) const
  {
    return this->analyzed && A.rows() == this->rows && A.cols() == this->rows &&
           pattern_fingerprint(A) == this->pattern;
  }
};

SparseSPDSolver::Backend SparseSPDSolver::default_backend()
{
  return DefaultBackend.load();
}

bool SparseSPDSolver::set_default_backend(Backend backend)
{
  if (!available(backend))
  {
    return false;
  }
  DefaultBackend.store(backend);
  return true;
}

SparseSPDSolver::SparseSPDSolver(Backend backend)
  : P(new Impl)
  , Kind(backend)
{
  this->P->backend = make_backend(backend);
}
SparseSPDSolver::~SparseSPDSolver() = default;
SparseSPDSolver::SparseSPDSolver(SparseSPDSolver&&) noexcept = default;
SparseSPDSolver& SparseSPDSolver::operator=(SparseSPDSolver&&) noexcept = default;

bool SparseSPDSolver::available(Backend backend)
{
  if (backend == Backend::Mumps)
  {
    return distributed_solver_available();
  }
  for (int i = 0; i < SolverBackendCount; ++i)
  {
    if (SolverBackends[i].backend == backend)
    {
      return true;
    }
  }
  return false;
}

std::vector<SparseSPDSolver::Backend> SparseSPDSolver::available_backends()
{
  std::vector<Backend> all;
  for (int i = 0; i < SolverBackendCount; ++i)
  {
    all.push_back(SolverBackends[i].backend);
  }
  return all;
}

const char* SparseSPDSolver::backend_name(Backend backend)
{
  switch (backend)
  {
    case Backend::Builtin:
      return "Builtin";
    case Backend::Cholmod:
      return "Cholmod";
    case Backend::SimplicialLDLT:
      return "SimplicialLDLT";
    case Backend::Mumps:
      return "Mumps";
  }
  return "unknown";
}

bool SparseSPDSolver::analyzePattern(const SparseMatrix& Ain)
{
  this->Error.clear();
  this->Size = 0;
  this->P->analyzed = this->P->factored = false;
  if (Ain.rows() != Ain.cols())
  {
    this->Error = "the matrix is not square";
    return false;
  }
  if (!this->P->backend)
  {
    this->Error = std::string("this build has no ") + backend_name(this->Kind) + " backend";
    return false;
  }
  SparseMatrix storage;
  const SparseMatrix& A = compressed(Ain, storage);
  this->Error = this->P->backend->analyze(A);
  if (!this->Error.empty())
  {
    return false;
  }
  this->P->store_pattern(A);
  this->P->analyzed = true;
  ++this->Analyses;
  return true;
}

bool SparseSPDSolver::factorizeNumeric(const SparseMatrix& Ain)
{
  this->Error.clear();
  this->Size = 0;
  this->P->factored = false;
  SparseMatrix storage;
  const SparseMatrix& A = compressed(Ain, storage);
  if (!this->P->has_pattern(A))
  {
    this->Error = this->P->analyzed ? "the matrix does not have the analyzed sparsity pattern"
                                    : "no symbolic analysis (analyzePattern) before the numeric factorization";
    return false;
  }
  this->Error = this->P->backend->factorize(A);
  if (!this->Error.empty())
  {
    // A single-precision factorization can fail where the double one would not (a pivot
    // rounded to zero or below): the double one decides.
    return this->P->backend->singlePrecision() && this->refactor_in_double(A);
  }
  this->P->factored = true;
  this->Size = A.rows();
  ++this->NumericFactorizations;
  return true;
}

bool SparseSPDSolver::factorize(const SparseMatrix& A)
{
  return this->analyzePattern(A) && this->factorizeNumeric(A);
}

TreeSplitShares SparseSPDSolver::treeSplit() const
{
  return this->P->backend ? this->P->backend->treeSplit() : TreeSplitShares();
}

Eigen::Index SparseSPDSolver::factorNonZeros() const
{
  return this->P->backend ? this->P->backend->factorNonZeros() : -1;
}

void SparseSPDSolver::solve3(Eigen::Ref<Points> B) const
{
  if (this->P->factored)
  {
    this->P->backend->solve3(B);
  }
}

void SparseSPDSolver::solve(Eigen::MatrixXd& B) const
{
  if (this->P->factored)
  {
    this->P->backend->solve(B);
  }
}

void SparseSPDSolver::allowSinglePrecision(bool allow)
{
  if (this->P->backend)
  {
    this->P->backend->allowSinglePrecision(allow);
  }
}

bool SparseSPDSolver::singlePrecision() const
{
  return this->P->backend && this->P->backend->singlePrecision();
}

namespace
{
/// B <- A^-1 B by a double factor with one step of refinement, in two n by k buffers.
void solve_refined_once(const SparseSPDSolver& solver, const SparseMatrix& A, Eigen::MatrixXd& B)
{
  Eigen::MatrixXd x = B;
  solver.solve(x);
  B.noalias() -= A.selfadjointView<Eigen::Lower>() * x;
  solver.solve(B);
  B += x;
}

/// B <- A^-1 B by a single-precision factor, refined in double until the residual is at
/// double precision's level: each column's residual within 64 u (|A| |x| + |b|) in the max
/// norm. The solution x builds up in B's storage while b is kept as its nonzeros (a blend
/// weight's right-hand side is nonzero only next to the anchors: at 1M faces and 2 anchors,
/// 16 MB less than a dense copy). The residuals go to the solver in single precision, one
/// double column at a time (24 MB less than a double n by k residual and its single copy).
/// Stops when a step no longer halves the residual. Returns whether it got there; B is
/// unchanged if not.
bool solve_refined_single(const SolverBackend& backend, const SparseMatrix& A, Eigen::MatrixXd& B)
{
  const auto Asym = A.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd rowSum = Eigen::VectorXd::Zero(A.rows()); // of |A|: its max is A's inf norm
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() >= j)
      {
        rowSum[it.row()] += std::abs(it.value());
        rowSum[j] += it.row() > j ? std::abs(it.value()) : 0.0;
      }
    }
  }
  const double infNormA = rowSum.size() ? rowSum.maxCoeff() : 0.0;
  rowSum = Eigen::VectorXd();
  const SparseMatrix b = B.sparseView(); // exact zeros dropped, so B comes back exactly
  const Eigen::VectorXd bNorm = B.cwiseAbs().colwise().maxCoeff().transpose();
  Eigen::MatrixXf r = B.cast<float>();
  Eigen::MatrixXd& x = B;
  x.setZero();
  Eigen::VectorXd column;
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step)
  {
    backend.solve(r);
    x += r.cast<double>();
    double worst = 0.0; // the largest residual relative to its column's tolerance
    for (Eigen::Index c = 0; c < B.cols(); ++c)
    {
      column = b.col(c);
      column.noalias() -= Asym * x.col(c);
      const double tolerance =
        64.0 * std::numeric_limits<double>::epsilon() * (infNormA * x.col(c).cwiseAbs().maxCoeff() + bNorm[c]);
      worst = std::max(worst, column.cwiseAbs().maxCoeff() / std::max(tolerance, std::numeric_limits<double>::min()));
      r.col(c) = column.cast<float>();
    }
    if (worst <= 1.0)
    {
      return true;
    }
    if (!(worst < 0.5 * previous) || step == 30)
    {
      B = b;
      return false;
    }
    previous = worst;
  }
}
} // namespace

bool SparseSPDSolver::refactor_in_double(const SparseMatrix& A)
{
  this->P->backend->allowSinglePrecision(false);
  return this->analyzePattern(A) && this->factorizeNumeric(A);
}

bool SparseSPDSolver::solveRefined(const SparseMatrix& A, Eigen::MatrixXd& B)
{
  if (!this->P->factored)
  {
    return false;
  }
  if (this->singlePrecision())
  {
    if (solve_refined_single(*this->P->backend, A, B))
    {
      return true;
    }
    if (!this->refactor_in_double(A))
    {
      return false;
    }
  }
  solve_refined_once(*this, A, B);
  return true;
}
} // namespace mdcore
