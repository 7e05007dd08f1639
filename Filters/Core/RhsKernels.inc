// Implementation of the kernels declared in RhsKernels.h, compiled once per instruction set (see
// RhsKernels.cxx and RhsKernelsAVX2.cxx): include it with MDCORE_KERNELS_NAMESPACE defined.
#include "RhsKernels.h"

#include <cmath>
#include <cstddef>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace mdcore
{
namespace kernels
{
namespace MDCORE_KERNELS_NAMESPACE
{
namespace
{
/// One coefficient pair the plain way (also the tail and the fallback of the AVX version).
inline void rotation_coefficients_scalar(double theta2, double& a, double& b)
{
  if (theta2 < 1e-12)
  {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  }
  else
  {
    const double theta = std::sqrt(theta2), inverse = 1.0 / theta2;
    a = std::sin(theta) * theta * inverse;
    b = (1.0 - std::cos(theta)) * inverse;
  }
}

#if defined(__AVX2__)
/// sin and cos of four angles 0 <= theta < 1e5: reduction by pi/2 (Cody-Waite, 33 + 53 bits
/// of pi/2) and the polynomial kernels of fdlibm / FreeBSD's k_sin.c and k_cos.c (< 1 ulp on
/// [-pi/4, pi/4]).
inline void sincos4(__m256d theta, __m256d& sine, __m256d& cosine)
{
  const __m256d magic = _mm256_set1_pd(6755399441055744.0); // 1.5 2^52: rounds to an integer
  const __m256d fn =
    _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(theta, _mm256_set1_pd(6.36619772367581382433e-01)), magic), magic);
  const __m256i quadrant = _mm256_castpd_si256(_mm256_add_pd(fn, magic)); // low bits: n
  const __m256d r = _mm256_sub_pd(theta, _mm256_mul_pd(fn, _mm256_set1_pd(1.57079632673412561417e+00)));
  const __m256d w = _mm256_mul_pd(fn, _mm256_set1_pd(6.07710050650619224932e-11));
  const __m256d x = _mm256_sub_pd(r, w);
  const __m256d y = _mm256_sub_pd(_mm256_sub_pd(r, x), w); // x + y: the reduced angle
  const __m256d z = _mm256_mul_pd(x, x), zz = _mm256_mul_pd(z, z), half = _mm256_set1_pd(0.5);
  const auto poly = [](__m256d t, double c0, double c1, double c2)
  {
    return _mm256_add_pd(
      _mm256_set1_pd(c0), _mm256_mul_pd(t, _mm256_add_pd(_mm256_set1_pd(c1), _mm256_mul_pd(t, _mm256_set1_pd(c2)))));
  };
  // k_sin: r = S2 + z (S3 + z S4) + z w (S5 + z S6); sin = x - ((z (y/2 - v r) - y) - v S1)
  const __m256d sr =
    _mm256_add_pd(poly(z, 8.33333333332248946124e-03, -1.98412698298579493134e-04, 2.75573137070700676789e-06),
      _mm256_mul_pd(_mm256_mul_pd(z, zz), poly(z, -2.50507602534068634195e-08, 1.58969099521155010221e-10, 0.0)));
  const __m256d v = _mm256_mul_pd(z, x);
  const __m256d s = _mm256_sub_pd(x,
    _mm256_sub_pd(_mm256_sub_pd(_mm256_mul_pd(z, _mm256_sub_pd(_mm256_mul_pd(half, y), _mm256_mul_pd(v, sr))), y),
      _mm256_mul_pd(v, _mm256_set1_pd(-1.66666666666666324348e-01))));
  // k_cos: r = z (C1 + z (C2 + z C3)) + w^2 (C4 + z (C5 + z C6)); cos = w + (((1 - w) - hz) + (z r - x y))
  const __m256d cr = _mm256_add_pd(
    _mm256_mul_pd(z, poly(z, 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05)),
    _mm256_mul_pd(_mm256_mul_pd(zz, zz),
      poly(z, -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11)));
  const __m256d hz = _mm256_mul_pd(half, z), one = _mm256_set1_pd(1.0);
  const __m256d wc = _mm256_sub_pd(one, hz);
  const __m256d c = _mm256_add_pd(wc,
    _mm256_add_pd(_mm256_sub_pd(_mm256_sub_pd(one, wc), hz), _mm256_sub_pd(_mm256_mul_pd(z, cr), _mm256_mul_pd(x, y))));
  // Quadrant n: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for n mod 4 = 0, 1, 2, 3.
  const __m256i one64 = _mm256_set1_epi64x(1), two64 = _mm256_set1_epi64x(2);
  const __m256d swap = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(quadrant, one64), one64));
  const __m256d s1 = _mm256_blendv_pd(s, c, swap), c1 = _mm256_blendv_pd(c, s, swap);
  const __m256i signBit = _mm256_set1_epi64x(static_cast<long long>(0x8000000000000000ULL));
  const __m256i sineNegative = _mm256_cmpeq_epi64(_mm256_and_si256(quadrant, two64), two64);
  const __m256i cosineNegative = _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_add_epi64(quadrant, one64), two64), two64);
  sine = _mm256_xor_pd(s1, _mm256_castsi256_pd(_mm256_and_si256(sineNegative, signBit)));
  cosine = _mm256_xor_pd(c1, _mm256_castsi256_pd(_mm256_and_si256(cosineNegative, signBit)));
}
#endif

