// Implementation of the kernels declared in SupernodalKernels.h, compiled once per instruction
// set (see SupernodalKernels.cxx and SupernodalKernelsAVX2.cxx): include it with
// MDCORE_KERNELS_NAMESPACE defined. Must not include any header that itself includes Eigen.
#include "SupernodalKernels.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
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
using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// Small blocks (most supernodes of a mesh's factor have a few columns) take plain loops; Eigen's
// blocked kernels pay for themselves from a few dozen columns on.
constexpr int SmallBlock = 16;

void gemm_nt(int m, int n, int k, const double* A, int lda, const double* B, int ldb, double* C)
{
  if (k <= 4 || static_cast<long long>(m) * n * k <= 4096)
  {
    // Column j of C: the sum over p of column p of A times B(j, p).
    for (int j = 0; j < n; ++j)
    {
      double* c = C + static_cast<std::ptrdiff_t>(j) * m;
      std::fill(c, c + m, 0.0);
      for (int p = 0; p < k; ++p)
      {
        const double b = B[j + static_cast<std::ptrdiff_t>(p) * ldb];
        const double* a = A + static_cast<std::ptrdiff_t>(p) * lda;
        for (int i = 0; i < m; ++i)
        {
          c[i] += a[i] * b;
        }
      }
    }
    return;
  }
  const ConstBlock a(A, m, k, Eigen::OuterStride<>(lda));
  const ConstBlock b(B, n, k, Eigen::OuterStride<>(ldb));
  Eigen::Map<Eigen::MatrixXd> c(C, m, n);
  c.noalias() = a * b.transpose();
}

bool cholesky(int s, double* L, int ld)
{
  if (s <= SmallBlock)
  {
    // Left-looking, by columns; a pivot <= 0 (or NaN) fails as Eigen's LLT does.
    for (int j = 0; j < s; ++j)
    {
      double* Lj = L + static_cast<std::ptrdiff_t>(j) * ld;
      for (int p = 0; p < j; ++p)
      {
        const double* Lp = L + static_cast<std::ptrdiff_t>(p) * ld;
        const double ljp = Lp[j];
        for (int i = j; i < s; ++i)
        {
          Lj[i] -= Lp[i] * ljp;
        }
      }
      if (!(Lj[j] > 0.0))
      {
        return false;
      }
      const double d = std::sqrt(Lj[j]);
      Lj[j] = d;
      const double inverse = 1.0 / d;
      for (int i = j + 1; i < s; ++i)
      {
        Lj[i] *= inverse;
      }
    }
    return true;
  }
  Block block(L, s, s, Eigen::OuterStride<>(ld));
  Eigen::Ref<Eigen::MatrixXd> ref(block);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(ref);
  return llt.info() == Eigen::Success;
}

void solve_right_transposed(int m, int s, const double* L, double* B, int ld)
{
  if (s <= SmallBlock)
  {
    // Column j of X = B L^-T: (B(:, j) - sum over p < j of X(:, p) L(j, p)) / L(j, j).
    for (int j = 0; j < s; ++j)
    {
      double* Bj = B + static_cast<std::ptrdiff_t>(j) * ld;
      for (int p = 0; p < j; ++p)
      {
        const double ljp = L[j + static_cast<std::ptrdiff_t>(p) * ld];
        const double* Bp = B + static_cast<std::ptrdiff_t>(p) * ld;
        for (int i = 0; i < m; ++i)
        {
          Bj[i] -= Bp[i] * ljp;
        }
      }
      const double inverse = 1.0 / L[j + static_cast<std::ptrdiff_t>(j) * ld];
      for (int i = 0; i < m; ++i)
      {
        Bj[i] *= inverse;
      }
    }
    return;
  }
  const ConstBlock l(L, s, s, Eigen::OuterStride<>(ld));
  Block b(B, m, s, Eigen::OuterStride<>(ld));
  l.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(b);
}

