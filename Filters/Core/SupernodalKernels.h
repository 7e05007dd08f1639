// Dense kernels of the built-in supernodal Cholesky factorization and of its fused 3-column
// back-substitution, on raw column-major arrays; and the batched Rodrigues coefficients of an
// interactive update.
//
// The same source (SupernodalKernels.inc) is compiled twice: for the baseline instruction set,
// and, on x86-64 compilers that can, once more with AVX2 + FMA (SupernodalKernelsAVX2.cxx);
// kernels() picks the AVX2 set at run time when the processor has it. The AVX2 copy renames
// Eigen's namespace so that no template instantiated with AVX2 can be merged with (and then
// run in place of) a baseline one.
#pragma once

#include <cstddef>

namespace mdcore
{
namespace kernels
{
/// The factor layout the solve walks (see SupernodalFactor in SparseSPDSolver.cxx).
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

struct Table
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
  /// For i < count, theta2 = |r|^2 of a rotation vector r: the coefficients of
  /// R = I + a [r]x + b [r]x^2 (those of rotation_from_vector() in Transforms.cxx, up to
  /// rounding; the AVX2 set evaluates sin and cos four at a time).
  void (*rotation_coefficients)(const double* theta2, double* a, double* b, int count);
  /// The position system's right-hand side, count <= FaceChunk faces: face i has rotation
  /// vector (rx[i], ry[i], rz[i]), log scale logScale[i], psi-scaled rows g1, g2 of E+ in
  /// gradient[0..5][i] (g1x, g1y, g1z, g2x, g2y, g2z), unknowns[3i..3i+2] of its points (-1:
  /// fixed). With T g = s (g + a r x g + b r x (r x g)), adds -(T g1 + T g2), T g1, T g2 to the
  /// rows (3 doubles each) of rhs of the three points.
  void (*face_rhs)(int count,
    const double* rx,
    const double* ry,
    const double* rz,
    const double* logScale,
    const double* const* gradient,
    const int* unknowns,
    double* rhs);
};

/// The largest count of face_rhs.
constexpr int FaceChunk = 256;

/// The kernels for this processor (AVX2 + FMA when available, else the baseline ones).
const Table& kernels();

namespace generic
{
extern const Table table;
}
namespace avx2
{
extern const Table table;
}
} // namespace kernels
} // namespace mdcore
