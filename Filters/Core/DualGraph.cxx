#include "DualGraph.h"

#include <algorithm>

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
  const int m = static_cast<int>(F.rows());
  std::vector<char> open(static_cast<size_t>(numPoints), 0);
  const auto proper = [&](int f) { return F(f, 0) != F(f, 1) && F(f, 1) != F(f, 2) && F(f, 0) != F(f, 2); };
  // The two other corners of each proper face around each point (CSR): an edge (p, q) is closed
  // when q appears exactly twice around p.
  std::vector<int> start(static_cast<size_t>(numPoints) + 1, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (proper(f))
      {
        start[F(f, c) + 1] += 2;
      }
      else
      {
        open[F(f, c)] = 1;
      }
    }
  }
  for (int p = 0; p < numPoints; ++p)
  {
    start[p + 1] += start[p];
  }
  std::vector<int> around(static_cast<size_t>(start[numPoints]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; proper(f) && c < 3; ++c)
    {
      const int p = F(f, c);
      around[fill[p]++] = F(f, (c + 1) % 3);
      around[fill[p]++] = F(f, (c + 2) % 3);
    }
  }
  for (int p = 0; p < numPoints; ++p)
  {
    int* first = around.data() + start[p];
    int* last = around.data() + start[p + 1];
    std::sort(first, last);
    for (int* run = first; run != last && !open[p];)
    {
      int* end = std::upper_bound(run, last, *run);
      open[p] = end - run != 2;
      run = end;
    }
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
