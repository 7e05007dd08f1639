// Union-find over integer ids stored in a parent array (path halving).
#pragma once

#include <vector>

namespace mdcore
{
/// Root of x's set; parent[i] == i marks a root. Halves the path on the way.
inline int find_root(std::vector<int>& parent, int x)
{
  while (parent[x] != x)
  {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}
} // namespace mdcore
