// The baseline and the AVX2 + FMA kernels (KernelDispatch.h) on the same inputs, both variants
// called directly: the factorization kernels (SupernodalKernels.h) and the right-hand-side
// kernels (RhsKernels.h). Skipped, with ctest's skip return code, where this build or this
// processor has no AVX2 + FMA.
//
// The two variants differ in rounding only (FMA contraction, vector widths, Eigen's AVX blocking
// and summation order), so each test bounds the difference by the standard rounding-error
// bound of the computation, with u the unit round-off and gamma(k) = k u / (1 - k u) (Higham,
// Accuracy and Stability of Numerical Algorithms, 2nd ed.): if each variant is within the bound
// of the exact result, they are within twice the bound of each other. A wrong kernel (an index
// or a sign) differs by O(1) and fails every one of them.
#include "RhsKernels.h"
#include "SupernodalKernels.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace mdcore::kernels;

namespace
{
constexpr double u = std::numeric_limits<double>::epsilon() / 2;

double gamma(int k)
{
  return k * u / (1.0 - k * u);
}

/// A column-major matrix with leading dimension ld >= rows, uniform in [-1, 1]; the padding
/// rows hold values too, so that a kernel reading or writing them shows.
struct Strided
{
  int rows, cols, ld;
  std::vector<double> data;
  Strided(std::mt19937& rng, int rows_, int cols_, int ld_)
    : rows(rows_)
    , cols(cols_)
    , ld(ld_)
    , data(static_cast<size_t>(ld_) * cols_)
  {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (double& x : this->data)
    {
      x = uniform(rng);
    }
  }
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> matrix()
  {
    return { this->data.data(), this->rows, this->cols, Eigen::OuterStride<>(this->ld) };
  }
};

/// A well-conditioned s by s SPD matrix M M^T + s I, M uniform in [-1, 1].
Eigen::MatrixXd spd(std::mt19937& rng, int s)
{
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(s, s, [&]() { return uniform(rng); });
  return M * M.transpose() + s * Eigen::MatrixXd::Identity(s, s);
}

class FactorKernels : public testing::Test
{
protected:
  void SetUp() override
  {
    this->base = factor_kernels(KernelSet::Baseline);
    this->avx2 = factor_kernels(KernelSet::Avx2);
    ASSERT_NE(this->base, nullptr);
    if (!this->avx2)
    {
      GTEST_SKIP() << "no AVX2 + FMA kernels (this build or this processor)";
    }
  }
  const FactorTable* base = nullptr;
  const FactorTable* avx2 = nullptr;
};

class RhsKernels : public testing::Test
{
protected:
  void SetUp() override
  {
    this->base = rhs_kernels(KernelSet::Baseline);
    this->avx2 = rhs_kernels(KernelSet::Avx2);
    ASSERT_NE(this->base, nullptr);
    if (!this->avx2)
    {
      GTEST_SKIP() << "no AVX2 + FMA kernels (this build or this processor)";
    }
  }
  const RhsTable* base = nullptr;
  const RhsTable* avx2 = nullptr;
};
} // namespace

// C = A B^T, both the plain loops (k <= 4 or m n k <= 4096) and Eigen's product. Bound: each
// entry is a k-term dot product, |fl(C) - C| <= gamma(k) (|A| |B|^T) entrywise, for any
// summation order and with or without FMA.
TEST_F(FactorKernels, GemmNtAgrees)
{
  std::mt19937 rng(41);
  for (const auto& [m, n, k] : { std::tuple<int, int, int>{ 1, 1, 1 },
         { 5, 3, 2 },
         { 9, 7, 4 },
         { 16, 16, 16 },
         { 30, 20, 16 },
         { 100, 40, 33 },
         { 61, 17, 5 } })
  {
    SCOPED_TRACE(testing::Message() << m << " x " << n << " x " << k);
    Strided A(rng, m, k, m + 3), B(rng, n, k, n + 2);
    std::vector<double> Cb(static_cast<size_t>(m) * n), Ca(Cb.size());
    this->base->gemm_nt(m, n, k, A.data.data(), A.ld, B.data.data(), B.ld, Cb.data());
    this->avx2->gemm_nt(m, n, k, A.data.data(), A.ld, B.data.data(), B.ld, Ca.data());
    const Eigen::MatrixXd magnitude = A.matrix().cwiseAbs() * B.matrix().cwiseAbs().transpose();
    const Eigen::Map<const Eigen::MatrixXd> base(Cb.data(), m, n), avx2(Ca.data(), m, n);
    EXPECT_TRUE(((base - avx2).cwiseAbs().array() <= 2 * gamma(k) * magnitude.array()).all());
    EXPECT_LE((base - A.matrix() * B.matrix().transpose()).norm(), 2 * gamma(k) * magnitude.norm());
  }
}

