// The built-in backend's supernodal Cholesky factor (private to the core: used by
// SolverBackendBuiltin.cxx, defined in SupernodalFactor.cxx).
#pragma once

#include "LargeBuffer.h"
#include "SparseSPDSolver.h"
#include "SupernodalKernels.h"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace mdcore
{
namespace supernodal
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
Csc permuted_lower(const SparseMatrix& A, const std::vector<int>& position);

/// The left-looking factorization's pending updates: a finished supernode D whose rows below
/// its columns are not all used yet waits, from row nextRow[D] on, in the list (head, next) of
/// the supernode that row belongs to.
/// next and nextRow are indexed by the finished supernode D, so subtree tasks can share them
/// (each writes its own supernodes' entries); each task has its own head.
struct PendingUpdates
{
  std::vector<int> head;
  int* next;
  int* nextRow;

  PendingUpdates(int ns, int* nextOf, int* nextRowOf)
    : head(static_cast<size_t>(ns), -1)
    , next(nextOf)
    , nextRow(nextRowOf)
  {
  }
  void push(int D, int target)
  {
    this->next[D] = this->head[target];
    this->head[target] = D;
  }
  /// push(D, target) now, or appended to `later` (non-null) for the caller to push in order:
  /// top supernodes factored concurrently must not push onto a shared list.
  void push(int D, int target, std::vector<std::pair<int, int>>* later)
  {
    if (later)
    {
      later->emplace_back(D, target);
    }
    else
    {
      this->push(D, target);
    }
  }
};

/// Independent subtrees of the supernodal elimination tree, for the threads (Parallel.h): the
/// factorization and the solves run each subtree as one task, then the rest (the "top": every
/// ancestor of a subtree, the separators of nested dissection) level by level, the supernodes
/// of a level concurrently and each one's rows in chunks. Chosen from the
/// pattern alone by splitting the heaviest subtree until each holds at most 1/32 of the work,
/// so the same split serves every thread count (results agree bitwise between 2 and more
/// threads).
struct TreeSplit
{
  std::vector<int> first, last; ///< subtree t: supernodes [first[t], last[t]] (postorder; last: its root)
  std::vector<int> top;         ///< the other supernodes, increasing
  /// The top by levels: level l is byLevel[levelStart[l]..levelStart[l+1]), increasing; a
  /// supernode's top descendants are all on lower levels, so one level's are independent.
  std::vector<int> levelStart, byLevel;
  int numTopColumns = 0;
  std::vector<int> topColumn; ///< slot -> column of the top supernodes, increasing
  /// rows, except that subtree t's rows in the top are n + t numTopColumns + slot: its forward
  /// updates of the top go to a buffer of its own, added to y in subtree order afterwards; the
  /// same for the i-th supernode of a top level of several, with buffer i, its rows below its
  /// diagonal block.
  LargeVector<int> forwardRows;
  TreeSplitShares shares;

  bool empty() const { return this->first.size() < 2; }
  int level_size(int l) const { return this->levelStart[l + 1] - this->levelStart[l]; }
  /// Whether the solves run level l's supernodes concurrently, each with a buffer of a subtree
  /// (always when it has several: each has a child on the level below, the first level's a
  /// subtree).
  bool concurrent_level(int l) const
  {
    return this->level_size(l) > 1 && this->level_size(l) <= static_cast<int>(this->first.size());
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
  std::vector<int> superParent; ///< parent supernode, -1 for a root
  TreeSplit split;

  /// Ordering and supernodal structure of the lower triangle A (compressed).
  void analyze(const SparseMatrix& A);
  /// Returns an empty string or why the factorization failed. A: compressed, with the pattern
  /// analyze() saw.
  std::string numeric(const SparseMatrix& A);
  /// Where supernode J's rows below its diagonal block start in rows.
  int below_diagonal(int J) const { return this->rowStart[J] + this->super[J + 1] - this->super[J]; }
  /// Stored entries of the lower trapezoids of the supernodal blocks.
  Eigen::Index stored_entries() const;

private:
  void find_supernodes(const std::vector<int>& parent, const std::vector<int>& count);
  void find_rows(const Csc& lower, const std::vector<int>& parent, const std::vector<int>& count);
  void lay_out_values();
  void split_tree();
  void assign_top_slots();
  /// Assembles, updates and factors the supernodes J of one subtree [first, last] (or the
  /// whole factor). pending: the lists, map: n scratch (uninitialized: a supernode's rows are
  /// written before they are read). false if a pivot block fails.
  bool factor_range(int first,
    int last,
    const Csc& lower,
    const kernels::FactorTable& K,
    PendingUpdates& pending,
    int* map,
    double& minPivot,
    double& maxPivot);
  void assemble(int J, const Csc& lower, int* map);
  void update(int J,
    int D,
    const kernels::FactorTable& K,
    const int* map,
    PendingUpdates& pending,
    std::vector<double>& work);
  /// later: see PendingUpdates::push.
  bool factor_block(int J,
    const kernels::FactorTable& K,
    PendingUpdates& pending,
    double& minPivot,
    double& maxPivot,
    bool rowsInParallel = false,
    std::vector<std::pair<int, int>>* later = nullptr);
  /// The supernodes of top level `level` (TreeSplit), concurrently; their pushes onto the
  /// pending lists follow in the level's order, so the lists do not depend on the schedule.
  bool factor_top_level(int level,
    const Csc& lower,
    const kernels::FactorTable& K,
    PendingUpdates& pending,
    int* map,
    double& minPivot,
    double& maxPivot);
  /// factor_range of one top supernode with its block's rows cut into fixed chunks (Parallel.h):
  /// each chunk applies every pending update (in list order) to its own rows, then the rows
  /// below the diagonal block are solved by chunks too. The pending lists move on after.
  bool factor_top(int J,
    const Csc& lower,
    const kernels::FactorTable& K,
    PendingUpdates& pending,
    int* map,
    double& minPivot,
    double& maxPivot,
    std::vector<std::pair<int, int>>* later);
};
} // namespace supernodal
} // namespace mdcore
