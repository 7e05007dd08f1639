// One way to print numbers and id lists in the core's messages.
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace mdcore
{
/// The parts streamed one after the other; doubles with 17 significant digits (round trip).
template<typename... Parts>
std::string cat(const Parts&... parts)
{
  std::ostringstream s;
  s.precision(17);
  (s << ... << parts);
  return s.str();
}

/// "3, 8, 9" for the first ids of `total` (ids holds at most the first five); " ..." when
/// there are more than it lists.
inline std::string id_list(const std::vector<long long>& ids, std::size_t total)
{
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    s << (i ? ", " : "") << ids[i];
  }
  if (total > ids.size())
  {
    s << " ...";
  }
  return s.str();
}

/// Counts the items of one kind of warning and keeps the first five ids, for one summary line.
struct IdSample
{
  static constexpr std::size_t Kept = 5;
  std::size_t count = 0;
  std::vector<long long> first;

  void add(long long id)
  {
    if (this->count++ < Kept)
    {
      this->first.push_back(id);
    }
  }
  bool empty() const { return this->count == 0; }
  std::string ids() const { return id_list(this->first, this->count); }
};
} // namespace mdcore
