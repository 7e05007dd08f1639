// The built-in backend: a fill-reducing ordering (Ordering.h), a supernodal left-looking
// Cholesky factorization with dense kernels (SupernodalKernels.h), and a fused 3-column
// back-substitution: x, y and z travel through the factor together in one pass, which is what
// makes an interactive update cheap.
#include "LargeBuffer.h"
#include "Ordering.h"
#include "SolverBackend.h"
#include "SupernodalKernels.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <mutex>

namespace mdcore
{
namespace
{
using Offset = std::ptrdiff_t;

/// Compressed sparse columns (pattern and values), 0-based.
struct Csc
{
  LargeVector<Offset> start;
  LargeVector<int> index;
  LargeVector<double> value;
};

/// Lower triangle of P A P^T (column min(a, b) gets row max(a, b)), A given by its lower
/// triangle, position[i] the new index of original row/column i; rows unsorted.
Csc permuted_lower(const SparseMatrix& A, const std::vector<int>& position)
{
  const int n = static_cast<int>(A.rows());
  Csc M;
  M.start.assign(static_cast<size_t>(n) + 1, 0);
  for (int j = 0; j < n; ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() >= j)
      {
        ++M.start[std::min(position[it.row()], position[j]) + 1];
      }
    }
  }
  for (int j = 0; j < n; ++j)
  {
    M.start[j + 1] += M.start[j];
  }
  M.index.resize(static_cast<size_t>(M.start[n]));
  M.value.resize(static_cast<size_t>(M.start[n]));
  LargeVector<Offset> fill(M.start.begin(), M.start.end() - 1);
  for (int j = 0; j < n; ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() >= j)
      {
        const int a = position[it.row()], b = position[j];
        const Offset p = fill[std::min(a, b)]++;
        M.index[p] = std::max(a, b);
        M.value[p] = it.value();
      }
    }
  }
  return M;
}

/// The left-looking factorization's pending updates: a finished supernode D whose rows below
/// its columns are not all used yet waits, from row nextRow[D] on, in the list (head, next) of
/// the supernode that row belongs to.
struct PendingUpdates
{
  std::vector<int> head, next, nextRow;

  explicit PendingUpdates(int ns)
    : head(static_cast<size_t>(ns), -1)
    , next(static_cast<size_t>(ns), -1)
    , nextRow(static_cast<size_t>(ns), 0)
  {
  }
  void push(int D, int target)
  {
    this->next[D] = this->head[target];
    this->head[target] = D;
  }
};

/// Supernodal Cholesky factor P A P^T = L L^T. Supernode J owns the columns
/// [super[J], super[J+1]); its rows rows[rowStart[J]..rowStart[J+1]) start with those columns;
/// its values are a dense column-major (#rows by #columns) block at value + valueStart[J].
/// analyze() computes everything but the values (it depends on the pattern only); numeric()
/// fills the values for any matrix with that pattern.
struct SupernodalFactor
{
  int size = 0;
  std::vector<int> order;    ///< order[k]: original index of pivot k
  std::vector<int> position; ///< inverse of order
  std::vector<int> super, rowStart, columnSuper;
  LargeVector<int> rows;
  std::vector<Offset> valueStart;
  LargeArray<double> value;
  std::vector<double> inverseDiagonal; ///< 1 / L_jj
  int maxRows = 0;

  /// Ordering and supernodal structure of the lower triangle A (compressed).
  void analyze(const SparseMatrix& A);
  /// Returns an empty string or why the factorization failed. A: compressed, with the pattern
  /// analyze() saw.
  std::string numeric(const SparseMatrix& A);
  /// Stored entries of the lower trapezoids of the supernodal blocks.
  Eigen::Index stored_entries() const;

private:
  void find_supernodes(const std::vector<int>& parent, const std::vector<int>& count);
  void find_rows(const Csc& lower, const std::vector<int>& parent, const std::vector<int>& count);
  void lay_out_values();
  void assemble(int J, const Csc& lower, std::vector<int>& map);
  void update(int J,
    int D,
    const kernels::FactorTable& K,
    const std::vector<int>& map,
    PendingUpdates& pending,
    std::vector<double>& work);
  bool factor_block(int J, const kernels::FactorTable& K, PendingUpdates& pending, double& minPivot, double& maxPivot);
};