// One row of the 3-column solve (x, y, z, padding): one AVX or two SSE2 registers where
// available.
#if defined(__AVX__)
struct Row4
{
  __m256d v;
};
inline Row4 load_row(const double* p)
{
  return { _mm256_loadu_pd(p) };
}
inline void store_row(double* p, const Row4& r)
{
  _mm256_storeu_pd(p, r.v);
}
inline Row4 scaled(const Row4& r, double d)
{
  return { _mm256_mul_pd(r.v, _mm256_set1_pd(d)) };
}
/// acc - l v
inline Row4 minus_scaled(const Row4& acc, double l, const Row4& r)
{
#if defined(__FMA__)
  return { _mm256_fnmadd_pd(_mm256_set1_pd(l), r.v, acc.v) };
#else
  return { _mm256_sub_pd(acc.v, _mm256_mul_pd(_mm256_set1_pd(l), r.v)) };
#endif
}
inline Row4 sum(const Row4& a, const Row4& b)
{
  return { _mm256_add_pd(a.v, b.v) };
}
inline Row4 difference(const Row4& a, const Row4& b)
{
  return { _mm256_sub_pd(a.v, b.v) };
}
inline Row4 zero_row()
{
  return { _mm256_setzero_pd() };
}
#elif defined(__SSE2__)
struct Row4
{
  __m128d lo, hi;
};
inline Row4 load_row(const double* p)
{
  return { _mm_loadu_pd(p), _mm_loadu_pd(p + 2) };
}
inline void store_row(double* p, const Row4& v)
{
  _mm_storeu_pd(p, v.lo);
  _mm_storeu_pd(p + 2, v.hi);
}
inline Row4 scaled(const Row4& v, double d)
{
  const __m128d dd = _mm_set1_pd(d);
  return { _mm_mul_pd(v.lo, dd), _mm_mul_pd(v.hi, dd) };
}
/// acc - l v
inline Row4 minus_scaled(const Row4& acc, double l, const Row4& v)
{
  const __m128d ll = _mm_set1_pd(l);
  return { _mm_sub_pd(acc.lo, _mm_mul_pd(ll, v.lo)), _mm_sub_pd(acc.hi, _mm_mul_pd(ll, v.hi)) };
}
inline Row4 sum(const Row4& a, const Row4& b)
{
  return { _mm_add_pd(a.lo, b.lo), _mm_add_pd(a.hi, b.hi) };
}
inline Row4 difference(const Row4& a, const Row4& b)
{
  return { _mm_sub_pd(a.lo, b.lo), _mm_sub_pd(a.hi, b.hi) };
}
inline Row4 zero_row()
{
  return { _mm_setzero_pd(), _mm_setzero_pd() };
}
#else
struct Row4
{
  double v[4];
};
inline Row4 load_row(const double* p)
{
  return { { p[0], p[1], p[2], p[3] } };
}
inline void store_row(double* p, const Row4& r)
{
  std::copy(r.v, r.v + 4, p);
}
inline Row4 scaled(const Row4& r, double d)
{
  return { { r.v[0] * d, r.v[1] * d, r.v[2] * d, r.v[3] * d } };
}
inline Row4 minus_scaled(const Row4& acc, double l, const Row4& r)
{
  return { { acc.v[0] - l * r.v[0], acc.v[1] - l * r.v[1], acc.v[2] - l * r.v[2], acc.v[3] - l * r.v[3] } };
}
inline Row4 sum(const Row4& a, const Row4& b)
{
  return { { a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3] } };
}
inline Row4 difference(const Row4& a, const Row4& b)
{
  return { { a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3] } };
}
inline Row4 zero_row()
{
  return { { 0.0, 0.0, 0.0, 0.0 } };
}
#endif

/// Y[k] -= L[k] x for k in [begin, end), Y rows contiguous.
inline void axpy_rows(double* Y, const double* L, int begin, int end, const Row4& x)
{
  for (int k = begin; k < end; ++k)
  {
    store_row(Y + 4 * k, minus_scaled(load_row(Y + 4 * k), L[k], x));
  }
}

/// sum over k in [begin, end) of L[k] Y[k], two independent chains.
inline Row4 dot_rows(const double* Y, const double* L, int begin, int end)
{
  Row4 a = zero_row(), b = zero_row();
  int k = begin;
  for (; k + 1 < end; k += 2)
  {
    a = minus_scaled(a, -L[k], load_row(Y + 4 * k));
    b = minus_scaled(b, -L[k + 1], load_row(Y + 4 * (k + 1)));
  }
  if (k < end)
  {
    a = minus_scaled(a, -L[k], load_row(Y + 4 * k));
  }
  return sum(a, b);
}

