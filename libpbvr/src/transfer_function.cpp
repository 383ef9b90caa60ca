#include "pbvr/transfer_function.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "allocation_failure.hpp"
#include "core/tf_lookup.hpp"
#include "pbvr/error.hpp"

namespace pbvr {
namespace {

constexpr int kMinTableSize = 2;
constexpr int kMaxTableSize = 65536;

bool isUnitValue(float v) {
  return std::isfinite(v) && v >= 0.0f && v <= 1.0f;
}

std::string formatFloat(double v) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

void validateRange(float rangeMin, float rangeMax) {
  if (!std::isfinite(rangeMin) || !std::isfinite(rangeMax) || !(rangeMin < rangeMax)) {
    throw InvalidArgumentError("transfer function range [" + formatFloat(rangeMin) + ", " +
                               formatFloat(rangeMax) + "] is invalid: need finite min < max");
  }
}

void validateTableSize(int tableSize) {
  if (tableSize < kMinTableSize || tableSize > kMaxTableSize) {
    throw InvalidArgumentError("transfer function table size " + std::to_string(tableSize) +
                               " is outside " + std::to_string(kMinTableSize) + ".." +
                               std::to_string(kMaxTableSize));
  }
}

Rgba lerp(const Rgba& a, const Rgba& b, double f) {
  // (1 - f) * a + f * b rather than a + f * (b - a): exact at both ends.
  const auto mix = [f](float x, float y) {
    return static_cast<float>((1.0 - f) * static_cast<double>(x) + f * static_cast<double>(y));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.a, b.a)};
}

// Colour control points of the presets: hand-picked stops of the well-known
// maps, alpha unused (the presets replace it with a ramp).
using Stops = std::vector<TransferFunction::ControlPoint>;

Stops rgbStops(std::initializer_list<std::array<float, 4>> stops) {
  Stops points;
  for (const auto& s : stops) points.push_back({s[0], {s[1], s[2], s[3], 1.0f}});
  return points;
}

Stops presetStops(std::string_view name) {
  if (name == "grayscale") return rgbStops({{0.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f, 1.0f}});
  if (name == "rainbow") {
    return rgbStops({{0.0f, 0.0f, 0.0f, 1.0f},
                     {0.25f, 0.0f, 1.0f, 1.0f},
                     {0.5f, 0.0f, 1.0f, 0.0f},
                     {0.75f, 1.0f, 1.0f, 0.0f},
                     {1.0f, 1.0f, 0.0f, 0.0f}});
  }
  if (name == "cool-warm") {  // Moreland's diverging map
    return rgbStops({{0.0f, 0.230f, 0.299f, 0.754f},
                     {0.25f, 0.553f, 0.690f, 0.996f},
                     {0.5f, 0.865f, 0.865f, 0.865f},
                     {0.75f, 0.957f, 0.598f, 0.477f},
                     {1.0f, 0.706f, 0.016f, 0.150f}});
  }
  if (name == "hot") {  // red, then green, then blue ramp up, as MATLAB's hot
    return rgbStops({{0.0f, 0.0f, 0.0f, 0.0f},
                     {0.375f, 1.0f, 0.0f, 0.0f},
                     {0.75f, 1.0f, 1.0f, 0.0f},
                     {1.0f, 1.0f, 1.0f, 1.0f}});
  }
  if (name == "viridis") {  // matplotlib's viridis at 9 stops
    return rgbStops({{0.0f, 0.267f, 0.005f, 0.329f},
                     {0.125f, 0.278f, 0.173f, 0.478f},
                     {0.25f, 0.231f, 0.318f, 0.545f},
                     {0.375f, 0.173f, 0.443f, 0.557f},
                     {0.5f, 0.129f, 0.565f, 0.553f},
                     {0.625f, 0.153f, 0.678f, 0.506f},
                     {0.75f, 0.361f, 0.784f, 0.388f},
                     {0.875f, 0.667f, 0.863f, 0.196f},
                     {1.0f, 0.992f, 0.906f, 0.145f}});
  }
  return {};
}

// --- the text format (docs/transfer-function-format.md) ---

struct ParsedTf {
  std::vector<TransferFunction::ControlPoint> points;
  std::optional<std::pair<float, float>> range;
  std::optional<int> size;
};

// Parses and validates everything, so that building the TF from the result
// cannot throw anything but the FileErrors raised here.
class TfTextParser {
 public:
  TfTextParser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  ParsedTf parse() {
    ParsedTf parsed;
    auto& [points, range, size] = parsed;
    int lineNumber = 0;
    std::size_t position = 0;
    while (position <= text_.size()) {
      const std::size_t end = std::min(text_.find('\n', position), text_.size());
      std::string_view line = text_.substr(position, end - position);
      position = end + 1;
      ++lineNumber;
      line = line.substr(0, std::min(line.find('#'), line.size()));
      const std::vector<std::string_view> tokens = split(line);
      if (tokens.empty()) continue;
      line_ = lineNumber;
      if (tokens[0] == "range") {
        if (range) fail("'range' given twice");
        if (tokens.size() != 3) fail("expected \"range MIN MAX\", got \"" + join(tokens) + "\"");
        const float rangeMin = number(tokens[1]);
        const float rangeMax = number(tokens[2]);
        if (!(rangeMin < rangeMax)) {
          fail("range " + std::string(tokens[1]) + " " + std::string(tokens[2]) +
               " is empty: need MIN < MAX");
        }
        range.emplace(rangeMin, rangeMax);
      } else if (tokens[0] == "size") {
        if (size) fail("'size' given twice");
        if (tokens.size() != 2) fail("expected \"size N\", got \"" + join(tokens) + "\"");
        size = tableSize(tokens[1]);
      } else if (startsLikeNumber(tokens[0])) {
        if (tokens.size() != 5) {
          fail("expected 5 numbers \"T R G B A\", got \"" + join(tokens) + "\"");
        }
        TransferFunction::ControlPoint point;
        float* values[5] = {&point.t, &point.color.r, &point.color.g, &point.color.b,
                            &point.color.a};
        for (int k = 0; k < 5; ++k) {
          *values[k] = number(tokens[k]);
          if (!isUnitValue(*values[k])) {
            fail("value " + std::string(tokens[k]) + " is outside [0, 1]");
          }
        }
        if (!points.empty() && point.t < points.back().t) {
          fail("T = " + std::string(tokens[0]) +
               " is smaller than the previous control point's T (T must ascend)");
        }
        points.push_back(point);
      } else {
        fail("unknown keyword '" + std::string(tokens[0]) +
             "' (expected \"range MIN MAX\", \"size N\" or a control point \"T R G B A\")");
      }
    }
    if (points.empty()) {
      throw FileError(std::string(source_) +
                      ": no control points (at least one line \"T R G B A\" is needed)");
    }
    return parsed;
  }