// In-place Cholesky of an s by s block, plain loops (s <= 16) and Eigen's LLT. Bound: the
// computed L satisfies L L^T = A + E, |E| <= gamma(s + 1) |L| |L^T|, so ||E||_F <= gamma(s + 1)
// s ||A||_2; to first order ||dL||_F <= kappa_2(A) ||E||_F / ||L||_2 (Sun's perturbation bound,
// constant 1/sqrt(2) dropped).
TEST_F(FactorKernels, CholeskyAgrees)
{
  std::mt19937 rng(42);
  for (const int s : { 1, 2, 3, 16, 17, 40 })
  {
    SCOPED_TRACE(s);
    const Eigen::MatrixXd A = spd(rng, s);
    const int ld = s + 5;
    Strided Lb(rng, s, s, ld);
    Lb.matrix() = A;
    Strided La = Lb;
    ASSERT_TRUE(this->base->cholesky(s, Lb.data.data(), ld));
    ASSERT_TRUE(this->avx2->cholesky(s, La.data.data(), ld));
    const Eigen::MatrixXd base = Lb.matrix().triangularView<Eigen::Lower>();
    const Eigen::MatrixXd avx2 = La.matrix().triangularView<Eigen::Lower>();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(A);
    const double kappa = eigen.eigenvalues().maxCoeff() / eigen.eigenvalues().minCoeff();
    const double normL = std::sqrt(eigen.eigenvalues().maxCoeff());
    EXPECT_LE((base - avx2).norm(), 2 * kappa * gamma(s + 1) * s * normL);
    EXPECT_LE((avx2 * avx2.transpose() - A).norm(), gamma(s + 1) * s * A.norm());
    // The padding below the block is not touched.
    for (int c = 0; c < s; ++c)
    {
      for (int i = s; i < ld; ++i)
      {
        EXPECT_EQ(La.data[static_cast<size_t>(c) * ld + i], Lb.data[static_cast<size_t>(c) * ld + i]);
      }
    }
  }
  // Not positive definite: both refuse.
  Eigen::MatrixXd bad = -Eigen::MatrixXd::Identity(20, 20);
  Eigen::MatrixXd bad2 = bad;
  EXPECT_FALSE(this->base->cholesky(20, bad.data(), 20));
  EXPECT_FALSE(this->avx2->cholesky(20, bad2.data(), 20));
}

// B <- B L^-T (m by s), plain loops (s <= 16) and Eigen's triangular solve. Row x of the result
// solves L x^T = b^T; the computed one solves (L + dL) x^T = b^T with |dL| <= gamma(s) |L|, so
// to first order |x_computed - x| <= gamma(s) cond(L) |x| (Skeel's cond(L) = || |L^-1| |L| ||).
TEST_F(FactorKernels, SolveRightTransposedAgrees)
{
  std::mt19937 rng(43);
  for (const auto& [m, s] : { std::pair<int, int>{ 1, 1 }, { 7, 3 }, { 40, 16 }, { 33, 17 }, { 120, 40 } })
  {
    SCOPED_TRACE(testing::Message() << m << " x " << s);
    const Eigen::MatrixXd L = spd(rng, s).llt().matrixL();
    const int ld = m + s + 2;
    // As in the factorization: L on top, B below it, one leading dimension.
    Strided Mb(rng, s + m, s, ld);
    Mb.matrix().topRows(s) = L;
    Strided Ma = Mb;
    const Eigen::MatrixXd B = Mb.matrix().bottomRows(m);
    this->base->solve_right_transposed(m, s, Mb.data.data(), Mb.data.data() + s, ld);
    this->avx2->solve_right_transposed(m, s, Ma.data.data(), Ma.data.data() + s, ld);
    const Eigen::MatrixXd base = Mb.matrix().bottomRows(m), avx2 = Ma.matrix().bottomRows(m);
    const Eigen::MatrixXd inverse = L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(s, s));
    const double cond = (inverse.cwiseAbs() * L.cwiseAbs()).rowwise().sum().maxCoeff();
    for (int i = 0; i < m; ++i)
    {
      const double bound = 2 * gamma(s) * cond * base.row(i).cwiseAbs().maxCoeff();
      EXPECT_LE((base.row(i) - avx2.row(i)).cwiseAbs().maxCoeff(), bound) << "row " << i;
    }
    EXPECT_LE((avx2 * L.transpose() - B).norm(), 2 * gamma(s) * cond * B.norm() * s);
  }
}

