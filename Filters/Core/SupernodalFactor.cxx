// The supernodal factor: its symbolic analysis (supernodes, rows, the tree split for the
// threads) and its numeric factorization, left-looking with dense kernels.
#include "SupernodalFactor.h"

#include "Ordering.h"
#include "Parallel.h"
#include "SolverBackend.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

namespace mdcore
{
namespace supernodal
{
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
  const int ns = static_cast<int>(this->super.size()) - 1;
  this->superParent.assign(static_cast<size_t>(ns), -1);
  for (int J = 0; J < ns; ++J)
  {
    const int p = S.parent[this->super[J + 1] - 1];
    this->superParent[J] = p >= 0 ? this->columnSuper[p] : -1;
  }
  this->split_tree();
}

namespace
{
/// T.levelStart and T.byLevel from T.top (increasing) and the supernodes' child lists: a
/// supernode's level is 1 + the highest of its top children's, 0 without (a postorder lists
/// children first, so one pass in increasing order sees every child before its parent).
void assign_levels(const std::vector<int>& childHead, const std::vector<int>& childNext, TreeSplit& T)
{
  std::vector<int> level(childHead.size(), -1);
  int numLevels = 0;
  for (const int J : T.top)
  {
    for (int C = childHead[J]; C >= 0; C = childNext[C])
    {
      level[J] = std::max(level[J], level[C] + 1);
    }
    level[J] = std::max(level[J], 0);
    numLevels = std::max(numLevels, level[J] + 1);
  }
  T.levelStart.assign(static_cast<size_t>(numLevels) + 1, 0);
  for (const int J : T.top)
  {
    ++T.levelStart[static_cast<size_t>(level[J]) + 1];
  }
  for (int l = 0; l < numLevels; ++l)
  {
    T.levelStart[l + 1] += T.levelStart[l];
  }
  T.byLevel.resize(T.top.size());
  std::vector<int> fill(T.levelStart.begin(), T.levelStart.end() - 1);
  for (const int J : T.top)
  {
    T.byLevel[static_cast<size_t>(fill[level[J]]++)] = J;
  }
}
} // namespace

void SupernodalFactor::split_tree()
{
  TreeSplit& T = this->split;
  T = TreeSplit();
  const int ns = static_cast<int>(this->super.size()) - 1;
  // Too small to be worth tasks: one thread does it all. Small factors (a drag's solves on a
  // mesh of some 10k faces, each a fraction of a millisecond) are cut into fewer, larger
  // subtrees than large ones, so that a task stays well above its cost of some microseconds.
  constexpr int MinimumSplitSize = 4000, FineSplitSize = 20000;
  if (!threading_available() || this->size < MinimumSplitSize)
  {
    return;
  }
  const double pieces = this->size < FineSplitSize ? 8.0 : 32.0;
  std::vector<double> work(static_cast<size_t>(ns));
  std::vector<int> firstOf(static_cast<size_t>(ns));
  std::vector<int> childHead(static_cast<size_t>(ns), -1), childNext(static_cast<size_t>(ns), -1);
  double total = 0.0;
  for (int J = 0; J < ns; ++J)
  {
    const double s = this->super[J + 1] - this->super[J], r = this->rowStart[J + 1] - this->rowStart[J];
    work[J] += s * r * r; // its own block and the updates it sends, roughly
    total += s * r * r;
  }
  std::fill(firstOf.begin(), firstOf.end(), -1);
  std::vector<int> roots;
  for (int J = 0; J < ns; ++J)
  {
    if (firstOf[J] < 0)
    {
      firstOf[J] = J;
    }
    const int P = this->superParent[J];
    if (P >= 0)
    {
      work[P] += work[J];
      firstOf[P] = firstOf[P] < 0 ? firstOf[J] : std::min(firstOf[P], firstOf[J]);
    }
    else
    {
      roots.push_back(J);
    }
  }
  for (int J = ns - 1; J >= 0; --J)
  {
    const int P = this->superParent[J];
    if (P >= 0)
    {
      childNext[J] = childHead[P];
      childHead[P] = J;
    }
  }
  // Split the heaviest candidate (ties: the lower index) into its children until none is
  // heavier than total / pieces.
  std::vector<int> candidates = roots;
  for (int step = 0; step < 4096 && !candidates.empty(); ++step)
  {
    size_t heaviest = 0;
    for (size_t i = 1; i < candidates.size(); ++i)
    {
      if (work[candidates[i]] > work[candidates[heaviest]])
      {
        heaviest = i;
      }
    }
    const int J = candidates[heaviest];
    if (work[J] <= total / pieces || childHead[J] < 0)
    {
      break;
    }
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(heaviest));
    T.top.push_back(J);
    for (int C = childHead[J]; C >= 0; C = childNext[C])
    {
      candidates.push_back(C);
    }
  }
  if (candidates.size() < 2)
  {
    T = TreeSplit();
    return;
  }
  std::sort(candidates.begin(), candidates.end());
  std::sort(T.top.begin(), T.top.end());
  assign_levels(childHead, childNext, T);
  for (const int R : candidates)
  {
    T.first.push_back(firstOf[R]);
    T.last.push_back(R);
  }
  // The shares (SparseSPDSolver::treeSplit()).
  std::vector<double> entries(static_cast<size_t>(ns), 0.0);
  double totalEntries = 0.0;
  for (int J = 0; J < ns; ++J)
  {
    const double s = this->super[J + 1] - this->super[J], r = this->rowStart[J + 1] - this->rowStart[J];
    entries[J] += s * r - s * (s - 1) / 2;
    totalEntries += s * r - s * (s - 1) / 2;
    if (this->superParent[J] >= 0)
    {
      entries[this->superParent[J]] += entries[J];
    }
  }
  T.shares.subtrees = static_cast<int>(candidates.size());
  T.shares.largestSubtreeWork = T.shares.largestSubtreeEntries = 0.0;
  double subtreeWork = 0.0, subtreeEntries = 0.0;
  for (const int R : candidates)
  {
    subtreeWork += work[R];
    subtreeEntries += entries[R];
    T.shares.largestSubtreeWork = std::max(T.shares.largestSubtreeWork, work[R] / total);
    T.shares.largestSubtreeEntries = std::max(T.shares.largestSubtreeEntries, entries[R] / totalEntries);
  }
  T.shares.topWork = 1.0 - subtreeWork / total;
  T.shares.topDiagonalWork = 0.0;
  for (const int J : T.top)
  {
    const double s = this->super[J + 1] - this->super[J];
    T.shares.topDiagonalWork += s * s * s / 3.0 / total;
  }
  T.shares.topEntries = 1.0 - subtreeEntries / totalEntries;
  this->assign_top_slots();
}