 private:
  static std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (true) {
      i = line.find_first_not_of(" \t\r\v\f", i);
      if (i == std::string_view::npos) break;
      const std::size_t j = std::min(line.find_first_of(" \t\r\v\f", i), line.size());
      tokens.push_back(line.substr(i, j - i));
      i = j;
    }
    return tokens;
  }

  static std::string join(const std::vector<std::string_view>& tokens) {
    std::string s;
    for (const auto& token : tokens) {
      if (!s.empty()) s += ' ';
      s += token;
    }
    return s;
  }

  static bool startsLikeNumber(std::string_view token) {
    const char c = token.front();
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
  }

  float number(std::string_view token) const {
    std::string_view digits = token;
    if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);
    float value = 0.0f;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || ptr != digits.data() + digits.size() || !std::isfinite(value)) {
      // append() rather than "'" + std::string: GCC 12 reports a false
      // -Wrestrict for a literal + temporary string (GCC bug 105329).
      fail(std::string("'").append(token).append("' is not a finite number"));
    }
    return value;
  }

  int tableSize(std::string_view token) const {
    int value = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size() || value < kMinTableSize ||
        value > kMaxTableSize) {
      fail("size '" + std::string(token) + "' is not an integer in " +
           std::to_string(kMinTableSize) + ".." + std::to_string(kMaxTableSize));
    }
    return value;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw FileError(std::string(source_) + ":" + std::to_string(line_) + ": " + what);
  }

  std::string_view text_;
  std::string_view source_;
  int line_ = 0;
};

}  // namespace

TransferFunction::TransferFunction() : TransferFunction(preset("grayscale")) {}

TransferFunction::TransferFunction(std::vector<Rgba> table, float rangeMin, float rangeMax)
    : table_(std::move(table)) {
  if (table_.size() < static_cast<std::size_t>(kMinTableSize) ||
      table_.size() > static_cast<std::size_t>(kMaxTableSize)) {
    throw InvalidArgumentError("transfer function table has " + std::to_string(table_.size()) +
                               " entries; 2.." + std::to_string(kMaxTableSize) + " are allowed");
  }
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const Rgba& c = table_[i];
    if (!isUnitValue(c.r) || !isUnitValue(c.g) || !isUnitValue(c.b) || !isUnitValue(c.a)) {
      throw InvalidArgumentError("transfer function entry " + std::to_string(i) + " (" +
                                 formatFloat(c.r) + ", " + formatFloat(c.g) + ", " +
                                 formatFloat(c.b) + ", " + formatFloat(c.a) +
                                 ") has a value that is not finite or outside [0, 1]");
    }
  }
  setRange(rangeMin, rangeMax);
}

