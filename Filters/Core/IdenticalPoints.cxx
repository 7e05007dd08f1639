#include "IdenticalPoints.h"

#include "Hash.h"

#include <algorithm>
#include <cstring>

namespace mdcore
{
namespace
{
/// The bits of a coordinate, with -0 read as +0 so that equal values hash alike.
template<typename Scalar>
std::uint64_t coordinate_bits(Scalar value)
{
  const double v = value == 0 ? 0.0 : static_cast<double>(value);
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

template<typename Scalar>
std::uint64_t point_hash(const Scalar* x)
{
  return mix64(coordinate_bits(x[0]) ^ mix64(coordinate_bits(x[1]) ^ mix64(coordinate_bits(x[2]))));
}

template<typename Scalar>
bool same_point(const Scalar* a, const Scalar* b)
{
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/// Linear-probing table of group ids (-1: empty slot) over the groups' first points; its
/// size is a power of two kept at least twice the number of groups.
template<typename Scalar>
class GroupTable
{
public:
  GroupTable(const Scalar* xyz, long long expectedGroups)
    : Xyz(xyz)
  {
    std::size_t size = 16;
    while (size < 2 * static_cast<std::size_t>(expectedGroups))
    {
      size *= 2;
    }
    this->Slots.assign(size, -1);
  }

  /// Fetches the slot of a point with this hash into the cache, and the first point of the
  /// group it holds (the table and the points are far larger than the caches: the exact pass
  /// waits on memory, and a point inserted a few steps later no longer does).
  void prefetch(std::uint64_t hash, const std::vector<long long>& firstPoint) const
  {
    const int group = this->Slots[hash & (this->Slots.size() - 1)];
    if (group >= 0)
    {
      __builtin_prefetch(this->Xyz + 3 * firstPoint[group]);
    }
  }
  void prefetch_slot(std::uint64_t hash) const
  {
    __builtin_prefetch(this->Slots.data() + (hash & (this->Slots.size() - 1)));
  }

  /// The group of point p (its hash given): an existing group at the same position, or a new one.
  int insert(long long p, std::uint64_t hash, std::vector<long long>& firstPoint)
  {
    const Scalar* x = this->Xyz + 3 * p;
    const std::size_t mask = this->Slots.size() - 1;
    for (std::size_t slot = hash & mask;; slot = (slot + 1) & mask)
    {
      const int group = this->Slots[slot];
      if (group < 0)
      {
        this->Slots[slot] = static_cast<int>(firstPoint.size());
        firstPoint.push_back(p);
        if (2 * firstPoint.size() > this->Slots.size())
        {
          this->grow(firstPoint);
        }
        return static_cast<int>(firstPoint.size()) - 1;
      }
      if (same_point(this->Xyz + 3 * firstPoint[group], x))
      {
        return group;
      }
    }
  }

private:
  void grow(const std::vector<long long>& firstPoint)
  {
    this->Slots.assign(2 * this->Slots.size(), -1);
    const std::size_t mask = this->Slots.size() - 1;
    for (std::size_t group = 0; group < firstPoint.size(); ++group)
    {
      std::size_t slot = point_hash(this->Xyz + 3 * firstPoint[group]) & mask;
      while (this->Slots[slot] >= 0)
      {
        slot = (slot + 1) & mask;
      }
      this->Slots[slot] = static_cast<int>(group);
    }
  }

  const Scalar* Xyz;
  LargeVector<int> Slots;
};
} // namespace

template<typename Scalar>
void group_identical_points(const Scalar* xyz,
  long long n,
  LargeVector<int>& groupOfPoint,
  std::vector<long long>& firstPoint)
{
  groupOfPoint.resize(static_cast<std::size_t>(n));
  firstPoint.clear();
  // Sized for a few points per position (soups, textured OBJ files); it doubles as needed.
  GroupTable<Scalar> table(xyz, std::max(n / 4, 1LL));
  // Software pipeline: the slot of point p + 16 and the group point of p + 8 are fetched while
  // p is inserted (hashes kept in a ring of 16).
  constexpr long long Ahead = 16, Half = 8;
  std::uint64_t ring[Ahead];
  for (long long p = 0; p < std::min(n, Ahead); ++p)
  {
    ring[p] = point_hash(xyz + 3 * p);
    table.prefetch_slot(ring[p]);
  }
  for (long long p = 0; p < n; ++p)
  {
    if (p + Half < n)
    {
      table.prefetch(ring[(p + Half) % Ahead], firstPoint);
    }
    const std::uint64_t hash = ring[p % Ahead];
    if (p + Ahead < n)
    {
      ring[p % Ahead] = point_hash(xyz + 3 * (p + Ahead));
      table.prefetch_slot(ring[p % Ahead]);
    }
    groupOfPoint[static_cast<std::size_t>(p)] = table.insert(p, hash, firstPoint);
  }
}

template void group_identical_points<float>(const float*, long long, LargeVector<int>&, std::vector<long long>&);
template void group_identical_points<double>(const double*, long long, LargeVector<int>&, std::vector<long long>&);
} // namespace mdcore