// The fused 3-column back-substitution on a supernodal factor: the dense Cholesky factor of an
// n by n SPD matrix cut into supernodes of varied widths (single columns take their own path),
// each holding all rows from its first column down. Bound: the forward and backward solve
// together are backward stable, (L + dL1)(L + dL2)^T x = b with |dLi| <= gamma(n) |L|, so to
// first order |dx| <= 2 gamma(n) || |A^-1| |L| |L^T| || |x| in the infinity norm.
TEST_F(FactorKernels, Solve3Agrees)
{
  std::mt19937 rng(44);
  const int n = 60;
  const Eigen::MatrixXd A = spd(rng, n);
  const Eigen::MatrixXd L = A.llt().matrixL();
  std::vector<int> super{ 0 }, rowStart{ 0 }, rows;
  std::vector<std::ptrdiff_t> valueStart{ 0 };
  std::vector<double> value, inverseDiagonal(static_cast<size_t>(n));
  const int widths[] = { 1, 3, 1, 1, 5, 2, 8, 1, 4, 17 };
  for (int J = 0; super.back() < n; ++J)
  {
    const int f = super.back(), l = std::min(n, f + widths[J % 10]);
    for (int i = f; i < n; ++i)
    {
      rows.push_back(i);
    }
    for (int c = f; c < l; ++c)
    {
      for (int i = f; i < n; ++i)
      {
        value.push_back(L(i, c));
      }
      inverseDiagonal[c] = 1.0 / L(c, c);
    }
    super.push_back(l);
    rowStart.push_back(static_cast<int>(rows.size()));
    valueStart.push_back(static_cast<std::ptrdiff_t>(value.size()));
  }
  const FactorView view{ static_cast<int>(super.size()) - 1,
    super.data(),
    rowStart.data(),
    rows.data(),
    valueStart.data(),
    value.data(),
    inverseDiagonal.data() };
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> yb(4 * static_cast<size_t>(n)), scratch(4 * static_cast<size_t>(n));
  for (size_t i = 0; i < yb.size(); ++i)
  {
    yb[i] = i % 4 == 3 ? 0.0 : uniform(rng);
  }
  std::vector<double> ya = yb;
  const Eigen::MatrixXd B = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>(yb.data(), n, 4);
  this->base->solve3(view, yb.data(), scratch.data());
  this->avx2->solve3(view, ya.data(), scratch.data());
  using Rows = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>;
  const Eigen::MatrixXd base = Rows(yb.data(), n, 4).leftCols(3), avx2 = Rows(ya.data(), n, 4).leftCols(3);
  const double cond = (A.inverse().cwiseAbs() * L.cwiseAbs() * L.transpose().cwiseAbs()).rowwise().sum().maxCoeff();
  for (int c = 0; c < 3; ++c)
  {
    const double bound = 2 * 2 * gamma(n) * cond * base.col(c).cwiseAbs().maxCoeff();
    EXPECT_LE((base.col(c) - avx2.col(c)).cwiseAbs().maxCoeff(), bound) << "column " << c;
  }
  EXPECT_LE((A * avx2 - B.leftCols(3)).norm() / B.norm(), 2 * gamma(n) * cond * n);
}

// R = I + a [r]x + b [r]x^2 for theta2 = |r|^2 across the range: the series below 1e-12, the
// four-at-a-time sin and cos up to theta = 1e5, the plain path beyond and for NaN, and a tail
// of count % 4. What the right-hand side uses is R g, which a and b change by
// (|da| theta + |db| theta^2) |g|. Bound: theta a = sin(theta) and theta^2 b = 1 - cos(theta);
// in either variant sin and cos are within 1 ulp (<= 2u, the values being at most 1) of exact
// (glibc's; fdlibm's kernels after a Cody-Waite reduction exact to far below an ulp for
// theta < 1e5), and forming a and b rounds 3 times, on values up to 1 and 2: per variant
// 2u + 3u for a theta, 2u + 6u for b theta^2, so 13u; twice that between the variants (measured:
// 4.5u at most over 10^5 random angles).
TEST_F(RhsKernels, RotationCoefficientsAgree)
{
  std::mt19937 rng(45);
  std::vector<double> theta2{ 0.0,
    1e-300,
    1e-14,
    0.99e-12,
    1e-12,
    1.01e-12,
    1e-10,
    1e-8,
    1e-6,
    1e-4,
    0.25,
    1.0,
    2.4674011002723395,
    9.8696044010893586,
    1e4,
    1e8,
    0.99e10,
    1e10,
    1.01e10,
    1e20,
    std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::quiet_NaN() };
  std::uniform_real_distribution<double> angle(0.0, 40.0);
  for (int i = 0; i < 203; ++i)
  {
    const double theta = angle(rng);
    theta2.push_back(theta * theta);
  }
  const int count = static_cast<int>(theta2.size());
  ASSERT_NE(count % 4, 0);
  std::vector<double> ab(count), bb(count), aa(count), ba(count);
  this->base->rotation_coefficients(theta2.data(), ab.data(), bb.data(), count);
  this->avx2->rotation_coefficients(theta2.data(), aa.data(), ba.data(), count);
  const double bound = 2 * 13 * u;
  for (int i = 0; i < count; ++i)
  {
    SCOPED_TRACE(testing::Message() << "theta2 = " << theta2[i]);
    if (!std::isfinite(theta2[i]))
    {
      EXPECT_EQ(std::isnan(ab[i]), std::isnan(aa[i]));
      EXPECT_EQ(std::isnan(bb[i]), std::isnan(ba[i]));
      continue;
    }
    const double theta = std::sqrt(theta2[i]);
    EXPECT_LE(std::abs(ab[i] - aa[i]) * theta + std::abs(bb[i] - ba[i]) * theta2[i], bound);
  }
}

