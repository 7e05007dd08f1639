// Fill-reducing orderings of a sparse symmetric matrix and its symbolic analysis, for the
// built-in supernodal Cholesky backend: minimum degree, nested dissection, the choice between
// them, and the postordered elimination tree with the column counts of the factor.
#pragma once

#include "LargeBuffer.h"
#include "MeshTypes.h"

#include <vector>

namespace mdcore
{
namespace ordering
{
/// From this order on, nested dissection competes with minimum degree (the one whose
/// factorization needs fewer operations wins); from the second on, minimum degree is no longer
/// tried (on the benchmark's meshes it then needs 2 to 3 times the work).
constexpr int NestedDissectionThreshold = 20000;
constexpr int NestedDissectionOnlyThreshold = 150000;
/// Pieces of at most this many vertices are ordered by minimum degree.
constexpr int NestedDissectionLeafSize = 256;

/// Adjacency lists (both directions, no diagonal) of a symmetric sparsity pattern: the
/// neighbours of v are adjacent[start[v] .. start[v + 1]).
struct Graph
{
  int n = 0;
  LargeVector<int> start, adjacent;
};

/// The graph of the symmetric matrix whose lower triangle is A (compressed).
Graph symmetric_graph(const SparseMatrix& A);

/// Approximate minimum degree ordering of the graph (n, start, adjacent) given as in Graph:
/// order[k] = vertex eliminated k-th. Returns the factorization's multiply-subtract pairs, or
/// -1 if the implementation does not count them. This build's choice: SuiteSparse's AMD when
/// it has CHOLMOD (MinimumDegreeSuiteSparse.cxx), else Eigen's (MinimumDegreeEigen.cxx).
double minimum_degree(int n, const int* start, const int* adjacent, int* order);

/// The same with Eigen's port of CSparse's AMD; returns -1.
double eigen_minimum_degree(int n, const int* start, const int* adjacent, int* order);

/// Nested dissection for the large, mesh-like graphs of the deformer (a surface's dual graph or
/// its vertex graph), where minimum degree alone leaves two to three times the factorization
/// work. Pieces of at most leafSize vertices are ordered by minimum_degree(). Returns order:
/// order[k] = vertex eliminated k-th (NestedDissection.cxx).
std::vector<int> nested_dissection(const Graph& G, int leafSize);

/// An elimination order with its postordered elimination tree and the column counts of L.
struct Symbolic
{
  std::vector<int> order;    ///< order[k]: original index of pivot k (postordered)
  std::vector<int> position; ///< inverse of order
  std::vector<int> parent;   ///< elimination tree in pivot numbering (-1: a root)
  std::vector<int> count;    ///< column counts of L, diagonal included
  double flops = 0.0;        ///< multiply-subtract pairs of the factorization
};

/// Symbolic analysis of P A P^T for order (G: the graph of A): the same fill, renumbered by a
/// postorder of the elimination tree so that subtrees are contiguous.
Symbolic symbolic_analysis(const Graph& G, std::vector<int> order);

/// Fill-reducing ordering and symbolic analysis of the symmetric matrix whose lower triangle is
/// A (compressed). Minimum degree below NestedDissectionThreshold; from there on also nested
/// dissection, and the one whose factorization needs fewer operations wins (minimum degree's
/// work grows faster on large meshes, but on some shapes of medium size it is the better one);
/// from NestedDissectionOnlyThreshold on, nested dissection alone.
Symbolic fill_reducing_analysis(const SparseMatrix& A);
} // namespace ordering
} // namespace mdcore
