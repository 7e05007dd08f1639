// The exact pass of the weld: groups of identical points against a sort-based reference.
#include "IdenticalPoints.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <random>

using namespace mdcore;

namespace
{
/// Reference grouping by an ordered map on the coordinates (+0 and -0 as one key).
template<typename Scalar>
void reference_groups(const std::vector<Scalar>& xyz, std::vector<int>& group, std::vector<long long>& first)
{
  std::map<std::array<double, 3>, int> groupOf;
  const long long n = static_cast<long long>(xyz.size() / 3);
  group.assign(static_cast<size_t>(n), -1);
  first.clear();
  for (long long p = 0; p < n; ++p)
  {
    std::array<double, 3> key;
    for (int c = 0; c < 3; ++c)
    {
      key[c] = xyz[3 * p + c] == 0 ? 0.0 : static_cast<double>(xyz[3 * p + c]);
    }
    const auto inserted = groupOf.emplace(key, static_cast<int>(first.size()));
    if (inserted.second)
    {
      first.push_back(p);
    }
    group[p] = inserted.first->second;
  }
}

/// n points drawn from `positions` distinct random positions (a soup-like multiplicity).
template<typename Scalar>
std::vector<Scalar> random_points(long long n, int positions, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Scalar> pool(3 * static_cast<size_t>(positions));
  for (Scalar& v : pool)
  {
    v = static_cast<Scalar>(u(rng));
  }
  std::uniform_int_distribution<int> pick(0, positions - 1);
  std::vector<Scalar> xyz(3 * static_cast<size_t>(n));
  for (long long p = 0; p < n; ++p)
  {
    std::copy_n(pool.begin() + 3 * pick(rng), 3, xyz.begin() + 3 * p);
  }
  return xyz;
}

template<typename Scalar>
void expect_reference(const std::vector<Scalar>& xyz)
{
  LargeVector<int> group;
  std::vector<int> expectedGroup;
  std::vector<long long> first, expectedFirst;
  group_identical_points(xyz.data(), static_cast<long long>(xyz.size() / 3), group, first);
  reference_groups(xyz, expectedGroup, expectedFirst);
  EXPECT_EQ(std::vector<int>(group.begin(), group.end()), expectedGroup);
  EXPECT_EQ(first, expectedFirst);
}
} // namespace

TEST(IdenticalPoints, SoupLikeMultiplicityMatchesTheReference)
{
  expect_reference(random_points<double>(60000, 10000, 1)); // about 6 points per position
  expect_reference(random_points<float>(60000, 10000, 2));
}

TEST(IdenticalPoints, AllDistinctPointsGrowTheTable)
{
  // The table starts at n / 4 groups: all-distinct points make it double several times.
  std::vector<double> xyz;
  for (int p = 0; p < 50000; ++p)
  {
    xyz.insert(xyz.end(), { 0.25 * p, -1.0 * p, 3.0 });
  }
  LargeVector<int> group;
  std::vector<long long> first;
  group_identical_points(xyz.data(), 50000, group, first);
  ASSERT_EQ(first.size(), 50000u);
  for (int p = 0; p < 50000; ++p)
  {
    ASSERT_EQ(group[p], p);
    ASSERT_EQ(first[p], p);
  }
}

TEST(IdenticalPoints, SignedZerosAreOnePointAndNearbyPointsAreNot)
{
  const std::vector<double> xyz = { 0.0,
    -0.0,
    1.0,
    /**/ -0.0,
    0.0,
    1.0,
    /**/ 0.0,
    0.0,
    1.0 + 1e-16 * 2.3,
    /**/ 0.0,
    0.0,
    std::nextafter(1.0, 2.0),
    /**/ 0.0,
    0.0,
    1.0 };
  LargeVector<int> group;
  std::vector<long long> first;
  group_identical_points(xyz.data(), 5, group, first);
  // 1 + 2.3e-16 rounds to 1 + 2^-52 (the next double), which is point 3's value.
  EXPECT_EQ(std::vector<int>(group.begin(), group.end()), (std::vector<int>{ 0, 0, 1, 1, 0 }));
  EXPECT_EQ(first, (std::vector<long long>{ 0, 2 }));
}

TEST(IdenticalPoints, EmptyAndSinglePoint)
{
  LargeVector<int> group = { 7 };
  std::vector<long long> first = { 7 };
  group_identical_points<double>(nullptr, 0, group, first);
  EXPECT_TRUE(group.empty());
  EXPECT_TRUE(first.empty());
  const double one[3] = { 1, 2, 3 };
  group_identical_points(one, 1, group, first);
  EXPECT_EQ(std::vector<int>(group.begin(), group.end()), (std::vector<int>{ 0 }));
  EXPECT_EQ(first, (std::vector<long long>{ 0 }));
}
