#include "SparseSPDSolver.h"

#include "LargeBuffer.h"
#include "SupernodalKernels.h"

#include <Eigen/OrderingMethods>
#ifdef MDCORE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#include <amd.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <string>

namespace mdcore
{
namespace
{
std::atomic<SparseSPDSolver::Backend> DefaultBackend{ SparseSPDSolver::Backend::Builtin };

using Offset = std::ptrdiff_t;

/// From this order on, nested dissection competes with minimum degree (the one whose
/// factorization needs fewer operations wins); from the second on, minimum degree is no longer
/// tried (on the benchmark's meshes it then needs 2 to 3 times the work).
constexpr int NestedDissectionThreshold = 20000;
constexpr int NestedDissectionOnlyThreshold = 150000;
/// Pieces of at most this many vertices are ordered by minimum degree.
constexpr int NestedDissectionLeafSize = 256;

/// Compressed sparse columns (pattern and values), 0-based.
struct Csc
{
  LargeVector<Offset> start;
  LargeVector<int> index;
  LargeVector<double> value;
};

/// Adjacency lists (both directions, no diagonal) of a symmetric sparsity pattern.
struct Graph
{
  int n = 0;
  LargeVector<int> start, adjacent;
};

/// The graph of the symmetric matrix whose lower triangle is A.
Graph symmetric_graph(const SparseMatrix& A)
{
  Graph G;
  G.n = static_cast<int>(A.rows());
  G.start.assign(static_cast<size_t>(G.n) + 1, 0);
  for (int j = 0; j < G.n; ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() > j)
      {
        ++G.start[it.row() + 1];
        ++G.start[j + 1];
      }
    }
  }
  for (int j = 0; j < G.n; ++j)
  {
    G.start[j + 1] += G.start[j];
  }
  G.adjacent.resize(static_cast<size_t>(G.start[G.n]));
  LargeVector<int> fill(G.start.begin(), G.start.end() - 1);
  for (int j = 0; j < G.n; ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      const int i = static_cast<int>(it.row());
      if (i > j)
      {
        G.adjacent[fill[i]++] = j;
        G.adjacent[fill[j]++] = i;
      }
    }
  }
  return G;
}

