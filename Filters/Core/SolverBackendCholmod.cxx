// The CHOLMOD backend (supernodal, through Eigen's wrapper), kept to compare with the built-in
// one. Compiled only with MATERIALDEFORM_USE_CHOLMOD.
#include "EigenSolverBackend.h"

#include <Eigen/CholmodSupport>

namespace mdcore
{
namespace
{
class CholmodBackend final : public EigenSolverBackend<Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>>
{
public:
  std::string factorize(const SparseMatrix& A) override
  {
    this->solver.factorize(A);
    return this->solver.info() == Eigen::Success ? std::string()
                                                 : "CHOLMOD factorization failed: the matrix is not positive definite";
  }

  Eigen::Index factorNonZeros() const override
  {
    // CHOLMOD's cholmod() is not const; reading its counters changes nothing.
    auto& solver = const_cast<Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>&>(this->solver);
    return static_cast<Eigen::Index>(solver.cholmod().lnz);
  }
};
} // namespace

std::unique_ptr<SolverBackend> make_cholmod_backend()
{
  return std::make_unique<CholmodBackend>();
}
} // namespace mdcore
