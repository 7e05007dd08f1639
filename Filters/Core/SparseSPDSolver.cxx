#include "SparseSPDSolver.h"

#include <Eigen/SparseCholesky>
#ifdef MDCORE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <atomic>

namespace mdcore
{
namespace
{
std::atomic<SparseSPDSolver::Backend> DefaultBackend{ SparseSPDSolver::Backend::SimplicialLDLT };
} // namespace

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

struct SparseSPDSolver::Impl
{
  // Copies of the factor in the layout the fused solve walks: strictly lower L by column.
  std::vector<int> colStart, rowIndex;
  std::vector<double> value, inverseDiagonal;
  std::vector<int> perm; // perm[i]: row of P b that b_i goes to
#ifdef MDCORE_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholmod;
#endif
};

SparseSPDSolver::SparseSPDSolver(Backend backend)
  : P(new Impl)
  , Kind(backend)
{
}
SparseSPDSolver::~SparseSPDSolver() = default;
SparseSPDSolver::SparseSPDSolver(SparseSPDSolver&&) noexcept = default;
SparseSPDSolver& SparseSPDSolver::operator=(SparseSPDSolver&&) noexcept = default;

bool SparseSPDSolver::available(Backend backend)
{
#ifdef MDCORE_HAVE_CHOLMOD
  (void)backend;
  return true;
#else
  return backend == Backend::SimplicialLDLT;
#endif
}

bool SparseSPDSolver::factorize(const SparseMatrix& A)
{
  this->Size = A.rows();
  this->Error.clear();
  if (this->Kind == Backend::Cholmod)
  {
#ifdef MDCORE_HAVE_CHOLMOD
    this->P->cholmod.compute(A);
    if (this->P->cholmod.info() != Eigen::Success)
    {
      this->Error = "CHOLMOD factorization failed: the matrix is not positive definite";
      return false;
    }
    return true;
#else
    this->Error = "this build has no CHOLMOD";
    return false;
#endif
  }
  Impl& d = *this->P;
  // Eigen's factor is only needed until the fused solve has its own copy of it.
  auto ldlt = std::make_unique<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>>(A);
  if (ldlt->info() != Eigen::Success)
  {
    this->Error = "LDLT factorization failed: the matrix is not positive definite";
    return false;
  }
  const Eigen::VectorXd& diag = ldlt->vectorD();
  // A singular or indefinite matrix can factor "successfully" with a tiny or negative pivot.
  const double scale = diag.cwiseAbs().maxCoeff();
  if (!(diag.minCoeff() > 1e-14 * scale))
  {
    this->Error = "LDLT factorization failed: the matrix is singular or indefinite";
    return false;
  }
  const SparseMatrix& L = ldlt->matrixL().nestedExpression();
  const Eigen::Index n = L.cols();
  d.colStart.assign(static_cast<size_t>(n) + 1, 0);
  d.rowIndex.clear();
  d.value.clear();
  d.rowIndex.reserve(static_cast<size_t>(L.nonZeros()));
  d.value.reserve(static_cast<size_t>(L.nonZeros()));
  for (Eigen::Index j = 0; j < n; ++j)
  {
    for (SparseMatrix::InnerIterator it(L, j); it; ++it)
    {
      if (it.row() > j)
      {
        d.rowIndex.push_back(static_cast<int>(it.row()));
        d.value.push_back(it.value());
      }
    }
    d.colStart[j + 1] = static_cast<int>(d.rowIndex.size());
  }
  d.inverseDiagonal.resize(static_cast<size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j)
  {
    d.inverseDiagonal[j] = 1.0 / diag[j];
  }
  const auto& indices = ldlt->permutationP().indices();
  d.perm.assign(indices.data(), indices.data() + indices.size());
  return true;
}

Eigen::Index SparseSPDSolver::factorNonZeros() const
{
#ifdef MDCORE_HAVE_CHOLMOD
  if (this->Kind == Backend::Cholmod)
  {
    return -1; // not exposed by Eigen's wrapper
  }
#endif
  return static_cast<Eigen::Index>(this->P->value.size());
}

void SparseSPDSolver::solve3(Eigen::Ref<Points> B) const
{
#ifdef MDCORE_HAVE_CHOLMOD
  if (this->Kind == Backend::Cholmod)
  {
    Eigen::MatrixX3d x = this->P->cholmod.solve(Eigen::MatrixX3d(B));
    B = x;
    return;
  }
#endif
  const Impl& d = *this->P;
  const Eigen::Index n = this->Size;
  std::vector<Eigen::Vector3d> y(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    y[d.perm[i]] = B.row(i).transpose();
  }
  const int* colStart = d.colStart.data();
  const int* row = d.rowIndex.data();
  const double* val = d.value.data();
  // Forward: L z = P b.
  for (Eigen::Index j = 0; j < n; ++j)
  {
    const Eigen::Vector3d yj = y[j];
    for (int p = colStart[j]; p < colStart[j + 1]; ++p)
    {
      y[row[p]] -= val[p] * yj;
    }
  }
  // Diagonal, then backward: L^T x = D^-1 z.
  for (Eigen::Index j = n - 1; j >= 0; --j)
  {
    Eigen::Vector3d yj = y[j] * d.inverseDiagonal[j];
    for (int p = colStart[j]; p < colStart[j + 1]; ++p)
    {
      yj -= val[p] * y[row[p]];
    }
    y[j] = yj;
  }
  for (Eigen::Index i = 0; i < n; ++i)
  {
    B.row(i) = y[d.perm[i]].transpose();
  }
}

void SparseSPDSolver::solve(Eigen::MatrixXd& B) const
{
  for (Eigen::Index c = 0; c + 2 < B.cols(); c += 3)
  {
    Points block = B.middleCols(c, 3);
    this->solve3(block);
    B.middleCols(c, 3) = block;
  }
  const Eigen::Index rest = B.cols() % 3;
  if (rest != 0)
  {
    Points block = Points::Zero(B.rows(), 3);
    block.leftCols(rest) = B.rightCols(rest);
    this->solve3(block);
    B.rightCols(rest) = block.leftCols(rest);
  }
}
} // namespace mdcore
