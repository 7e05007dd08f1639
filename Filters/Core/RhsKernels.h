// Kernels of the position system's right-hand side: the batched Rodrigues coefficients of the
// faces' rotations and the scatter of the rotated gradient rows to the faces' points, on raw
// arrays. Compiled once per instruction set (RhsKernels.inc, see KernelDispatch.h); the AVX2
// set evaluates sin and cos four at a time.
#pragma once

#include "KernelDispatch.h"

namespace mdcore
{
namespace kernels
{
/// The largest count of face_rhs.
constexpr int FaceChunk = 256;

struct RhsTable
{
  const char* name;
  /// For i < count, theta2 = |r|^2 of a rotation vector r: the coefficients of
  /// R = I + a [r]x + b [r]x^2 (those of rotation_from_vector() in Transforms.cxx, up to
  /// rounding).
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

/// The kernels of chosen_kernel_set().
const RhsTable& rhs_kernels();
/// The kernels of one set; nullptr if it is not available().
const RhsTable* rhs_kernels(KernelSet set);

namespace generic
{
extern const RhsTable rhs_table;
}
namespace avx2
{
extern const RhsTable rhs_table;
}
} // namespace kernels
} // namespace mdcore