/// Approximate minimum degree ordering of a graph given by its adjacency lists:
/// order[k] = vertex eliminated k-th. SuiteSparse's AMD when the build has it (then returns
/// its count of multiply-subtract pairs of the factorization), else Eigen's port of CSparse's
/// AMD (then returns -1).
double minimum_degree(int n, const int* start, const int* adjacent, int* order)
{
#ifdef MDCORE_HAVE_CHOLMOD
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(n, start, adjacent, order, control, info);
  if (status == AMD_OK || status == AMD_OK_BUT_JUMBLED)
  {
    return info[AMD_NMULTSUBS_LDL];
  }
#endif
  // Eigen's wants the complete pattern, diagonal included.
  SparseMatrix pattern(n, n);
  pattern.resizeNonZeros(start[n] + n);
  int* outer = pattern.outerIndexPtr();
  int* inner = pattern.innerIndexPtr();
  for (int j = 0; j < n; ++j)
  {
    outer[j] = start[j] + j;
    inner[outer[j]] = j;
    std::copy(adjacent + start[j], adjacent + start[j + 1], inner + outer[j] + 1);
  }
  outer[n] = start[n] + n;
  std::fill(pattern.valuePtr(), pattern.valuePtr() + start[n] + n, 1.0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::internal::minimum_degree_ordering(pattern, perm);
  std::copy(perm.indices().data(), perm.indices().data() + n, order);
  return -1.0;
}

/// Nested dissection for the large, mesh-like graphs of the deformer (a surface's dual graph
/// or its vertex graph), where minimum degree alone leaves two to three times the
/// factorization work. Each piece is split by a breadth-first level set from a
/// pseudo-peripheral vertex: among the levels near the median, the one whose "thin" part
/// (its vertices with a neighbour in the next level) is smallest becomes the separator,
/// ordered after both halves. Pieces of at most leafSize vertices are ordered by minimum
/// degree. O(#edges log #vertices) time; order[k] = vertex eliminated k-th.
std::vector<int> nested_dissection(const Graph& G, int leafSize)
{
  const int n = G.n;
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    order[i] = i;
  }
  // part[v]: the task v belongs to (task ids only grow, so stale ids never match).
  LargeVector<int> part(static_cast<size_t>(n), 0), level(static_cast<size_t>(n), 0), queue(static_cast<size_t>(n));
  LargeVector<int> seen(static_cast<size_t>(n), 0), local(static_cast<size_t>(n), 0);
  std::vector<int> levelStart, thin, buffer, subStart, subAdjacent, subOrder;
  int stamp = 0, nextTask = 0;
  const int* start = G.start.data();
  const int* adjacent = G.adjacent.data();

  // Breadth-first search from s within task id: queue[0, count) in level order, level[v],
  // levelStart (#levels + 1 offsets). Returns count.
  const auto bfs = [&](int s, int id)
  {
    ++stamp;
    levelStart.assign(1, 0);
    int head = 0, tail = 0;
    queue[tail++] = s;
    seen[s] = stamp;
    level[s] = 0;
    while (head < tail)
    {
      const int v = queue[head];
      if (level[v] != static_cast<int>(levelStart.size()) - 1)
      {
        levelStart.push_back(head);
      }
      ++head;
      for (int p = start[v]; p < start[v + 1]; ++p)
      {
        const int w = adjacent[p];
        if (part[w] == id && seen[w] != stamp)
        {
          seen[w] = stamp;
          level[w] = level[v] + 1;
          queue[tail++] = w;
        }
      }
    }
    levelStart.push_back(tail);
    return tail;
  };

  struct Task
  {
    int begin, end;
  };
  std::vector<Task> stack{ { 0, n } };
  while (!stack.empty())
  {
    const Task t = stack.back();
    stack.pop_back();
    const int id = ++nextTask, m = t.end - t.begin;
    if (m == 0)
    {
      continue;
    }
    int* slice = order.data() + t.begin;
    for (int k = 0; k < m; ++k)
    {
      part[slice[k]] = id;
    }
    if (m > leafSize)
    {
      const int count = bfs(slice[0], id);
      if (count < m)
      {
        // Disconnected: the component of slice[0] first, the rest after, both as new tasks.
        buffer.clear();
        for (int k = 0; k < m; ++k)
        {
          if (seen[slice[k]] != stamp)
          {
            buffer.push_back(slice[k]);
          }
        }
        std::copy(queue.begin(), queue.begin() + count, slice);
        std::copy(buffer.begin(), buffer.end(), slice + count);
        stack.push_back({ t.begin + count, t.end });
        stack.push_back({ t.begin, t.begin + count });
        continue;
      }
      // Pseudo-peripheral root: restart from a minimum-degree vertex of the last level
      // while the eccentricity grows (at most twice).
      for (int sweep = 0, eccentricity = static_cast<int>(levelStart.size()) - 2; sweep < 2; ++sweep)
      {
        int root = queue[levelStart[levelStart.size() - 2]], degree = n + 1;
        for (int k = levelStart[levelStart.size() - 2]; k < m; ++k)
        {
          const int v = queue[k];
          if (start[v + 1] - start[v] < degree)
          {
            degree = start[v + 1] - start[v];
            root = v;
          }
        }
        bfs(root, id);
        const int e = static_cast<int>(levelStart.size()) - 2;
        if (e <= eccentricity)
        {
          break;
        }
        eccentricity = e;
      }
      const int numLevels = static_cast<int>(levelStart.size()) - 1;
      thin.assign(static_cast<size_t>(numLevels), 0);
      for (int l = 0; l + 1 < numLevels; ++l)
      {
        for (int k = levelStart[l]; k < levelStart[l + 1]; ++k)
        {
          const int v = queue[k];
          for (int p = start[v]; p < start[v + 1]; ++p)
          {
            if (part[adjacent[p]] == id && level[adjacent[p]] == l + 1)
            {
              ++thin[l];
              break;
            }
          }
        }
      }
      int best = -1;
      double bestSize = 0.0, bestImbalance = 0.0;
      for (int l = 1; l + 1 < numLevels; ++l)
      {
        const double fraction = (levelStart[l] + 0.5 * (levelStart[l + 1] - levelStart[l])) / m;
        const double imbalance = std::abs(fraction - 0.5);
        if (imbalance <= 0.2 && (best < 0 || thin[l] < bestSize || (thin[l] == bestSize && imbalance < bestImbalance)))
        {
          best = l;
          bestSize = thin[l];
          bestImbalance = imbalance;
        }
      }
      if (best >= 0)
      {
        // slice <- [A: levels < best and the rest of level best][B: levels > best][separator]
        int a = 0;
        const int separatorSize = thin[best];
        int s = m - separatorSize;
        for (int k = 0; k < levelStart[best]; ++k)
        {
          slice[a++] = queue[k];
        }
        for (int k = levelStart[best]; k < levelStart[best + 1]; ++k)
        {
          const int v = queue[k];
          bool onSeparator = false;
          for (int p = start[v]; p < start[v + 1] && !onSeparator; ++p)
          {
            onSeparator = part[adjacent[p]] == id && level[adjacent[p]] == best + 1;
          }
          slice[onSeparator ? s++ : a++] = v;
        }
        std::copy(queue.begin() + levelStart[best + 1], queue.begin() + m, slice + a);
        for (int k = m - separatorSize; k < m; ++k)
        {
          part[slice[k]] = 0; // done
        }
        stack.push_back({ t.begin + a, t.begin + m - separatorSize });
        stack.push_back({ t.begin, t.begin + a });
        continue;
      }
    }
    // A leaf (or a piece without a usable level set): minimum degree on its subgraph.
    subStart.assign(1, 0);
    subAdjacent.clear();
    for (int k = 0; k < m; ++k)
    {
      local[slice[k]] = k;
    }
    for (int k = 0; k < m; ++k)
    {
      const int v = slice[k];
      for (int p = start[v]; p < start[v + 1]; ++p)
      {
        if (part[adjacent[p]] == id)
        {
          subAdjacent.push_back(local[adjacent[p]]);
        }
      }
      subStart.push_back(static_cast<int>(subAdjacent.size()));
    }
    subOrder.resize(static_cast<size_t>(m));
    minimum_degree(m, subStart.data(), subAdjacent.data(), subOrder.data());
    buffer.assign(slice, slice + m);
    for (int k = 0; k < m; ++k)
    {
      slice[k] = buffer[subOrder[k]];
    }
    for (int k = 0; k < m; ++k)
    {
      part[slice[k]] = 0;
    }
  }
  return order;
}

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

