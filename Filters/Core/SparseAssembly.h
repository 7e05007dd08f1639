// Direct assembly of the lower triangle of a symmetric sparse matrix (no triplet list).
//
// Eigen's setFromTriplets needs 16 bytes per contribution plus a transposed copy; for the
// deformer's systems (6 contributions per face) that is several times the matrix itself, and
// on a machine with expensive page faults the memory alone costs more than the assembly. This
// builds the compressed pattern from the pairs first (4 bytes per contribution), then adds the
// values in place, in the order they are given (so duplicates sum in the same order as with
// setFromTriplets).
#pragma once

#include "LargeBuffer.h"
#include "MeshTypes.h"

#include <algorithm>

namespace mdcore
{
/// n: order. forEachPair(emit) calls emit(i, j) for every off-diagonal structural entry
/// i > j (duplicates allowed); forEachValue(add) calls add(i, j, v) with i >= j for every
/// contribution (each (i, j), i > j, must have been emitted; the diagonal is always present).
/// Returns the compressed lower triangle, diagonal first in each column, rows sorted.
template<typename PairLoop, typename ValueLoop>
SparseMatrix assemble_lower(int n, PairLoop&& forEachPair, ValueLoop&& forEachValue)
{
  // Pattern: column j's rows i > j, with duplicates, as CSC.
  LargeVector<int> start(static_cast<size_t>(n) + 1, 0);
  forEachPair([&](int, int j) { ++start[j + 1]; });
  for (int j = 0; j < n; ++j)
  {
    start[j + 1] += start[j];
  }
  LargeVector<int> rows(static_cast<size_t>(start[n]));
  {
    LargeVector<int> fill(start.begin(), start.end() - 1);
    forEachPair([&](int i, int j) { rows[fill[j]++] = i; });
  }
  // Sort and deduplicate each column in place; count the final entries (plus the diagonal).
  LargeVector<int> length(static_cast<size_t>(n));
  Eigen::Index total = 0;
  for (int j = 0; j < n; ++j)
  {
    int* first = rows.data() + start[j];
    int* last = rows.data() + start[j + 1];
    std::sort(first, last);
    length[j] = static_cast<int>(std::unique(first, last) - first);
    total += 1 + length[j];
  }
  SparseMatrix A(n, n);
  A.resizeNonZeros(total); // compressed, uninitialized storage
  advise_huge_pages(A.valuePtr(), sizeof(double) * static_cast<size_t>(total));
  advise_huge_pages(A.innerIndexPtr(), sizeof(int) * static_cast<size_t>(total));
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  double* value = A.valuePtr();
  outer[0] = 0;
  for (int j = 0; j < n; ++j)
  {
    int* column = inner + outer[j];
    column[0] = j;
    std::copy(rows.data() + start[j], rows.data() + start[j] + length[j], column + 1);
    outer[j + 1] = outer[j] + 1 + length[j];
  }
  rows = {};
  std::fill(value, value + total, 0.0);
  forEachValue(
    [&](int i, int j, double v)
    {
      const int* first = inner + outer[j];
      const int* last = inner + outer[j + 1];
      const int* at = first;
      if (last - first <= 16)
      {
        while (at != last && *at != i)
        {
          ++at;
        }
      }
      else
      {
        at = i == j ? first : std::lower_bound(first + 1, last, i);
      }
      if (at != last && *at == i) // always, by the contract
      {
        value[at - inner] += v;
      }
    });
  return A;
}
} // namespace mdcore