TransferFunction TransferFunction::fromControlPoints(std::vector<ControlPoint> points,
                                                     float rangeMin, float rangeMax,
                                                     int tableSize) {
  validateTableSize(tableSize);
  validateRange(rangeMin, rangeMax);
  if (points.empty()) {
    throw InvalidArgumentError("transfer function needs at least one control point");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!isUnitValue(points[i].t)) {
      throw InvalidArgumentError("control point " + std::to_string(i) +
                                 " has t = " + formatFloat(points[i].t) + ", outside [0, 1]");
    }
    if (i > 0 && points[i].t < points[i - 1].t) {
      throw InvalidArgumentError("control point " + std::to_string(i) +
                                 " (t = " + formatFloat(points[i].t) +
                                 ") comes before the previous one: control points must be "
                                 "sorted by t");
    }
  }
  std::vector<Rgba> table(static_cast<std::size_t>(tableSize));
  for (int i = 0; i < tableSize; ++i) {
    const double t = static_cast<double>(i) / (tableSize - 1);
    // The first control point with a larger t ends the segment that holds t;
    // with repeated t's this picks the later one, so equal t's make a step.
    const auto next = std::upper_bound(
        points.begin(), points.end(), t,
        [](double value, const ControlPoint& p) { return value < static_cast<double>(p.t); });
    if (next == points.begin()) {
      table[i] = next->color;
    } else if (next == points.end()) {
      table[i] = points.back().color;
    } else {
      const ControlPoint& lower = *(next - 1);
      const double f = (t - lower.t) / (static_cast<double>(next->t) - lower.t);
      table[i] = lerp(lower.color, next->color, f);
    }
  }
  // The constructor rejects colours that are not finite or outside [0, 1].
  return TransferFunction(std::move(table), rangeMin, rangeMax);
}

const std::vector<std::string>& TransferFunction::presetNames() {
  static const std::vector<std::string> names = {"grayscale", "rainbow", "cool-warm", "hot",
                                                 "viridis"};
  return names;
}

TransferFunction TransferFunction::preset(std::string_view name, float maxOpacity) {
  Stops stops = presetStops(name);
  if (stops.empty()) {
    std::string known;
    for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
    throw InvalidArgumentError("unknown transfer function preset '" + std::string(name) +
                               "' (known: " + known + ")");
  }
  if (!isUnitValue(maxOpacity)) {
    throw InvalidArgumentError("preset maximum opacity " + formatFloat(maxOpacity) +
                               " is outside [0, 1]");
  }
  TransferFunction tf = fromControlPoints(std::move(stops));
  // The opacity ramp is set per entry, not through control points, so that it
  // is exactly linear in the entry index.
  const auto last = static_cast<double>(tf.table_.size() - 1);
  for (std::size_t i = 0; i < tf.table_.size(); ++i) {
    tf.table_[i].a = static_cast<float>(static_cast<double>(maxOpacity) * (i / last));
  }
  return tf;
}

TransferFunction TransferFunction::load(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) throw FileError("cannot open '" + path + "': " + std::strerror(errno));
  std::string text;
  detail::convertAllocationFailure("the text of '" + path + "'", [&] {
    char buffer[1 << 14];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, n);
  });
  if (std::ferror(file.get())) {
    throw FileError("cannot read '" + path + "': " + std::strerror(errno));
  }
  return parse(text, path);
}

TransferFunction TransferFunction::parse(std::string_view text, std::string_view sourceName) {
  const std::string what = "the transfer function read from " + std::string(sourceName);
  return detail::convertAllocationFailure(what, [&] {
    ParsedTf parsed = TfTextParser(text, sourceName).parse();
    const auto [rangeMin, rangeMax] = parsed.range.value_or(std::pair{0.0f, 1.0f});
    TransferFunction tf = fromControlPoints(std::move(parsed.points), rangeMin, rangeMax,
                                            parsed.size.value_or(kDefaultTableSize));
    tf.explicitRange_ = parsed.range.has_value();
    return tf;
  });
}

void TransferFunction::setRange(float rangeMin, float rangeMax) {
  validateRange(rangeMin, rangeMax);
  rangeMin_ = rangeMin;
  rangeMax_ = rangeMax;
}

Rgba TransferFunction::evaluate(float s) const {
  const detail::TfView view =
      detail::makeTfView(table_.data(), static_cast<int>(table_.size()), rangeMin_, rangeMax_);
  return detail::lookupTf(view, s);
}

}  // namespace pbvr