/// Postorder of a forest: post[k] = node visited k-th (children in increasing order).
std::vector<int> postorder(const std::vector<int>& parent)
{
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(static_cast<size_t>(n), -1), next(static_cast<size_t>(n), -1), post, stack;
  post.reserve(static_cast<size_t>(n));
  for (int j = n - 1; j >= 0; --j)
  {
    if (parent[j] != -1)
    {
      next[j] = head[parent[j]];
      head[parent[j]] = j;
    }
  }
  for (int root = 0; root < n; ++root)
  {
    if (parent[root] != -1)
    {
      continue;
    }
    stack.push_back(root);
    while (!stack.empty())
    {
      const int p = stack.back();
      const int child = head[p];
      if (child == -1)
      {
        stack.pop_back();
        post.push_back(p);
      }
      else
      {
        head[p] = next[child];
        stack.push_back(child);
      }
    }
  }
  return post;
}

/// An elimination order with its postordered elimination tree and the column counts of L.
struct Symbolic
{
  std::vector<int> order;    ///< order[k]: original index of pivot k (postordered)
  std::vector<int> position; ///< inverse of order
  std::vector<int> parent;   ///< elimination tree in pivot numbering
  std::vector<int> count;    ///< column counts of L, diagonal included
  double flops = 0.0;        ///< multiply-subtract pairs of the factorization
};

