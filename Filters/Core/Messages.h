// One way to print numbers and id lists in the core's messages.
#pragma once

#include <charconv>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace mdcore
{
namespace detail
{
/// Doubles in the shortest form that reads back to the same value ("0.1", "1e-06",
/// "0.30000000000000004"): exact, and as short as the number allows.
inline void append(std::string& out, double value)
{
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  out.append(text, end);
}
inline void append(std::string& out, float value)
{
  append(out, static_cast<double>(value));
}
inline void append(std::string& out, const char* text)
{
  out += text ? text : "(null)"; // a missing name must not end the message (or the program)
}
inline void append(std::string& out, char* text)
{
  append(out, static_cast<const char*>(text));
}
inline void append(std::string& out, const std::string& text)
{
  out += text;
}
template<typename Part>
void append(std::string& out, const Part& part)
{
  std::ostringstream s;
  s << part;
  out += s.str();
}
} // namespace detail

/// The one message formatter of the project (core and filters): the parts one after the
/// other, doubles as detail::append prints them.
template<typename... Parts>
std::string cat(const Parts&... parts)
{
  std::string out;
  (detail::append(out, parts), ...);
  return out;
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
