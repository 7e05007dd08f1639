#include "DualGraph.h"

#include "Hash.h"
#include "LargeBuffer.h"

#include <algorithm>
#include <cstdint>

namespace mdcore
{
std::vector<DualEdge> dual_edges(const Faces& F, int numPoints)
{
  const int m = static_cast<int>(F.rows());
  // Bucket the 3m half-edges by their smaller point id (CSR), so grouping is linear time.
  std::vector<int> start(static_cast<size_t>(numPoints) + 1, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      ++start[std::min(F(f, c), F(f, (c + 1) % 3)) + 1];
    }
  }
  for (int p = 0; p < numPoints; ++p)
  {
    start[p + 1] += start[p];
  }
  struct HalfEdge
  {
    int other; // the larger point id
    int face;
    int slot;
  };
  std::vector<HalfEdge> bucket(static_cast<size_t>(3) * m);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      bucket[fill[std::min(a, b)]++] = { std::max(a, b), f, c };
    }
  }
  std::vector<DualEdge> duals;
  duals.reserve(static_cast<size_t>(3) * m / 2);
  for (int p = 0; p < numPoints; ++p)
  {
    auto first = bucket.begin() + start[p], last = bucket.begin() + start[p + 1];
    std::sort(first,
      last,
      [](const HalfEdge& x, const HalfEdge& y) { return x.other != y.other ? x.other < y.other : x.face < y.face; });
    for (auto g = first; g != last;)
    {
      auto gEnd = g;
      while (gEnd != last && gEnd->other == g->other)
      {
        ++gEnd;
      }
      for (auto i = g; i != gEnd; ++i)
      {
        for (auto j = i + 1; j != gEnd; ++j)
        {
          if (i->face == j->face)
          {
            continue; // a face that uses an edge twice is degenerate; no self pair
          }
          duals.push_back({ { i->face, j->face }, { i->slot, j->slot }, { p, g->other } });
        }
      }
      g = gEnd;
    }
  }
  return duals;
}

std::vector<char> open_edge_points(const Faces& F, int numPoints)
{
  // Around each point, XOR a hash of the far end of each of its edges in each face: a neighbour
  // met an even number of times cancels. One word per point instead of a list of neighbours
  // (the weld's cold cost is mostly first-touch memory). mix64 is a bijection with mix(0) = 0, so
  // one or two odd neighbours (a boundary point of a surface) never cancel; three or more would
  // need their 64-bit hashes to XOR to zero.
  const auto hash = [](int q) { return mix64(static_cast<std::uint64_t>(q) + 1); };
  LargeVector<std::uint64_t> odd(static_cast<size_t>(numPoints), 0);
  std::vector<char> open(static_cast<size_t>(numPoints), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c)
    {
      open[a] = open[b] = open[c] = 1;
      continue;
    }
    const std::uint64_t ha = hash(a), hb = hash(b), hc = hash(c);
    odd[a] ^= hb ^ hc;
    odd[b] ^= ha ^ hc;
    odd[c] ^= ha ^ hb;
  }
  for (int p = 0; p < numPoints; ++p)
  {
    open[p] |= odd[p] != 0 ? 1 : 0;
  }
  return open;
}

Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> dual_edge_count_per_slot(const std::vector<DualEdge>& duals,
  int numFaces)
{
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> count =
    Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(numFaces, 3);
  for (const DualEdge& e : duals)
  {
    ++count(e.face[0], e.slot[0]);
    ++count(e.face[1], e.slot[1]);
  }
  return count;
}
} // namespace mdcore
