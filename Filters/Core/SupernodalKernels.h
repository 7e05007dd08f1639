// Dense kernels of the built-in supernodal Cholesky factorization and of its fused 3-column
// back-substitution, on raw column-major arrays.
//
// The same source (SupernodalKernels.inc) is compiled twice: for the baseline instruction set,
// and, on x86-64 compilers that can, once more with AVX2 + FMA (SupernodalKernelsAVX2.cxx);
// factor_kernels() picks the AVX2 set at run time when the processor has it (KernelDispatch.h).
// The AVX2 copy renames Eigen's namespace so that no template instantiated with AVX2 can be
// merged with (and then run in place of) a baseline one.
#pragma once

#include "KernelDispatch.h"

#include <cstddef>

namespace mdcore
{
namespace kernels
{
/// The factor layout the solve walks (see SupernodalFactor in SolverBackendBuiltin.cxx).
struct FactorView
{
  int numSupernodes;
  const int* super;                 ///< #supernodes + 1 first columns
  const int* rowStart;              ///< #supernodes + 1 offsets into rows
  const int* rows;                  ///< row indices, a supernode's own columns first
  const std::ptrdiff_t* valueStart; ///< #supernodes + 1 offsets into value
  const double* value;              ///< column-major #rows by #columns blocks
  const double* inverseDiagonal;    ///< 1 / L_jj
};

struct FactorTable
{
  const char* name;
  /// C (m by n, column-major, leading dimension m) = A B^T, A: m by k (leading dimension
  /// lda), B: n by k (leading dimension ldb).
  void (*gemm_nt)(int m, int n, int k, const double* A, int lda, const double* B, int ldb, double* C);
  /// In place lower Cholesky factor of the s by s block L (leading dimension ld); false if
  /// the block is not positive definite.
  bool (*cholesky)(int s, double* L, int ld);
  /// B (m by s, leading dimension ld) <- B L^-T, L the s by s lower block at L (same ld).
  void (*solve_right_transposed)(int m, int s, const double* L, double* B, int ld);
  /// y (#columns by 4, row-major, in pivot order) <- (L L^T)^-1 y; Y: scratch of 4 maxRows.
  void (*solve3)(const FactorView& F, double* y, double* Y);
  /// The two halves of solve3 on the supernodes [first, last): forward (L z = y, in increasing
  /// order; it reads and writes y at the supernodes' rows) and backward (L^T x = z, in
  /// decreasing order; it writes y at the supernodes' columns only). solve3 is forward then
  /// backward on all supernodes.
  void (*forward3)(const FactorView& F, int first, int last, double* y, double* Y);
  void (*backward3)(const FactorView& F, int first, int last, double* y, double* Y);
};

/// The kernels of chosen_kernel_set().
const FactorTable& factor_kernels();
/// The kernels of one set; nullptr if it is not available().
const FactorTable* factor_kernels(KernelSet set);

namespace generic
{
extern const FactorTable factor_table;
}
namespace avx2
{
extern const FactorTable factor_table;
}

} // namespace kernels
} // namespace mdcore