void SupernodalFactor::analyze(const SparseMatrix& A)
{
  this->size = static_cast<int>(A.rows());
  this->value.reset();
  ordering::Symbolic S = ordering::fill_reducing_analysis(A);
  this->order = std::move(S.order);
  this->position = std::move(S.position);
  this->find_supernodes(S.parent, S.count);
  this->find_rows(permuted_lower(A, this->position), S.parent, S.count);
  this->lay_out_values();
}

/// super and columnSuper from the postordered elimination tree and column counts: the
/// fundamental supernodes, runs of columns j, j+1, ... where j+1 is j's only child and column
/// j's structure is column j+1's plus j. No relaxed amalgamation: its explicit zeros cost the
/// interactive back-substitution more than they save the factorization (measured with
/// CHOLMOD's default rules on the benchmark's meshes).
void SupernodalFactor::find_supernodes(const std::vector<int>& parent, const std::vector<int>& count)
{
  const int n = this->size;
  std::vector<int> numChildren(static_cast<size_t>(n), 0);
  for (int j = 0; j < n; ++j)
  {
    if (parent[j] >= 0)
    {
      ++numChildren[parent[j]];
    }
  }
  this->super.clear();
  for (int j = 0; j < n; ++j)
  {
    if (j == 0 || !(parent[j - 1] == j && count[j - 1] == count[j] + 1 && numChildren[j] == 1))
    {
      this->super.push_back(j);
    }
  }
  const int ns = static_cast<int>(this->super.size());
  this->super.push_back(n);
  this->columnSuper.resize(static_cast<size_t>(n));
  for (int J = 0; J < ns; ++J)
  {
    std::fill(this->columnSuper.begin() + this->super[J], this->columnSuper.begin() + this->super[J + 1], J);
  }
}

/// rows and rowStart: the row structure of each supernode, its columns first, then (sorted) A's
/// rows below them and its children's rows.
void SupernodalFactor::find_rows(const Csc& lower, const std::vector<int>& parent, const std::vector<int>& count)
{
  const int ns = static_cast<int>(this->super.size()) - 1;
  std::vector<int> childHead(static_cast<size_t>(ns), -1), childNext(static_cast<size_t>(ns), -1);
  Offset total = 0;
  for (int J = ns - 1; J >= 0; --J)
  {
    total += count[this->super[J]];
    const int p = parent[this->super[J + 1] - 1];
    if (p >= 0)
    {
      const int P = this->columnSuper[p];
      childNext[J] = childHead[P];
      childHead[P] = J;
    }
  }
  this->rows.clear();
  this->rows.reserve(static_cast<size_t>(total));
  this->rowStart.assign(1, 0);
  std::vector<int> mark(static_cast<size_t>(this->size), -1);
  const auto add = [&](int i, int J)
  {
    if (mark[i] != J)
    {
      mark[i] = J;
      this->rows.push_back(i);
    }
  };
  for (int J = 0; J < ns; ++J)
  {
    const int f = this->super[J], l = this->super[J + 1];
    for (int c = f; c < l; ++c)
    {
      add(c, J);
    }
    for (int c = f; c < l; ++c)
    {
      for (Offset p = lower.start[c]; p < lower.start[c + 1]; ++p)
      {
        add(lower.index[p], J);
      }
    }
    for (int K = childHead[J]; K != -1; K = childNext[K])
    {
      const int sK = this->super[K + 1] - this->super[K];
      for (int p = this->rowStart[K] + sK; p < this->rowStart[K + 1]; ++p)
      {
        add(this->rows[p], J);
      }
    }
    std::sort(this->rows.begin() + this->rowStart[J] + (l - f), this->rows.end());
    this->rowStart.push_back(static_cast<int>(this->rows.size()));
  }
}

/// valueStart and maxRows from the row structure.
void SupernodalFactor::lay_out_values()
{
  const int ns = static_cast<int>(this->super.size()) - 1;
  this->valueStart.assign(1, 0);
  this->maxRows = 0;
  for (int J = 0; J < ns; ++J)
  {
    const int r = this->rowStart[J + 1] - this->rowStart[J];
    this->maxRows = std::max(this->maxRows, r);
    this->valueStart.push_back(
      this->valueStart.back() + static_cast<Offset>(r) * (this->super[J + 1] - this->super[J]));
  }
}

