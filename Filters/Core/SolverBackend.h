// The interface behind SparseSPDSolver, and the table of the backends a build has.
//
// A backend is one file, SolverBackend<Name>.cxx, that implements SolverBackend and defines its
// factory make_<name>_backend() (name in lower case) for SparseSPDSolver::Backend::<Name>.
// Filters/Core/CMakeLists.txt lists the backends of the build (optional ones behind their build
// option) and generates the table below from that list (SolverBackendTable.cxx.in).
#pragma once

#include "MeshTypes.h"
#include "SparseSPDSolver.h"

#include <memory>
#include <string>

namespace mdcore
{
/// One factorization of a sparse symmetric positive definite matrix. SparseSPDSolver does what
/// every backend needs (a square, compressed matrix; the pattern check between analysis and
/// numeric factorization; the counts and the error text), so a backend gets only valid calls:
/// analyze() first, factorize() only with the analyzed pattern, the solves only after a
/// successful factorize().
class SolverBackend
{
public:
  virtual ~SolverBackend() = default;

  /// Symbolic analysis of A's pattern (A square and compressed; its lower triangle is read).
  /// Returns an empty string, or why it failed.
  virtual std::string analyze(const SparseMatrix& A) = 0;

  /// Numeric factorization of A, which has the analyzed pattern. Returns an empty string, or
  /// why it failed (for SparseSPDSolver::error()); the analysis stays usable either way.
  virtual std::string factorize(const SparseMatrix& A) = 0;

  /// In place: B (n by 3, row-major) <- A^-1 B.
  virtual void solve3(Eigen::Ref<Points> B) const = 0;

  /// In place: B (n by k) <- A^-1 B.
  virtual void solve(Eigen::MatrixXd& B) const = 0;

  /// The same in single precision (the refinement steps of a single-precision factor, see
  /// SparseSPDSolver::solveRefined); by default through a double copy.
  virtual void solve(Eigen::MatrixXf& B) const
  {
    Eigen::MatrixXd columns = B.cast<double>();
    this->solve(columns);
    B = columns.cast<float>();
  }

  /// Entries stored for the factor (see SparseSPDSolver::factorNonZeros()); -1 if unknown.
  virtual Eigen::Index factorNonZeros() const = 0;

  /// How the analysis splits for threads (see SparseSPDSolver::treeSplit()).
  virtual TreeSplitShares treeSplit() const { return {}; }

  /// Whether the next analyze() may set up a single-precision factor (see
  /// SparseSPDSolver::allowSinglePrecision); a backend that only factors in double ignores it.
  virtual void allowSinglePrecision(bool) {}

  /// True if the factor analyze() set up is in single precision.
  virtual bool singlePrecision() const { return false; }
};

/// A backend of this build.
struct SolverBackendEntry
{
  SparseSPDSolver::Backend backend;
  std::unique_ptr<SolverBackend> (*make)();
};

/// The backends of this build, in the order CMake lists them (SolverBackendTable.cxx,
/// generated).
extern const SolverBackendEntry SolverBackends[];
extern const int SolverBackendCount;

/// The pivot test of the backends that see their pivots (d_j of L D L^T, or L_jj^2): a
/// singular or indefinite matrix can factor "successfully" with a tiny pivot. A backstop, not
/// a singularity check (see TestSparseSPDSolver.cxx).
inline bool pivots_look_definite(double minPivot, double maxPivot)
{
  return minPivot > 1e-14 * maxPivot;
}
} // namespace mdcore
