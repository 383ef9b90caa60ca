// Command-line helpers shared by pbvr's programs (pbvr-render, pbvr-convert,
// the benchmarks): strict number parsing, splitting, one-line errors.
#pragma once

#include <algorithm>
#include <charconv>
#include <iostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace pbvr::tools {

/// True when the whole of `text` parses as a `Number` (no sign games, no
/// trailing text).
template <typename Number>
bool parseWhole(std::string_view text, Number& value) {
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc{} && ptr == end;
}

/// `text` cut at every `separator` (an empty text gives one empty part).
inline std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end - begin));
    if (end == std::string_view::npos) return parts;
    begin = end + 1;
  }
}

/// Scripts read stderr line by line: one failure, one line, "TOOL: error: ...".
inline void reportError(std::string_view tool, std::string message) {
  std::replace_if(
      message.begin(), message.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  std::cerr << tool << ": error: " << message << std::endl;
}

}  // namespace pbvr::tools