std::string SupernodalFactor::numeric(const SparseMatrix& A)
{
  const int n = this->size;
  const int ns = static_cast<int>(this->super.size()) - 1;
  const Csc lower = permuted_lower(A, this->position);
  if (!this->value.get())
  {
    this->value.reset(static_cast<size_t>(this->valueStart.back())); // untouched until used
  }
  std::vector<int> map(static_cast<size_t>(n));
  PendingUpdates pending(ns);
  std::vector<double> work;
  this->inverseDiagonal.resize(static_cast<size_t>(n));
  double minPivot = INFINITY, maxPivot = 0.0;
  const kernels::FactorTable& K = kernels::factor_kernels();
  for (int J = 0; J < ns; ++J)
  {
    this->assemble(J, lower, map);
    for (int D = pending.head[J], nextD; D != -1; D = nextD)
    {
      nextD = pending.next[D];
      this->update(J, D, K, map, pending, work);
    }
    if (!this->factor_block(J, K, pending, minPivot, maxPivot))
    {
      this->value.reset();
      return "the matrix is not positive definite";
    }
  }
  if (n > 0 && !pivots_look_definite(minPivot, maxPivot))
  {
    this->value.reset();
    return "the matrix is singular or indefinite";
  }
  return {};
}

/// Supernode J's block <- A's entries in its columns; map[i] <- the block row of row i.
void SupernodalFactor::assemble(int J, const Csc& lower, std::vector<int>& map)
{
  const int f = this->super[J], l = this->super[J + 1], s = l - f;
  const int* rowsJ = this->rows.data() + this->rowStart[J];
  const int r = this->rowStart[J + 1] - this->rowStart[J];
  double* LJ = this->value.get() + this->valueStart[J];
  for (int k = 0; k < r; ++k)
  {
    map[rowsJ[k]] = k;
  }
  std::fill(LJ, LJ + static_cast<Offset>(r) * s, 0.0);
  for (int c = f; c < l; ++c)
  {
    double* column = LJ + static_cast<Offset>(c - f) * r;
    for (Offset p = lower.start[c]; p < lower.start[c + 1]; ++p)
    {
      column[map[lower.index[p]]] += lower.value[p];
    }
  }
}

/// Supernode J's block -= the update of finished supernode D (its rows in J's columns times
/// its rows from there on); then D waits for the supernode of its next unused row, if any.
void SupernodalFactor::update(int J,
  int D,
  const kernels::FactorTable& K,
  const std::vector<int>& map,
  PendingUpdates& pending,
  std::vector<double>& work)
{
  const int f = this->super[J], l = this->super[J + 1];
  const int r = this->rowStart[J + 1] - this->rowStart[J];
  double* LJ = this->value.get() + this->valueStart[J];
  const int* rowsD = this->rows.data() + this->rowStart[D];
  const int rD = this->rowStart[D + 1] - this->rowStart[D], sD = this->super[D + 1] - this->super[D];
  const int p1 = pending.nextRow[D];
  int p2 = p1;
  while (p2 < rD && rowsD[p2] < l)
  {
    ++p2;
  }
  const int m1 = p2 - p1, m2 = rD - p1;
  const double* LD = this->value.get() + this->valueStart[D];
  work.resize(static_cast<size_t>(m1) * m2);
  K.gemm_nt(m2, m1, sD, LD + p1, rD, LD + p1, rD, work.data());
  for (int jj = 0; jj < m1; ++jj)
  {
    double* column = LJ + static_cast<Offset>(rowsD[p1 + jj] - f) * r;
    const double* cc = work.data() + static_cast<Offset>(jj) * m2;
    for (int ii = jj; ii < m2; ++ii)
    {
      column[map[rowsD[p1 + ii]]] -= cc[ii];
    }
  }
  pending.nextRow[D] = p2;
  if (p2 < rD)
  {
    pending.push(D, this->columnSuper[rowsD[p2]]);
  }
}

/// Factors supernode J's updated block: Cholesky of its diagonal block (false if that fails),
/// the pivots' range and 1 / L_jj, the rows below by a triangular solve; then J waits for the
/// supernode of its first row below.
bool SupernodalFactor::factor_block(int J,
  const kernels::FactorTable& K,
  PendingUpdates& pending,
  double& minPivot,
  double& maxPivot)
{
  const int f = this->super[J], s = this->super[J + 1] - f;
  const int* rowsJ = this->rows.data() + this->rowStart[J];
  const int r = this->rowStart[J + 1] - this->rowStart[J];
  double* LJ = this->value.get() + this->valueStart[J];
  if (!K.cholesky(s, LJ, r))
  {
    return false;
  }
  for (int c = 0; c < s; ++c)
  {
    const double d = LJ[static_cast<Offset>(c) * r + c];
    minPivot = std::min(minPivot, d * d);
    maxPivot = std::max(maxPivot, d * d);
    this->inverseDiagonal[f + c] = 1.0 / d;
  }
  if (r > s)
  {
    K.solve_right_transposed(r - s, s, LJ, LJ + s, r);
    pending.nextRow[J] = s;
    pending.push(J, this->columnSuper[rowsJ[s]]);
  }
  return true;
}