void rotation_coefficients(const double* theta2, double* a, double* b, int count)
{
  int i = 0;
#if defined(__AVX2__)
  for (; i + 4 <= count; i += 4)
  {
    const __m256d t2 = _mm256_loadu_pd(theta2 + i);
    const __m256d theta = _mm256_sqrt_pd(t2);
    // Outside [0, 1e5) (or NaN): the plain way.
    if (_mm256_movemask_pd(_mm256_cmp_pd(theta, _mm256_set1_pd(1e5), _CMP_LT_OQ)) != 0xF)
    {
      for (int j = i; j < i + 4; ++j)
      {
        rotation_coefficients_scalar(theta2[j], a[j], b[j]);
      }
      continue;
    }
    __m256d sine, cosine;
    sincos4(theta, sine, cosine);
    const __m256d inverse = _mm256_div_pd(_mm256_set1_pd(1.0), t2);
    __m256d av = _mm256_mul_pd(_mm256_mul_pd(sine, theta), inverse);
    __m256d bv = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(1.0), cosine), inverse);
    // Near zero: the series (exactly as rotation_coefficients()).
    const __m256d small = _mm256_cmp_pd(t2, _mm256_set1_pd(1e-12), _CMP_LT_OQ);
    av = _mm256_blendv_pd(av, _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_div_pd(t2, _mm256_set1_pd(6.0))), small);
    bv = _mm256_blendv_pd(bv, _mm256_sub_pd(_mm256_set1_pd(0.5), _mm256_div_pd(t2, _mm256_set1_pd(24.0))), small);
    _mm256_storeu_pd(a + i, av);
    _mm256_storeu_pd(b + i, bv);
  }
#endif
  for (; i < count; ++i)
  {
    rotation_coefficients_scalar(theta2[i], a[i], b[i]);
  }
}

void face_rhs(int count,
  const double* rx,
  const double* ry,
  const double* rz,
  const double* logScale,
  const double* const* gradient,
  const int* unknowns,
  double* rhs)
{
  // Structure of arrays, so that the arithmetic vectorizes; the scatter is last.
  alignas(32) double theta2[FaceChunk] = {}, ca[FaceChunk], cb[FaceChunk], s[FaceChunk];
  alignas(32) double t[6][FaceChunk]; // T g1 (x, y, z), T g2 (x, y, z)
  for (int i = 0; i < count; ++i)
  {
    theta2[i] = rx[i] * rx[i] + ry[i] * ry[i] + rz[i] * rz[i];
  }
  rotation_coefficients(theta2, ca, cb, count);
  for (int i = 0; i < count; ++i)
  {
    s[i] = logScale[i] == 0.0 ? 1.0 : std::exp(logScale[i]);
  }
  for (int row = 0; row < 2; ++row)
  {
    double* tx = t[3 * row];
    double* ty = t[3 * row + 1];
    double* tz = t[3 * row + 2];
    const double* GX = gradient[3 * row];
    const double* GY = gradient[3 * row + 1];
    const double* GZ = gradient[3 * row + 2];
    for (int i = 0; i < count; ++i)
    {
      const double gx = GX[i], gy = GY[i], gz = GZ[i];
      const double x = rx[i], y = ry[i], z = rz[i];
      const double cx = y * gz - z * gy, cy = z * gx - x * gz, cz = x * gy - y * gx; // r x g
      const double dx = y * cz - z * cy, dy = z * cx - x * cz, dz = x * cy - y * cx; // r x (r x g)
      tx[i] = s[i] * (gx + ca[i] * cx + cb[i] * dx);
      ty[i] = s[i] * (gy + ca[i] * cy + cb[i] * dy);
      tz[i] = s[i] * (gz + ca[i] * cz + cb[i] * dz);
    }
  }
  for (int i = 0; i < count; ++i)
  {
    const int* u = unknowns + 3 * i;
    if (u[0] >= 0)
    {
      double* r0 = rhs + 3 * static_cast<std::ptrdiff_t>(u[0]);
      r0[0] -= t[0][i] + t[3][i];
      r0[1] -= t[1][i] + t[4][i];
      r0[2] -= t[2][i] + t[5][i];
    }
    if (u[1] >= 0)
    {
      double* r1 = rhs + 3 * static_cast<std::ptrdiff_t>(u[1]);
      r1[0] += t[0][i];
      r1[1] += t[1][i];
      r1[2] += t[2][i];
    }
    if (u[2] >= 0)
    {
      double* r2 = rhs + 3 * static_cast<std::ptrdiff_t>(u[2]);
      r2[0] += t[3][i];
      r2[1] += t[4][i];
      r2[2] += t[5][i];
    }
  }
}

} // namespace

const RhsTable rhs_table = { MDCORE_KERNELS_NAME, rotation_coefficients, face_rhs };
} // namespace MDCORE_KERNELS_NAMESPACE
} // namespace kernels
} // namespace mdcore