/// Symbolic analysis of P A P^T for order (G: the graph of A): the same fill, renumbered by a
/// postorder of the elimination tree so that subtrees are contiguous.
Symbolic analyze(const Graph& G, std::vector<int> order)
{
  const int n = G.n;
  const int* start = G.start.data();
  const int* adjacent = G.adjacent.data();
  Symbolic S;
  S.position.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
  {
    S.position[order[k]] = k;
  }
  {
    // Elimination tree (Liu), from the neighbours numbered before each pivot.
    std::vector<int> parent0(static_cast<size_t>(n), -1), ancestor(static_cast<size_t>(n), -1);
    for (int k = 0; k < n; ++k)
    {
      const int v = order[k];
      for (int p = start[v]; p < start[v + 1]; ++p)
      {
        for (int i = S.position[adjacent[p]]; i < k && i != -1;)
        {
          const int next = ancestor[i];
          ancestor[i] = k;
          if (next == -1)
          {
            parent0[i] = k;
          }
          i = next;
        }
      }
    }
    const std::vector<int> post = postorder(parent0);
    std::vector<int>& postPosition = ancestor; // reused
    for (int k = 0; k < n; ++k)
    {
      postPosition[post[k]] = k;
    }
    S.parent.resize(static_cast<size_t>(n));
    S.order.resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k)
    {
      S.parent[k] = parent0[post[k]] < 0 ? -1 : postPosition[parent0[post[k]]];
      S.order[k] = order[post[k]];
    }
    for (int k = 0; k < n; ++k)
    {
      S.position[S.order[k]] = k;
    }
  }
  // Row k of L: the union of the etree paths from each earlier neighbour i up to k.
  S.count.assign(static_cast<size_t>(n), 1);
  std::vector<int> mark(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k)
  {
    mark[k] = k;
    const int v = S.order[k];
    for (int p = start[v]; p < start[v + 1]; ++p)
    {
      const int i0 = S.position[adjacent[p]];
      if (i0 > k)
      {
        continue;
      }
      for (int i = i0; mark[i] != k; i = S.parent[i])
      {
        ++S.count[i];
        mark[i] = k;
      }
    }
  }
  for (int j = 0; j < n; ++j)
  {
    S.flops += 0.5 * static_cast<double>(S.count[j] - 1) * (S.count[j] + 2);
  }
  return S;
}

/// Fill-reducing ordering and symbolic analysis of the symmetric matrix whose lower triangle
/// is A (compressed). Minimum degree for small matrices; from NestedDissectionThreshold on,
/// also nested dissection, and the one whose factorization needs fewer operations wins
/// (minimum degree's work grows faster on large meshes, but on some shapes of medium size it
/// is the better one).
Symbolic fill_reducing_analysis(const SparseMatrix& A)
{
  const int n = static_cast<int>(A.rows());
  const Graph G = symmetric_graph(A);
  std::vector<int> amdOrder;
  double amdFlops = -1.0;
  if (n < NestedDissectionOnlyThreshold)
  {
    amdOrder.resize(static_cast<size_t>(n));
    amdFlops = minimum_degree(n, G.start.data(), G.adjacent.data(), amdOrder.data());
    if (n < NestedDissectionThreshold)
    {
      return analyze(G, std::move(amdOrder));
    }
  }
  Symbolic nd = analyze(G, nested_dissection(G, NestedDissectionLeafSize));
  if (amdOrder.empty())
  {
    return nd;
  }
  if (amdFlops < 0.0) // Eigen's AMD: no operation count, so analyze it too
  {
    Symbolic amd = analyze(G, std::move(amdOrder));
    return amd.flops < nd.flops ? amd : nd;
  }
  return amdFlops < nd.flops ? analyze(G, std::move(amdOrder)) : nd;
}

/// A itself if it is compressed, else a compressed copy in storage.
const SparseMatrix& compressed(const SparseMatrix& A, SparseMatrix& storage)
{
  if (A.isCompressed())
  {
    return A;
  }
  storage = A;
  storage.makeCompressed();
  return storage;
}
} // namespace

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
};