/// split.topColumn / numTopColumns and split.forwardRows (see TreeSplit).
void SupernodalFactor::assign_top_slots()
{
  TreeSplit& T = this->split;
  std::vector<int> slot(static_cast<size_t>(this->size), -1);
  for (const int J : T.top)
  {
    for (int c = this->super[J]; c < this->super[J + 1]; ++c)
    {
      slot[c] = T.numTopColumns++;
      T.topColumn.push_back(c);
    }
  }
  T.forwardRows.assign(this->rows.begin(), this->rows.end());
  for (size_t t = 0; t < T.first.size(); ++t)
  {
    const int base = this->size + static_cast<int>(t) * T.numTopColumns;
    for (int p = this->rowStart[T.first[t]]; p < this->rowStart[T.last[t] + 1]; ++p)
    {
      if (slot[this->rows[p]] >= 0)
      {
        T.forwardRows[p] = base + slot[this->rows[p]];
      }
    }
  }
  // The i-th supernode of a concurrent level: its rows below its diagonal block go to buffer i.
  for (int l = 0; l + 1 < static_cast<int>(T.levelStart.size()); ++l)
  {
    for (int i = 0; T.concurrent_level(l) && i < T.level_size(l); ++i)
    {
      const int J = T.byLevel[T.levelStart[l] + i], base = this->size + i * T.numTopColumns;
      for (int p = this->below_diagonal(J); p < this->rowStart[J + 1]; ++p)
      {
        T.forwardRows[p] = base + slot[this->rows[p]];
      }
    }
  }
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
  const std::unique_ptr<int[]> map(new int[static_cast<size_t>(std::max(n, 1))]); // see factor_range
  std::vector<int> next(static_cast<size_t>(ns), -1), nextRow(static_cast<size_t>(ns), 0);
  PendingUpdates pending(ns, next.data(), nextRow.data());
  this->inverseDiagonal.resize(static_cast<size_t>(n));
  double minPivot = INFINITY, maxPivot = 0.0;
  const kernels::FactorTable& K = kernels::factor_kernels();
  bool ok = true;
  const TreeSplit& T = this->split;
  if (T.empty() || thread_count() == 1)
  {
    ok = this->factor_range(0, ns - 1, lower, K, pending, map.get(), minPivot, maxPivot);
  }
  else
  {
    // The subtrees concurrently: a subtree's supernodes receive updates only from inside it,
    // and each task writes only its own blocks, pivots and next/nextRow entries. Its pushes
    // onto the lists of top supernodes stay in its own head array, linked into the shared lists
    // in subtree order before the top is factored (the order of a top block's updates then
    // depends on the split only, not on the schedule).
    const int numSubtrees = static_cast<int>(T.first.size());
    std::vector<std::vector<int>> heads(static_cast<size_t>(numSubtrees));
    std::vector<double> minPivots(static_cast<size_t>(numSubtrees), INFINITY);
    std::vector<double> maxPivots(static_cast<size_t>(numSubtrees), 0.0);
    std::vector<char> subtreeOk(static_cast<size_t>(numSubtrees), 0);
    parallel_tasks(numSubtrees,
      [&](int t)
      {
        PendingUpdates local(ns, next.data(), nextRow.data());
        const std::unique_ptr<int[]> localMap(new int[static_cast<size_t>(n)]);
        subtreeOk[t] =
          this->factor_range(T.first[t], T.last[t], lower, K, local, localMap.get(), minPivots[t], maxPivots[t]);
        // Only the lists of top supernodes outlive the task.
        heads[t].resize(T.top.size());
        for (size_t i = 0; i < T.top.size(); ++i)
        {
          heads[t][i] = local.head[T.top[i]];
        }
      });
    for (int t = 0; t < numSubtrees; ++t)
    {
      ok = ok && subtreeOk[t];
      minPivot = std::min(minPivot, minPivots[t]);
      maxPivot = std::max(maxPivot, maxPivots[t]);
    }
    for (size_t i = 0; i < T.top.size(); ++i)
    {
      const int J = T.top[i];
      for (int t = numSubtrees - 1; t >= 0; --t)
      {
        const int listHead = heads[t][i];
        if (listHead < 0)
        {
          continue;
        }
        int tail = listHead;
        while (next[tail] >= 0)
        {
          tail = next[tail];
        }
        next[tail] = pending.head[J];
        pending.head[J] = listHead;
      }
    }
    for (int l = 0; ok && l + 1 < static_cast<int>(T.levelStart.size()); ++l)
    {
      ok = this->factor_top_level(l, lower, K, pending, map.get(), minPivot, maxPivot);
    }
  }
  if (!ok)
  {
    this->value.reset();
    return "the matrix is not positive definite";
  }
  if (n > 0 && !pivots_look_definite(minPivot, maxPivot))
  {
    this->value.reset();
    return "the matrix is singular or indefinite";
  }
  return {};
}

