// The one solver seam: sparse symmetric positive definite factorization + back-substitution.
#pragma once

#include "MeshTypes.h"

#include <memory>
#include <string>
#include <vector>

namespace mdcore
{
/// Factor P A P^T = L L^T once, then solve for many right-hand sides.
/// The default backend is built in: a fill-reducing ordering (AMD), a supernodal left-looking
/// Cholesky factorization with dense (Eigen) kernels, and a fused 3-column back-substitution
/// (x, y and z travel through the factor together in one pass, which is what makes an
/// interactive update cheap). Eigen's SimplicialLDLT is always available as a plain reference;
/// CHOLMOD (supernodal, through Eigen's wrapper) when the core was built with SuiteSparse; the
/// benchmark compares them. Each backend implements SolverBackend (SolverBackend.h) in a file
/// of its own.
/// How a factorization splits for threads (Parallel.h): the built-in backend runs independent
/// subtrees of its elimination tree as tasks, then the rest (the top: the subtrees' ancestors)
/// on one thread. Shares of the estimated factorization work (per supernode, columns times
/// rows squared) and of the stored factor entries (the work of a back-substitution).
struct TreeSplitShares
{
  int subtrees = 0;                   ///< 0: no split (small matrix, no threads, other backend)
  double topWork = 1.0;               ///< the top's share of the factorization work
  double largestSubtreeWork = 0.0;    ///< the largest subtree's share
  double topDiagonalWork = 0.0;       ///< the top's dense diagonal Cholesky blocks (serial)
  double topEntries = 1.0;            ///< the top's share of the factor's entries
  double largestSubtreeEntries = 0.0; ///< the largest subtree's share
};

class SparseSPDSolver
{
public:
  enum class Backend
  {
    Builtin,
    Cholmod,
    SimplicialLDLT, ///< Eigen's SimplicialLDLT, a plain reference (formerly an alias of Builtin)
    /// MUMPS over the ranks of an MPI run (DistributedSolver.h): usable only on rank 0 of a
    /// DistributedSession, so not in available_backends() (a solver of one process).
    Mumps
  };

  /// backend: defaults to default_backend().
  explicit SparseSPDSolver(Backend backend = default_backend());
  ~SparseSPDSolver();
  SparseSPDSolver(SparseSPDSolver&&) noexcept;
  SparseSPDSolver& operator=(SparseSPDSolver&&) noexcept;

  /// True if this build has the backend.
  static bool available(Backend backend);
  /// The backends this build has that run in one process, Builtin first.
  static std::vector<Backend> available_backends();
  /// The backend's enumerator name ("Builtin", "Cholmod", "SimplicialLDLT", "Mumps").
  static const char* backend_name(Backend backend);

  /// Process-wide backend of default-constructed solvers (both of MaterialDeformer's
  /// systems); lets the benchmark compare backends without changing any other interface.
  static Backend default_backend();
  /// Returns false (and changes nothing) if this build lacks the backend.
  static bool set_default_backend(Backend backend);

  /// A: n by n symmetric (the lower triangle is read). Returns false if A is not positive
  /// definite (numerically); error() then says so. Same as analyzePattern(A) followed by
  /// factorizeNumeric(A).
  bool factorize(const SparseMatrix& A);

  /// Symbolic analysis of A's pattern (lower triangle): fill-reducing ordering, elimination
  /// tree and supernodal structure, the part of factorize() that does not depend on the
  /// values. Discards any previous factorization.
  bool analyzePattern(const SparseMatrix& A);

  /// Numeric factorization of A with the last analyzePattern()'s result, for matrices that
  /// share one pattern (e.g. one Laplacian with several stiffness fields). Returns false, with
  /// error(), if A's pattern (its stored lower-triangle entries, explicit zeros included)
  /// differs from the analyzed one (compared by a 128-bit fingerprint, not a copy of the pattern) or A is not positive
  /// definite.
  bool factorizeNumeric(const SparseMatrix& A);

  /// How many analyzePattern() / successful factorizeNumeric() calls this solver has done
  /// (factorize() counts as one of each); makes the reuse observable.
  int analysisCount() const { return this->Analyses; }
  int numericFactorizationCount() const { return this->NumericFactorizations; }

  /// In place: B (n by 3, row-major) <- A^-1 B, the three columns in one pass (the built-in
  /// backend). B is left unchanged if there is no factorization.
  void solve3(Eigen::Ref<Points> B) const;

  /// In place: B (n by k) <- A^-1 B, any number of columns; unchanged without a factorization.
  void solve(Eigen::MatrixXd& B) const;

  /// Lets the backend factor in single precision, half the factor's memory, a system that is
  /// only solved through solveRefined(). Only Mumps does (a distributed rank's memory is what
  /// it is for); the others factor in double whatever this says. Set before analyzePattern().
  void allowSinglePrecision(bool allow);
  /// True if the factor is in single precision.
  bool singlePrecision() const;

  /// In place: B (n by k) <- A^-1 B to double precision's accuracy, A the factored matrix
  /// (lower triangle read). On a double factor: one step of iterative refinement (the solve,
  /// the residual's solve, their sum). On a single-precision one: steps until the residual is
  /// at double precision's level (a few when A's condition number is well below 1e7); if it
  /// does not get there, A is analysed and factored again in double and solved as a double
  /// factor is (counted in analysisCount() and numericFactorizationCount(); a failed
  /// single-precision factorizeNumeric() does the same). Returns false, with error(), only if
  /// that fails or nothing is factored.
  /// Concurrent calls are safe on a double factor.
  bool solveRefined(const SparseMatrix& A, Eigen::MatrixXd& B);

  /// Whether several threads may solve with this solver at once (false for Mumps: its calls are
  /// collective over the ranks, in one order, from one thread).
  bool concurrentSolves() const { return concurrent_solves(this->Kind); }
  static bool concurrent_solves(Backend backend) { return backend != Backend::Mumps; }

  Eigen::Index size() const { return this->Size; }
  /// Entries stored for the factor L (fill-in, including the explicit zeros of the
  /// supernodal blocks' lower trapezoids), for the benchmark; -1 if the backend does not say.
  Eigen::Index factorNonZeros() const;
  /// The built-in backend's split of the analyzed pattern (defaults for the other backends).
  TreeSplitShares treeSplit() const;
  const std::string& error() const { return this->Error; }
  Backend backend() const { return this->Kind; }

private:
  /// The analysis and factor again, in double (the single-precision factor's fallback).
  bool refactor_in_double(const SparseMatrix& A);

  struct Impl;
  std::unique_ptr<Impl> P;
  Backend Kind;
  Eigen::Index Size = 0;
  std::string Error;
  int Analyses = 0;
  int NumericFactorizations = 0;
};
} // namespace mdcore
