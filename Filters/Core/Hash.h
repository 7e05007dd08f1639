// The 64-bit integer mix shared by the weld's hash tables (IdenticalPoints, DualGraph).
#pragma once

#include <cstdint>

namespace mdcore
{
/// The 64-bit finalizer of MurmurHash3: a bijection in which every input bit reaches every
/// output bit, and mix64(0) = 0.
inline std::uint64_t mix64(std::uint64_t h)
{
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}
} // namespace mdcore