bool SupernodalFactor::factor_range(int first,
  int last,
  const Csc& lower,
  const kernels::FactorTable& K,
  PendingUpdates& pending,
  int* map,
  double& minPivot,
  double& maxPivot)
{
  std::vector<double> work;
  for (int J = first; J <= last; ++J)
  {
    this->assemble(J, lower, map);
    for (int D = pending.head[J], nextD; D != -1; D = nextD)
    {
      nextD = pending.next[D];
      this->update(J, D, K, map, pending, work);
    }
    if (!this->factor_block(J, K, pending, minPivot, maxPivot))
    {
      return false;
    }
  }
  return true;
}

bool SupernodalFactor::factor_top_level(int level,
  const Csc& lower,
  const kernels::FactorTable& K,
  PendingUpdates& pending,
  int* map,
  double& minPivot,
  double& maxPivot)
{
  const TreeSplit& T = this->split;
  const int begin = T.levelStart[level], count = T.level_size(level);
  if (count == 1)
  {
    return this->factor_top(T.byLevel[begin], lower, K, pending, map, minPivot, maxPivot, nullptr);
  }
  std::vector<std::vector<std::pair<int, int>>> pushes(static_cast<size_t>(count));
  std::vector<double> minPivots(static_cast<size_t>(count), INFINITY), maxPivots(static_cast<size_t>(count), 0.0);
  std::vector<char> ok(static_cast<size_t>(count), 0);
  parallel_tasks(count,
    [&](int i)
    {
      const std::unique_ptr<int[]> localMap(new int[static_cast<size_t>(this->size)]);
      ok[i] = this->factor_top(
        T.byLevel[begin + i], lower, K, pending, localMap.get(), minPivots[i], maxPivots[i], &pushes[i]);
    });
  bool allOk = true;
  for (int i = 0; i < count; ++i)
  {
    allOk = allOk && ok[i];
    minPivot = std::min(minPivot, minPivots[i]);
    maxPivot = std::max(maxPivot, maxPivots[i]);
    for (const auto& [D, target] : pushes[i])
    {
      pending.push(D, target);
    }
  }
  return allOk;
}

