// What the backends around one of Eigen's sparse solvers share: the analysis and the solves
// through Eigen's interface (analyzePattern, info, solve). A backend derives from it and adds
// the numeric factorization (its failure test and message) and factorNonZeros().
#pragma once

#include "SolverBackend.h"

namespace mdcore
{
template<typename Solver>
class EigenSolverBackend : public SolverBackend
{
public:
  std::string analyze(const SparseMatrix& A) override
  {
    this->solver.analyzePattern(A);
    return this->solver.info() == Eigen::Success ? std::string() : "the symbolic analysis failed";
  }

  void solve3(Eigen::Ref<Points> B) const override
  {
    const Eigen::MatrixX3d x = this->solver.solve(Eigen::MatrixX3d(B));
    B = x;
  }

  void solve(Eigen::MatrixXd& B) const override
  {
    const Eigen::MatrixXd x = this->solver.solve(B);
    B = x;
  }

protected:
  Solver solver;
};
} // namespace mdcore