Eigen::Index SupernodalFactor::stored_entries() const
{
  Eigen::Index total = 0;
  for (size_t J = 0; J + 1 < this->super.size(); ++J)
  {
    const Eigen::Index s = this->super[J + 1] - this->super[J], r = this->rowStart[J + 1] - this->rowStart[J];
    total += s * r - s * (s - 1) / 2;
  }
  return total;
}

class BuiltinBackend final : public SolverBackend
{
public:
  std::string analyze(const SparseMatrix& A) override
  {
    this->factor.analyze(A);
    return {};
  }

  std::string factorize(const SparseMatrix& A) override
  {
    const std::string why = this->factor.numeric(A);
    return why.empty() ? why : "Cholesky factorization failed: " + why;
  }

  void solve3(Eigen::Ref<Points> B) const override
  {
    const Eigen::Index stride = B.outerStride();
    double* b = B.data();
    this->solve_in_pivot_order(
      [&](Eigen::Index i, double* y)
      {
        const double* src = b + stride * i;
        y[0] = src[0];
        y[1] = src[1];
        y[2] = src[2];
        y[3] = 0.0;
      },
      [&](Eigen::Index i, const double* y)
      {
        double* dst = b + stride * i;
        dst[0] = y[0];
        dst[1] = y[1];
        dst[2] = y[2];
      });
  }

  void solve(Eigen::MatrixXd& B) const override
  {
    for (Eigen::Index c = 0; c < B.cols(); c += 3)
    {
      const Eigen::Index count = std::min<Eigen::Index>(3, B.cols() - c);
      this->solve_in_pivot_order(
        [&](Eigen::Index i, double* y)
        {
          for (Eigen::Index q = 0; q < 4; ++q)
          {
            y[q] = q < count ? B(i, c + q) : 0.0;
          }
        },
        [&](Eigen::Index i, const double* y)
        {
          for (Eigen::Index q = 0; q < count; ++q)
          {
            B(i, c + q) = y[q];
          }
        });
    }
  }

  Eigen::Index factorNonZeros() const override { return this->factor.stored_entries(); }

private:
  /// Solves for three columns: gather(i, y) fills the 4 doubles of original row i (three
  /// values and a zero), scatter(i, y) takes the solution's.
  template<typename Gather, typename Scatter>
  void solve_in_pivot_order(const Gather& gather, const Scatter& scatter) const
  {
    const SupernodalFactor& F = this->factor;
    const Eigen::Index n = F.size;
    // The workspace is reused between calls (no page faults on an interactive update); a
    // concurrent caller on the same solver gets its own.
    std::unique_lock<std::mutex> lock(this->workspaceMutex, std::try_to_lock);
    LargeVector<double> own;
    LargeVector<double>& work = lock.owns_lock() ? this->workspace : own;
    work.resize(static_cast<size_t>(4 * n + 4 * F.maxRows));
    double* y = work.data();
    const int* order = F.order.data();
    for (Eigen::Index k = 0; k < n; ++k)
    {
      gather(order[k], y + 4 * k);
    }
    const kernels::FactorView view{ static_cast<int>(F.super.size()) - 1,
      F.super.data(),
      F.rowStart.data(),
      F.rows.data(),
      F.valueStart.data(),
      F.value.get(),
      F.inverseDiagonal.data() };
    kernels::factor_kernels().solve3(view, y, y + 4 * n);
    for (Eigen::Index k = 0; k < n; ++k)
    {
      scatter(order[k], y + 4 * k);
    }
  }

  SupernodalFactor factor;
  mutable std::mutex workspaceMutex;
  mutable LargeVector<double> workspace;
};
} // namespace

std::unique_ptr<SolverBackend> make_builtin_backend()
{
  return std::make_unique<BuiltinBackend>();
}
} // namespace mdcore