// The right-hand side of FaceChunk faces and of a shorter tail: rotations up to theta = 7, log
// scales in [-1, 1] (some exactly 0), some fixed points, several faces per point, added to a
// rhs of 0.5. Each face adds s R g for its gradient rows g, with R g = g + a r x g + b r x (r x g)
// of size up to |g| (1 + theta + theta^2). Bound per rhs entry, with M = 0.5 + the sum of those
// sizes (times s, both rows) over its k faces: the coefficients move each term by 13 u |g| per
// variant (the bound above); forming s R g rounds at most 8 times; the k additions at most k times, each
// relative to a partial sum below M. So each variant is within (13 + 8 + k) u M, and twice that
// bounds their difference.
TEST_F(RhsKernels, FaceRhsAgrees)
{
  std::mt19937 rng(46);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int numPoints = 97;
  std::uniform_int_distribution<int> point(-8, numPoints - 1); // < 0: a fixed point
  for (const int count : { FaceChunk, 37 })
  {
    SCOPED_TRACE(count);
    std::vector<double> rx(count), ry(count), rz(count), logScale(count);
    std::vector<std::vector<double>> g(6, std::vector<double>(count));
    std::vector<int> unknowns(3 * static_cast<size_t>(count));
    for (int i = 0; i < count; ++i)
    {
      rx[i] = 4 * uniform(rng);
      ry[i] = 4 * uniform(rng);
      rz[i] = 4 * uniform(rng);
      logScale[i] = i % 5 == 0 ? 0.0 : uniform(rng);
      for (auto& plane : g)
      {
        plane[i] = uniform(rng);
      }
      for (int c = 0; c < 3; ++c)
      {
        unknowns[3 * i + c] = std::max(-1, point(rng));
      }
    }
    const double* gradient[6] = { g[0].data(), g[1].data(), g[2].data(), g[3].data(), g[4].data(), g[5].data() };
    std::vector<double> rhsb(3 * static_cast<size_t>(numPoints), 0.5), rhsa = rhsb;
    this->base->face_rhs(
      count, rx.data(), ry.data(), rz.data(), logScale.data(), gradient, unknowns.data(), rhsb.data());
    this->avx2->face_rhs(
      count, rx.data(), ry.data(), rz.data(), logScale.data(), gradient, unknowns.data(), rhsa.data());
    std::vector<double> magnitude(numPoints, 0.5);
    std::vector<int> terms(numPoints, 0);
    for (int i = 0; i < count; ++i)
    {
      const double theta = std::sqrt(rx[i] * rx[i] + ry[i] * ry[i] + rz[i] * rz[i]);
      double size = 0.0;
      for (const auto& plane : g)
      {
        size = std::max(size, std::abs(plane[i]));
      }
      for (int c = 0; c < 3; ++c)
      {
        if (unknowns[3 * i + c] >= 0)
        {
          magnitude[unknowns[3 * i + c]] += 2 * std::exp(logScale[i]) * size * (1 + theta + theta * theta);
          terms[unknowns[3 * i + c]] += c == 0 ? 2 : 1;
        }
      }
    }
    for (int p = 0; p < numPoints; ++p)
    {
      const double bound = 2 * (13 + 8 + terms[p]) * u * magnitude[p];
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_LE(std::abs(rhsb[3 * p + c] - rhsa[3 * p + c]), bound) << "point " << p;
      }
    }
  }
}
