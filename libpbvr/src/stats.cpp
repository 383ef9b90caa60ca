// pbvr: FrameStats lookup and JSON output.
#include "pbvr/stats.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

namespace pbvr {

namespace {

void appendJsonString(std::string& out, std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  out += '"';
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (byte < 0x20) {
          out += "\\u00";
          out += kHex[byte >> 4];
          out += kHex[byte & 0xF];
        } else {
          // Bytes >= 0x80 pass through: device names are UTF-8, which JSON allows.
          out += c;
        }
    }
  }
  out += '"';
}

template <typename Number>
void appendJsonNumber(std::string& out, Number value) {
  char buffer[64];
  // to_chars without a precision gives the shortest text that parses back to
  // exactly the same value, so timings survive a round trip through the file.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void appendJsonNumber(std::string& out, double value) {
  // JSON has no NaN or infinity; null keeps the document parseable.
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

template <typename Value>
void appendMember(std::string& out, std::string_view key, const Value& value) {
  appendJsonString(out, key);
  out += ':';
  if constexpr (std::is_convertible_v<Value, std::string_view>) {
    appendJsonString(out, value);
  } else {
    appendJsonNumber(out, value);
  }
  out += ',';
}

}  // namespace

double FrameStats::stage(const std::string& name) const {
  for (const auto& [stageName, milliseconds] : stageMs) {
    if (stageName == name) return milliseconds;
  }
  return 0.0;
}

std::string FrameStats::toJson() const {
  std::string out = "{";
  appendMember(out, "backend", backend);
  appendMember(out, "device", device);
  appendMember(out, "cells", cells);
  appendMember(out, "cells_skipped", cellsSkipped);
  appendMember(out, "density", density);
  appendMember(out, "expected_candidates", expectedCandidates);
  appendMember(out, "density_scale", densityScale);
  out += budgetCapped() ? "\"budget_capped\":true," : "\"budget_capped\":false,";
  out += budgetReused ? "\"budget_reused\":true," : "\"budget_reused\":false,";
  appendMember(out, "particles_generated", particlesGenerated);
  appendMember(out, "particles_culled", particlesCulled);
  appendMember(out, "particles_emitted", particlesEmitted);
  appendMember(out, "particles_projected", particlesProjected);
  out += "\"ms\":{";
  for (std::size_t i = 0; i < stageMs.size(); ++i) {
    if (i > 0) out += ',';
    appendJsonString(out, stageMs[i].first);
    out += ':';
    appendJsonNumber(out, stageMs[i].second);
  }
  out += "},";
  appendJsonString(out, "total_ms");
  out += ':';
  appendJsonNumber(out, totalMs);
  out += '}';
  return out;
}

}  // namespace pbvr