void SupernodalFactor::analyze(const SparseMatrix& A)
{
  const int n = this->size = static_cast<int>(A.rows());
  this->value.reset();

  // ---- ordering (postordered) and column counts
  Symbolic S = fill_reducing_analysis(A);
  this->order = std::move(S.order);
  this->position = std::move(S.position);
  const std::vector<int>& parent = S.parent;
  const std::vector<int>& count = S.count;
  const Csc lower = permuted_lower(A, this->position);
  // ---- fundamental supernodes: runs of columns j, j+1, ... where j+1 is j's only child and
  // column j's structure is column j+1's plus j. No relaxed amalgamation: its explicit zeros
  // cost the interactive back-substitution more than they save the factorization (measured
  // with CHOLMOD's default rules on the benchmark's meshes).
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
  numChildren = {};
  const int ns = static_cast<int>(this->super.size());
  this->super.push_back(n);
  std::vector<int>& columnSuper = this->columnSuper;
  columnSuper.resize(static_cast<size_t>(n));
  for (int J = 0; J < ns; ++J)
  {
    std::fill(columnSuper.begin() + this->super[J], columnSuper.begin() + this->super[J + 1], J);
  }

  // ---- row structure of each supernode: its columns, A's rows below them, its children's rows
  std::vector<int> childHead(static_cast<size_t>(ns), -1), childNext(static_cast<size_t>(ns), -1);
  for (int J = ns - 1; J >= 0; --J)
  {
    const int p = parent[this->super[J + 1] - 1];
    if (p >= 0)
    {
      const int P = columnSuper[p];
      childNext[J] = childHead[P];
      childHead[P] = J;
    }
  }
  {
    Offset total = 0;
    for (int J = 0; J < ns; ++J)
    {
      total += count[this->super[J]];
    }
    this->rows.clear();
    this->rows.reserve(static_cast<size_t>(total));
  }
  this->rowStart.assign(1, 0);
  std::vector<int> mark(static_cast<size_t>(n), -1);
  for (int J = 0; J < ns; ++J)
  {
    const int f = this->super[J], l = this->super[J + 1];
    for (int c = f; c < l; ++c)
    {
      this->rows.push_back(c);
      mark[c] = J;
    }
    for (int c = f; c < l; ++c)
    {
      for (Offset p = lower.start[c]; p < lower.start[c + 1]; ++p)
      {
        const int i = lower.index[p];
        if (mark[i] != J)
        {
          mark[i] = J;
          this->rows.push_back(i);
        }
      }
    }
    for (int K = childHead[J]; K != -1; K = childNext[K])
    {
      const int sK = this->super[K + 1] - this->super[K];
      for (int p = this->rowStart[K] + sK; p < this->rowStart[K + 1]; ++p)
      {
        const int i = this->rows[p];
        if (mark[i] != J)
        {
          mark[i] = J;
          this->rows.push_back(i);
        }
      }
    }
    std::sort(this->rows.begin() + this->rowStart[J] + (l - f), this->rows.end());
    this->rowStart.push_back(static_cast<int>(this->rows.size()));
  }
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
  const std::vector<int>& columnSuper = this->columnSuper;
  const Csc lower = permuted_lower(A, this->position);
  if (!this->value.get())
  {
    this->value.reset(static_cast<size_t>(this->valueStart.back())); // untouched until used
  }

  // ---- left-looking supernodal Cholesky
  std::vector<int> map(static_cast<size_t>(n));
  std::vector<int> updateHead(static_cast<size_t>(ns), -1), updateNext(static_cast<size_t>(ns), -1);
  std::vector<int> nextRow(static_cast<size_t>(ns), 0); // per finished supernode: its next row to use
  std::vector<double> work;
  this->inverseDiagonal.resize(static_cast<size_t>(n));
  double minPivot = INFINITY, maxPivot = 0.0;
  const kernels::FactorTable& K = kernels::factor_kernels();
  for (int J = 0; J < ns; ++J)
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
    // Updates from every finished supernode D with rows in [f, l).
    for (int D = updateHead[J], nextD; D != -1; D = nextD)
    {
      nextD = updateNext[D];
      const int* rowsD = this->rows.data() + this->rowStart[D];
      const int rD = this->rowStart[D + 1] - this->rowStart[D], sD = this->super[D + 1] - this->super[D];
      const int p1 = nextRow[D];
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
      nextRow[D] = p2;
      if (p2 < rD)
      {
        const int T = columnSuper[rowsD[p2]];
        updateNext[D] = updateHead[T];
        updateHead[T] = D;
      }
    }
    if (!K.cholesky(s, LJ, r))
    {
      this->value.reset();
      return "the matrix is not positive definite";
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
      nextRow[J] = s;
      const int T = columnSuper[rowsJ[s]];
      updateNext[J] = updateHead[T];
      updateHead[T] = J;
    }
  }
  // A singular or indefinite matrix can factor "successfully" with a tiny pivot.
  if (n > 0 && !(minPivot > 1e-14 * maxPivot))
  {
    this->value.reset();
    return "the matrix is singular or indefinite";
  }
  return {};
}

