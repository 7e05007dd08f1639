#include "Ordering.h"
#include "Parallel.h"

#include <Eigen/OrderingMethods>

#include <algorithm>

namespace mdcore
{
namespace ordering
{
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

double eigen_minimum_degree(int n, const int* start, const int* adjacent, int* order)
{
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

namespace
{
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

/// Elimination tree (Liu) of P A P^T, from the neighbours numbered before each pivot:
/// parent[k] of pivot k = order[k] (-1: a root); position: the inverse of order.
std::vector<int> elimination_tree(const Graph& G, const std::vector<int>& order, const std::vector<int>& position)
{
  const int n = G.n;
  std::vector<int> parent(static_cast<size_t>(n), -1), ancestor(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k)
  {
    const int v = order[k];
    for (int p = G.start[v]; p < G.start[v + 1]; ++p)
    {
      for (int i = position[G.adjacent[p]]; i < k && i != -1;)
      {
        const int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1)
        {
          parent[i] = k;
        }
        i = next;
      }
    }
  }
  return parent;
}

/// S.count and S.flops from S.order, S.position and S.parent: row k of L is the union of the
/// elimination tree's paths from each earlier neighbour up to k.
void column_counts(const Graph& G, Symbolic& S)
{
  const int n = G.n;
  S.count.assign(static_cast<size_t>(n), 1);
  std::vector<int> mark(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k)
  {
    mark[k] = k;
    const int v = S.order[k];
    for (int p = G.start[v]; p < G.start[v + 1]; ++p)
    {
      const int i0 = S.position[G.adjacent[p]];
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
}
} // namespace

Symbolic symbolic_analysis(const Graph& G, std::vector<int> order)
{
  const int n = G.n;
  Symbolic S;
  S.position.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
  {
    S.position[order[k]] = k;
  }
  // Renumber by a postorder of the tree: the fill is the same, subtrees become contiguous.
  const std::vector<int> parent = elimination_tree(G, order, S.position);
  const std::vector<int> post = postorder(parent);
  std::vector<int> postPosition(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
  {
    postPosition[post[k]] = k;
  }
  S.parent.resize(static_cast<size_t>(n));
  S.order.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
  {
    S.parent[k] = parent[post[k]] < 0 ? -1 : postPosition[parent[post[k]]];
    S.order[k] = order[post[k]];
  }
  for (int k = 0; k < n; ++k)
  {
    S.position[S.order[k]] = k;
  }
  column_counts(G, S);
  return S;
}

Symbolic fill_reducing_analysis(const SparseMatrix& A)
{
  const int n = static_cast<int>(A.rows());
  const Graph G = symmetric_graph(A);
  std::vector<int> amdOrder;
  double amdFlops = -1.0;
  const auto orderByMinimumDegree = [&]
  {
    amdOrder.resize(static_cast<size_t>(n));
    amdFlops = minimum_degree(n, G.start.data(), G.adjacent.data(), amdOrder.data());
  };
  if (n < NestedDissectionThreshold)
  {
    orderByMinimumDegree();
    return symbolic_analysis(G, std::move(amdOrder));
  }
  Symbolic nd;
  const auto orderByDissection = [&] { nd = symbolic_analysis(G, nested_dissection(G, NestedDissectionLeafSize)); };
  if (n >= NestedDissectionOnlyThreshold)
  {
    orderByDissection();
    return nd;
  }
  parallel_invoke(orderByMinimumDegree, orderByDissection); // the two candidates are independent
  if (amdFlops < 0.0)                                       // Eigen's AMD: no operation count, so analyze it too
  {
    Symbolic amd = symbolic_analysis(G, std::move(amdOrder));
    return amd.flops < nd.flops ? amd : nd;
  }
  return amdFlops < nd.flops ? symbolic_analysis(G, std::move(amdOrder)) : nd;
}
} // namespace ordering
} // namespace mdcore