bool SupernodalFactor::factor_top(int J,
  const Csc& lower,
  const kernels::FactorTable& K,
  PendingUpdates& pending,
  int* map,
  double& minPivot,
  double& maxPivot,
  std::vector<std::pair<int, int>>* later)
{
  this->assemble(J, lower, map);
  const int f = this->super[J], l = this->super[J + 1];
  const int r = this->rowStart[J + 1] - this->rowStart[J];
  double* LJ = this->value.get() + this->valueStart[J];
  // The pending updates in list order, with the rows [p1, p2) of each in J's columns.
  struct Pending
  {
    int D, p1, p2;
  };
  std::vector<Pending> updates;
  for (int D = pending.head[J]; D != -1; D = pending.next[D])
  {
    const int* rowsD = this->rows.data() + this->rowStart[D];
    const int rD = this->rowStart[D + 1] - this->rowStart[D];
    const int p1 = pending.nextRow[D];
    int p2 = p1;
    while (p2 < rD && rowsD[p2] < l)
    {
      ++p2;
    }
    updates.push_back({ D, p1, p2 });
  }
  // A chunk owns J's block rows [a, b): the rows of D that map there are contiguous (both row
  // lists are sorted), so each update is a smaller product for those rows only.
  parallel_chunks(r,
    64,
    [&](int, Eigen::Index a, Eigen::Index b)
    {
      std::vector<double> work;
      for (const Pending& u : updates)
      {
        const int* rowsD = this->rows.data() + this->rowStart[u.D];
        const int rD = this->rowStart[u.D + 1] - this->rowStart[u.D], sD = this->super[u.D + 1] - this->super[u.D];
        const auto firstAtOrAfter = [&](int lo, int hi, Eigen::Index bound)
        {
          while (lo < hi)
          {
            const int mid = lo + (hi - lo) / 2;
            (map[rowsD[mid]] < bound ? lo = mid + 1 : hi = mid);
          }
          return lo;
        };
        const int i0 = firstAtOrAfter(u.p1, rD, a), i1 = firstAtOrAfter(i0, rD, b);
        const int m1 = u.p2 - u.p1, mm = i1 - i0;
        if (mm <= 0 || m1 <= 0)
        {
          continue;
        }
        const double* LD = this->value.get() + this->valueStart[u.D];
        work.resize(static_cast<size_t>(mm) * m1);
        K.gemm_nt(mm, m1, sD, LD + i0, rD, LD + u.p1, rD, work.data());
        for (int jj = 0; jj < m1; ++jj)
        {
          double* column = LJ + static_cast<Offset>(rowsD[u.p1 + jj] - f) * r;
          const double* cc = work.data() + static_cast<Offset>(jj) * mm;
          for (int ii = std::max(i0, u.p1 + jj); ii < i1; ++ii)
          {
            column[map[rowsD[ii]]] -= cc[ii - i0];
          }
        }
      }
    });
  for (const Pending& u : updates)
  {
    const int* rowsD = this->rows.data() + this->rowStart[u.D];
    const int rD = this->rowStart[u.D + 1] - this->rowStart[u.D];
    pending.nextRow[u.D] = u.p2;
    if (u.p2 < rD)
    {
      pending.push(u.D, this->columnSuper[rowsD[u.p2]], later);
    }
  }
  return this->factor_block(J, K, pending, minPivot, maxPivot, true, later);
}

/// Supernode J's block <- A's entries in its columns; map[i] <- the block row of row i.
void SupernodalFactor::assemble(int J, const Csc& lower, int* map)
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
  const int* map,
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
  double& maxPivot,
  bool rowsInParallel,
  std::vector<std::pair<int, int>>* later)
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
    if (rowsInParallel)
    {
      // B L^-T row by row: chunks of rows are independent.
      parallel_chunks(r - s,
        64,
        [&](int, Eigen::Index a, Eigen::Index b)
        { K.solve_right_transposed(static_cast<int>(b - a), s, LJ, LJ + s + a, r); });
    }
    else
    {
      K.solve_right_transposed(r - s, s, LJ, LJ + s, r);
    }
    pending.nextRow[J] = s;
    pending.push(J, this->columnSuper[rowsJ[s]], later);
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

} // namespace supernodal
} // namespace mdcore