struct SparseSPDSolver::Impl
{
  SupernodalFactor factor;
  // The analyzed pattern (lower triangle, CSC), to check the matrices factorizeNumeric() gets.
  bool analyzed = false;
  Eigen::Index rows = 0;
  LargeVector<Offset> patternStart;
  LargeVector<int> patternIndex;

  void store_pattern(const SparseMatrix& A)
  {
    this->rows = A.rows();
    this->patternStart.assign(1, 0);
    this->patternIndex.clear();
    for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    {
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      {
        if (it.row() >= j)
        {
          this->patternIndex.push_back(static_cast<int>(it.row()));
        }
      }
      this->patternStart.push_back(static_cast<Offset>(this->patternIndex.size()));
    }
  }

  bool has_pattern(const SparseMatrix& A) const
  {
    if (!this->analyzed || A.rows() != this->rows || A.cols() != this->rows)
    {
      return false;
    }
    Offset p = 0;
    for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    {
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      {
        if (it.row() >= j && (p >= this->patternStart[j + 1] || this->patternIndex[p++] != it.row()))
        {
          return false;
        }
      }
      if (p != this->patternStart[j + 1])
      {
        return false;
      }
    }
    return true;
  }

  mutable std::mutex workspaceMutex;
  mutable LargeVector<double> workspace;

