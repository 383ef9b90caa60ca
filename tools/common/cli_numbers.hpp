// Strict number parsing for the command lines: the whole word must parse and
// be finite, else UsageError "bad value 'WORD' for OPTION: expected WHAT".
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "cli_text.hpp"
#include "command_line.hpp"

namespace pbvr::tools {

[[noreturn]] inline void throwBadValue(std::string_view option, std::string_view value,
                                       std::string_view expected) {
  throw UsageError("bad value '" + std::string(value) + "' for " + std::string(option) +
                   ": expected " + std::string(expected));
}

inline double parseDouble(std::string_view option, std::string_view text,
                          std::string_view expected = "a number") {
  double value = 0.0;
  if (!parseWhole(text, value) || !std::isfinite(value)) throwBadValue(option, text, expected);
  return value;
}

inline float parseFloat(std::string_view option, std::string_view text,
                        std::string_view expected = "a number") {
  const double value = parseDouble(option, text, expected);
  if (std::abs(value) > std::numeric_limits<float>::max()) throwBadValue(option, text, expected);
  return static_cast<float>(value);
}

template <typename Integer>
Integer parseInteger(std::string_view option, std::string_view text, std::string_view expected) {
  Integer value = 0;
  if (!parseWhole(text, value)) throwBadValue(option, text, expected);
  return value;
}

/// An integer in [low, high]; the message names the range.
inline int parseIntegerInRange(std::string_view option, std::string_view text, int low, int high) {
  const std::string expected = "an integer in " + std::to_string(low) + ".." + std::to_string(high);
  const int value = parseInteger<int>(option, text, expected);
  if (value < low || value > high) throwBadValue(option, text, expected);
  return value;
}

/// `count` numbers separated by `separator`; a bad part is reported with the whole value.
inline std::vector<double> parseNumberList(std::string_view option, std::string_view text,
                                           std::size_t count, std::string_view expected,
                                           char separator = ',') {
  const std::vector<std::string_view> parts = split(text, separator);
  if (parts.size() != count) throwBadValue(option, text, expected);
  std::vector<double> values;
  for (const std::string_view part : parts) {
    double value = 0.0;
    if (!parseWhole(part, value) || !std::isfinite(value)) throwBadValue(option, text, expected);
    values.push_back(value);
  }
  return values;
}

/// A particle count: "6000000", "6e6", "6M", "1.5G" (k, M, G are powers of 1000).
inline std::uint64_t parseCount(std::string_view option, std::string_view text) {
  constexpr std::string_view kExpected = "a positive whole number such as 6000000, 6e6 or 6M";
  std::uint64_t count = 0;
  if (parseWhole(text, count)) {
    if (count == 0) throwBadValue(option, text, kExpected);
    return count;
  }
  // The suffix becomes a decimal exponent before parsing, so "1.1k" is exactly
  // 1100 rather than 1.1 * 1000 rounded in binary.
  std::string number(text);
  if (!number.empty()) {
    const char suffix = number.back();
    const std::string_view exponent = suffix == 'k' || suffix == 'K' ? "e3"
                                      : suffix == 'M'                ? "e6"
                                      : suffix == 'G'                ? "e9"
                                                                     : "";
    if (!exponent.empty()) {
      number.pop_back();
      // "1e3k" would otherwise read as "1e3e3", which from_chars stops inside.
      if (number.find_first_of("eE") != std::string::npos) throwBadValue(option, text, kExpected);
      number += exponent;
    }
  }
  double value = 0.0;
  // 2^64 is exact in double; anything at or above it does not fit.
  constexpr double kLimit = 18446744073709551616.0;
  if (!parseWhole(std::string_view(number), value) || !std::isfinite(value) || value < 1.0 ||
      value >= kLimit || std::floor(value) != value) {
    throwBadValue(option, text, kExpected);
  }
  return static_cast<std::uint64_t>(value);
}

}  // namespace pbvr::tools
