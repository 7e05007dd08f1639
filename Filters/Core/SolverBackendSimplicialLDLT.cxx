// Eigen's SimplicialLDLT (AMD ordering, column-by-column L D L^T): a plain, independent
// implementation to check the others against and compare with.
#include "EigenSolverBackend.h"

#include <Eigen/SparseCholesky>

namespace mdcore
{
namespace
{
class SimplicialLDLTBackend final : public EigenSolverBackend<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>>
{
public:
  std::string factorize(const SparseMatrix& A) override
  {
    this->solver.factorize(A);
    if (this->solver.info() != Eigen::Success)
    {
      return "SimplicialLDLT factorization failed: the matrix is not positive definite";
    }
    // L D L^T exists for some indefinite matrices too: the pivots are D's diagonal.
    const Eigen::VectorXd& d = this->solver.vectorD();
    if (d.size() > 0 && !pivots_look_definite(d.minCoeff(), d.maxCoeff()))
    {
      return "SimplicialLDLT factorization failed: the matrix is singular or indefinite";
    }
    return {};
  }

  /// L's strictly lower entries and D.
  Eigen::Index factorNonZeros() const override
  {
    return this->solver.matrixL().nestedExpression().nonZeros() + this->solver.vectorD().size();
  }
};
} // namespace

std::unique_ptr<SolverBackend> make_simplicialldlt_backend()
{
  return std::make_unique<SimplicialLDLTBackend>();
}
} // namespace mdcore