  /// Solves for three columns: gather(i, y) fills the 4 doubles of original row i (three
  /// values and a zero), scatter(i, y) takes the solution's.
  template<typename Gather, typename Scatter>
  void solve_in_pivot_order(const Gather& gather, const Scatter& scatter) const
  {
    const Eigen::Index n = this->factor.size;
    // The workspace is reused between calls (no page faults on an interactive update); a
    // concurrent caller on the same solver gets its own.
    std::unique_lock<std::mutex> lock(this->workspaceMutex, std::try_to_lock);
    LargeVector<double> own;
    LargeVector<double>& work = lock.owns_lock() ? this->workspace : own;
    work.resize(static_cast<size_t>(4 * n + 4 * this->factor.maxRows));
    double* y = work.data();
    const int* order = this->factor.order.data();
    for (Eigen::Index k = 0; k < n; ++k)
    {
      gather(order[k], y + 4 * k);
    }
    const SupernodalFactor& F = this->factor;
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
#ifdef MDCORE_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholmod;
#endif
};

SparseSPDSolver::Backend SparseSPDSolver::default_backend()
{
  return DefaultBackend.load();
}

bool SparseSPDSolver::set_default_backend(Backend backend)
{
  if (!available(backend))
  {
    return false;
  }
  DefaultBackend.store(backend);
  return true;
}

SparseSPDSolver::SparseSPDSolver(Backend backend)
  : P(new Impl)
  , Kind(backend)
{
}
SparseSPDSolver::~SparseSPDSolver() = default;
SparseSPDSolver::SparseSPDSolver(SparseSPDSolver&&) noexcept = default;
SparseSPDSolver& SparseSPDSolver::operator=(SparseSPDSolver&&) noexcept = default;

bool SparseSPDSolver::available(Backend backend)
{
#ifdef MDCORE_HAVE_CHOLMOD
  (void)backend;
  return true;
#else
  return backend == Backend::Builtin;
#endif
}

bool SparseSPDSolver::analyzePattern(const SparseMatrix& Ain)
{
  this->Error.clear();
  this->Size = 0;
  this->P->analyzed = false;
  if (Ain.rows() != Ain.cols())
  {
    this->Error = "the matrix is not square";
    return false;
  }
  SparseMatrix storage;
  const SparseMatrix& A = compressed(Ain, storage);
  if (this->Kind == Backend::Cholmod)
  {
#ifdef MDCORE_HAVE_CHOLMOD
    this->P->cholmod.analyzePattern(A);
#else
    this->Error = "this build has no CHOLMOD";
    return false;
#endif
  }
  else
  {
    this->P->factor.analyze(A);
  }
  this->P->store_pattern(A);
  this->P->analyzed = true;
  ++this->Analyses;
  return true;
}

bool SparseSPDSolver::factorizeNumeric(const SparseMatrix& Ain)
{
  this->Error.clear();
  this->Size = 0;
  SparseMatrix storage;
  const SparseMatrix& A = compressed(Ain, storage);
  if (!this->P->has_pattern(A))
  {
    this->Error = this->P->analyzed ? "the matrix does not have the analyzed sparsity pattern"
                                    : "no symbolic analysis (analyzePattern) before the numeric factorization";
    return false;
  }
  if (this->Kind == Backend::Cholmod)
  {
#ifdef MDCORE_HAVE_CHOLMOD
    this->P->cholmod.factorize(A);
    if (this->P->cholmod.info() != Eigen::Success)
    {
      this->Error = "CHOLMOD factorization failed: the matrix is not positive definite";
      return false;
    }
#endif
  }
  else if (const std::string why = this->P->factor.numeric(A); !why.empty())
  {
    this->Error = "Cholesky factorization failed: " + why;
    return false;
  }
  this->Size = A.rows();
  ++this->NumericFactorizations;
  return true;
}

bool SparseSPDSolver::factorize(const SparseMatrix& A)
{
  return this->analyzePattern(A) && this->factorizeNumeric(A);
}

Eigen::Index SparseSPDSolver::factorNonZeros() const
{
#ifdef MDCORE_HAVE_CHOLMOD
  if (this->Kind == Backend::Cholmod)
  {
    return static_cast<Eigen::Index>(this->P->cholmod.cholmod().lnz);
  }
#endif
  // Stored entries of the lower trapezoids of the supernodal blocks.
  const SupernodalFactor& F = this->P->factor;
  Eigen::Index total = 0;
  for (size_t J = 0; J + 1 < F.super.size(); ++J)
  {
    const Eigen::Index s = F.super[J + 1] - F.super[J], r = F.rowStart[J + 1] - F.rowStart[J];
    total += s * r - s * (s - 1) / 2;
  }
  return total;
}

void SparseSPDSolver::solve3(Eigen::Ref<Points> B) const
{
#ifdef MDCORE_HAVE_CHOLMOD
  if (this->Kind == Backend::Cholmod)
  {
    Eigen::MatrixX3d x = this->P->cholmod.solve(Eigen::MatrixX3d(B));
    B = x;
    return;
  }
#endif
  const Eigen::Index stride = B.outerStride();
  double* b = B.data();
  this->P->solve_in_pivot_order(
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

void SparseSPDSolver::solve(Eigen::MatrixXd& B) const
{
#ifdef MDCORE_HAVE_CHOLMOD
  if (this->Kind == Backend::Cholmod)
  {
    Eigen::MatrixXd x = this->P->cholmod.solve(B);
    B = x;
    return;
  }
#endif
  for (Eigen::Index c = 0; c < B.cols(); c += 3)
  {
    const Eigen::Index count = std::min<Eigen::Index>(3, B.cols() - c);
    this->P->solve_in_pivot_order(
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
} // namespace mdcore