void forward3(const FactorView& F, int first, int last, double* y, double* Y)
{
  const double* invDiag = F.inverseDiagonal;
  // Forward: L z = b, one supernode at a time on a gathered copy of its rows.
  for (int J = first; J < last; ++J)
  {
    const int f = F.super[J], s = F.super[J + 1] - f;
    const int* rowsJ = F.rows + F.rowStart[J];
    const int r = F.rowStart[J + 1] - F.rowStart[J];
    const double* LJ = F.value + F.valueStart[J];
    if (s == 1)
    {
      // A single column: no gather (the common case at the bottom of the tree).
      double* yf = y + 4 * static_cast<std::ptrdiff_t>(f);
      const Row4 x = scaled(load_row(yf), invDiag[f]);
      store_row(yf, x);
      for (int k = 1; k < r; ++k)
      {
        double* yk = y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k]);
        store_row(yk, minus_scaled(load_row(yk), LJ[k], x));
      }
      continue;
    }
    std::copy(y + 4 * static_cast<std::ptrdiff_t>(f), y + 4 * static_cast<std::ptrdiff_t>(f + s), Y);
    for (int k = s; k < r; ++k)
    {
      store_row(Y + 4 * k, load_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k])));
    }
    for (int c = 0; c < s; ++c)
    {
      const Row4 x = scaled(load_row(Y + 4 * c), invDiag[f + c]);
      store_row(Y + 4 * c, x);
      axpy_rows(Y, LJ + static_cast<std::ptrdiff_t>(c) * r, c + 1, r, x);
    }
    std::copy(Y, Y + 4 * s, y + 4 * static_cast<std::ptrdiff_t>(f));
    for (int k = s; k < r; ++k)
    {
      store_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k]), load_row(Y + 4 * k));
    }
  }
}

void backward3(const FactorView& F, int first, int last, double* y, double* Y)
{
  const double* invDiag = F.inverseDiagonal;
  // Backward: L^T x = z.
  for (int J = last - 1; J >= first; --J)
  {
    const int f = F.super[J], s = F.super[J + 1] - f;
    const int* rowsJ = F.rows + F.rowStart[J];
    const int r = F.rowStart[J + 1] - F.rowStart[J];
    const double* LJ = F.value + F.valueStart[J];
    if (s == 1)
    {
      double* yf = y + 4 * static_cast<std::ptrdiff_t>(f);
      Row4 a = zero_row(), b = zero_row();
      int k = 1;
      for (; k + 1 < r; k += 2)
      {
        a = minus_scaled(a, -LJ[k], load_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k])));
        b = minus_scaled(b, -LJ[k + 1], load_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k + 1])));
      }
      if (k < r)
      {
        a = minus_scaled(a, -LJ[k], load_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k])));
      }
      const Row4 t = sum(a, b);
      const Row4 yv = load_row(yf);
      const Row4 diff = difference(yv, t);
      store_row(yf, scaled(diff, invDiag[f]));
      continue;
    }
    std::copy(y + 4 * static_cast<std::ptrdiff_t>(f), y + 4 * static_cast<std::ptrdiff_t>(f + s), Y);
    for (int k = s; k < r; ++k)
    {
      store_row(Y + 4 * k, load_row(y + 4 * static_cast<std::ptrdiff_t>(rowsJ[k])));
    }
    for (int c = s - 1; c >= 0; --c)
    {
      const Row4 t = dot_rows(Y, LJ + static_cast<std::ptrdiff_t>(c) * r, c + 1, r);
      const Row4 yv = load_row(Y + 4 * c);
      const Row4 diff = difference(yv, t);
      store_row(Y + 4 * c, scaled(diff, invDiag[f + c]));
    }
    std::copy(Y, Y + 4 * s, y + 4 * static_cast<std::ptrdiff_t>(f));
  }
}

void solve3(const FactorView& F, double* y, double* Y)
{
  forward3(F, 0, F.numSupernodes, y, Y);
  backward3(F, 0, F.numSupernodes, y, Y);
}
} // namespace

const FactorTable
  factor_table = { MDCORE_KERNELS_NAME, gemm_nt, cholesky, solve_right_transposed, solve3, forward3, backward3 };
} // namespace MDCORE_KERNELS_NAMESPACE
} // namespace kernels
} // namespace mdcore
