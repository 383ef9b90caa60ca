// The view settings file: strict JSON reading and writing (nlohmann-json).
#include "view_settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr::tools {

using Json = nlohmann::json;

namespace {

constexpr const char* kFormat = "pbvr-view-settings";

double length(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// Reads one object, remembering the key path for messages, and rejects keys
// that nothing read (a misspelt key would otherwise be silently ignored).
class Reader {
 public:
  Reader(const Json& object, std::string path, const std::string& source)
      : object_(object), path_(std::move(path)), source_(source) {
    if (!object_.is_object()) fail(path_.empty() ? "the file" : path_, "expected an object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw FileError(source_ + ": key '" + key + "': " + what);
  }
  [[noreturn]] void failHere(const std::string& what) const { fail(path_, what); }
  std::string keyPath(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  const Json& get(const std::string& key) {
    const auto it = object_.find(key);
    if (it == object_.end()) fail(keyPath(key), "missing");
    seen_.push_back(key);
    return *it;
  }
  bool has(const std::string& key) const { return object_.contains(key); }

  double number(const std::string& key, double low, double high) {
    const Json& value = get(key);
    if (!value.is_number()) fail(keyPath(key), "expected a number");
    const double number = value.get<double>();
    if (!(number >= low && number <= high))
      fail(keyPath(key),
           "value " + value.dump() + " is outside [" + text(low) + ", " + text(high) + "]");
    return number;
  }
  template <typename Integer>
  Integer integer(const std::string& key, Integer low, Integer high) {
    const Json& value = get(key);
    if (!value.is_number_integer()) fail(keyPath(key), "expected an integer");
    // Compared as 64-bit without a cast that wraps: low >= 0 for every key here.
    const bool inRange = value.is_number_unsigned()
                             ? value.get<std::uint64_t>() >= static_cast<std::uint64_t>(low) &&
                                   value.get<std::uint64_t>() <= static_cast<std::uint64_t>(high)
                             : value.get<std::int64_t>() >= 0 &&
                                   static_cast<std::uint64_t>(value.get<std::int64_t>()) >=
                                       static_cast<std::uint64_t>(low) &&
                                   static_cast<std::uint64_t>(value.get<std::int64_t>()) <=
                                       static_cast<std::uint64_t>(high);
    if (!inRange)
      fail(keyPath(key), "value " + value.dump() + " is outside " + std::to_string(low) + ".." +
                             std::to_string(high));
    return value.get<Integer>();
  }
  bool boolean(const std::string& key) {
    const Json& value = get(key);
    if (!value.is_boolean()) fail(keyPath(key), "expected true or false");
    return value.get<bool>();
  }
  std::string string(const std::string& key) {
    const Json& value = get(key);
    if (!value.is_string()) fail(keyPath(key), "expected a string");
    return value.get<std::string>();
  }
  /// One of `names`; returns its index.
  int choice(const std::string& key, std::initializer_list<const char*> names) {
    const std::string value = string(key);
    int index = 0;
    std::string all;
    for (const char* name : names) {
      if (value == name) return index;
      all += (all.empty() ? "" : ", ") + std::string(name);
      ++index;
    }
    fail(keyPath(key), "'" + value + "' is not one of " + all);
  }
  /// An array of `count` numbers each in [low, high].
  std::vector<double> numbers(const Json& value, const std::string& key, std::size_t count,
                              double low, double high) const {
    if (!value.is_array() || value.size() != count)
      fail(key, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const Json& item : value) {
      if (!item.is_number())
        fail(key, "expected an array of " + std::to_string(count) + " numbers");
      out.push_back(item.get<double>());
      if (!(out.back() >= low && out.back() <= high))
        fail(key, "value " + item.dump() + " is outside [" + text(low) + ", " + text(high) + "]");
    }
    return out;
  }
  std::vector<double> numbers(const std::string& key, std::size_t count, double low, double high) {
    return numbers(get(key), keyPath(key), count, low, high);
  }
  Reader child(const std::string& key) { return Reader(get(key), keyPath(key), source_); }

  /// Call after reading every key.
  void finish() const {
    for (const auto& [key, value] : object_.items()) {
      if (std::find(seen_.begin(), seen_.end(), key) == seen_.end())
        fail(keyPath(key), "unknown key");
    }
  }

 private:
  static std::string text(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }

  const Json& object_;
  std::string path_;
  const std::string& source_;
  std::vector<std::string> seen_;
};

constexpr double kFloatMax = 3.4028234663852886e38;

TfDesign readTf(Reader reader) {
  TfDesign tf;
  tf.colorMap = reader.string("color_map");
  tf.tableSize = reader.integer<int>("table_size", 2, 65536);
  if (tf.colorMap == TfDesign::kCustom) {
    const Json& colors = reader.get("colors");
    if (!colors.is_array()) reader.fail(reader.keyPath("colors"), "expected an array");
    tf.colors.clear();
    for (const Json& color : colors) {
      const auto rgb = reader.numbers(color, reader.keyPath("colors"), 3, 0.0, 1.0);
      tf.colors.push_back(
          {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])});
    }
  }
  const Json& opacity = reader.get("opacity");
  if (!opacity.is_array()) reader.fail(reader.keyPath("opacity"), "expected an array");
  tf.opacity.clear();
  for (const Json& point : opacity) {
    const auto ta = reader.numbers(point, reader.keyPath("opacity"), 2, 0.0, 1.0);
    tf.opacity.push_back({static_cast<float>(ta[0]), static_cast<float>(ta[1])});
  }
  reader.finish();
  try {
    tf.validate();
  } catch (const InvalidArgumentError& error) {
    reader.failHere(error.what());
  }
  return tf;
}

OrbitView readCamera(Reader reader) {
  OrbitView camera;
  camera.azimuthDegrees = reader.number("azimuth", -1e6, 1e6);
  camera.elevationDegrees = reader.number("elevation", -90.0, 90.0);
  camera.fovYDegrees = reader.number("fov", 1e-3, 179.0);
  if (!reader.get("distance").is_null())
    camera.distance = reader.number("distance", 1e-300, kFloatMax);
  if (!reader.get("target").is_null()) {
    const auto t = reader.numbers("target", 3, -kFloatMax, kFloatMax);
    camera.target = Vec3{t[0], t[1], t[2]};
  }
  reader.finish();
  return camera;
}

ViewSettings readSettings(const Json& root, const std::string& source) {
  Reader reader(root, "", source);
  if (reader.string("format") != kFormat)
    reader.fail("format", "expected \"" + std::string(kFormat) + "\"");
  const int version = reader.integer<int>("version", 0, 1 << 30);
  if (version != ViewSettings::kVersion)
    reader.fail("version", "version " + std::to_string(version) + " is not supported (this is " +
                               std::to_string(ViewSettings::kVersion) + ")");
  ViewSettings s;
  s.field = reader.string("field");
  if (!reader.get("range").is_null()) {
    const auto r = reader.numbers("range", 2, -kFloatMax, kFloatMax);
    if (!(r[0] < r[1])) reader.fail("range", "expected [MIN, MAX] with MIN < MAX");
    s.range = std::pair{static_cast<float>(r[0]), static_cast<float>(r[1])};
  }
  RenderSettings& render = s.render;
  render.width = reader.integer<int>("width", 1, 32768);
  render.height = reader.integer<int>("height", 1, 32768);
  render.subpixelLevel = reader.integer<int>("subpixel_level", 1, 16);
  render.particleBudget =
      reader.integer<std::uint64_t>("particle_budget", 0, RenderSettings::kMaxParticleBudget);
  render.density = reader.choice("density", {"paper", "opacity"}) == 0
                       ? DensityModel::Paper
                       : DensityModel::OpacityCorrect;
  const Json& unit = reader.get("unit_distance");
  s.unitDistanceFromMesh = unit.is_string();
  if (unit.is_string()) {
    if (unit.get<std::string>() != "mesh")
      reader.fail("unit_distance", "expected a number > 0 or \"mesh\"");
  } else {
    render.unitDistance = reader.number("unit_distance", 1e-300, kFloatMax);
  }
  render.seed = reader.integer<std::uint64_t>("seed", 0, ~std::uint64_t{0});
  render.classification =
      static_cast<Classification>(reader.choice("classification", {"post", "pre", "pixel"}));
  const auto bg = reader.numbers("background", 3, 0.0, 1.0);
  render.background = {static_cast<float>(bg[0]), static_cast<float>(bg[1]),
                       static_cast<float>(bg[2]), 1.0f};
  render.depthEnhancement = reader.boolean("depth_enhancement");
  render.depthStrength = static_cast<float>(reader.number("depth_strength", 0.0, 1.0));
  render.gaussian = reader.boolean("gaussian");
  {
    Reader progressive = reader.child("progressive");
    s.progressive = progressive.boolean("enabled");
    s.progressiveFrames = progressive.integer<int>("frames", 1, 1000000);
    progressive.finish();
  }
  {
    Reader budget = reader.child("time_budget");
    s.timeBudgetMode =
        static_cast<TimeBudgetMode>(budget.choice("mode", {"off", "ms_per_frame", "share"}));
    s.timeBudgetValue = s.timeBudgetMode == TimeBudgetMode::Share
                            ? budget.number("value", 0.0, 0.99)
                            : budget.number("value", 0.0, 1e6);
    budget.finish();
  }
  s.tf = readTf(reader.child("transfer_function"));
  s.camera = readCamera(reader.child("camera"));
  reader.finish();
  return s;
}

const char* densityName(DensityModel density) {
  return density == DensityModel::Paper ? "paper" : "opacity";
}

const char* classificationName(Classification classification) {
  switch (classification) {
    case Classification::Pre:
      return "pre";
    case Classification::Pixel:
      return "pixel";
    case Classification::Post:
      break;
  }
  return "post";
}

const char* timeBudgetName(TimeBudgetMode mode) {
  switch (mode) {
    case TimeBudgetMode::MsPerFrame:
      return "ms_per_frame";
    case TimeBudgetMode::Share:
      return "share";
    case TimeBudgetMode::Off:
      break;
  }
  return "off";
}

}  // namespace

Camera orbitCamera(const OrbitView& view, const Bounds& bounds, double aspect) {
  const Camera framed = Camera::frame(bounds, aspect, view.azimuthDegrees, view.elevationDegrees,
                                      view.fovYDegrees, Projection::Perspective);
  if (!view.distance && !view.target) return framed;
  const Vec3 target = view.target.value_or(bounds.center());
  const Vec3 center = bounds.center();
  const double sceneRadius =
      length({target[0] - center[0], target[1] - center[1], target[2] - center[2]}) +
      bounds.radius();
  Camera camera =
      Camera::orbit(target, view.distance.value_or(framed.distance()), view.azimuthDegrees,
                    view.elevationDegrees, sceneRadius, view.fovYDegrees);
  camera.orthoHeight = framed.orthoHeight;  // as pbvr-render, so that the cameras compare equal
  return camera;
}

ViewSettings::ViewSettings() {
  render.width = 1280;
  render.height = 800;
  render.density = DensityModel::OpacityCorrect;
  // pbvr-render's cap in this model: one that only a runaway setting reaches.
  render.particleBudget = 1'000'000'000;
}

ViewSettings parseViewSettings(std::string_view json, std::string_view sourceName) {
  const std::string source(sourceName);
  Json root;
  try {
    root = Json::parse(json);
  } catch (const Json::parse_error& error) {
    throw FileError(source + ": not valid JSON: " + error.what());
  }
  return readSettings(root, source);
}

ViewSettings readViewSettings(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw FileError("cannot open the settings file '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return parseViewSettings(text.str(), path);
}

std::string viewSettingsJson(const ViewSettings& s) {
  const RenderSettings& r = s.render;
  Json tf = {{"color_map", s.tf.colorMap}, {"table_size", s.tf.tableSize}};
  if (s.tf.colorMap == TfDesign::kCustom) {
    Json colors = Json::array();
    for (const auto& rgb : s.tf.colors) colors.push_back({rgb[0], rgb[1], rgb[2]});
    tf["colors"] = colors;
  }
  Json opacity = Json::array();
  for (const OpacityPoint& p : s.tf.opacity) opacity.push_back({p.t, p.alpha});
  tf["opacity"] = opacity;
  Json camera = {{"azimuth", s.camera.azimuthDegrees},
                 {"elevation", s.camera.elevationDegrees},
                 {"fov", s.camera.fovYDegrees},
                 {"distance", nullptr},
                 {"target", nullptr}};
  if (s.camera.distance) camera["distance"] = *s.camera.distance;
  if (s.camera.target) camera["target"] = *s.camera.target;
  Json root = {
      {"format", kFormat},
      {"version", ViewSettings::kVersion},
      {"field", s.field},
      {"range", nullptr},
      {"width", r.width},
      {"height", r.height},
      {"subpixel_level", r.subpixelLevel},
      {"particle_budget", r.particleBudget},
      {"density", densityName(r.density)},
      {"unit_distance", "mesh"},
      {"seed", r.seed},
      {"classification", classificationName(r.classification)},
      {"background", {r.background.r, r.background.g, r.background.b}},
      {"depth_enhancement", r.depthEnhancement},
      {"depth_strength", r.depthStrength},
      {"gaussian", r.gaussian},
      {"progressive", {{"enabled", s.progressive}, {"frames", s.progressiveFrames}}},
      {"time_budget", {{"mode", timeBudgetName(s.timeBudgetMode)}, {"value", s.timeBudgetValue}}},
      {"transfer_function", tf},
      {"camera", camera},
  };
  if (s.range) root["range"] = {s.range->first, s.range->second};
  if (!s.unitDistanceFromMesh) root["unit_distance"] = r.unitDistance;
  return root.dump(2) + "\n";
}

void writeViewSettings(const std::string& path, const ViewSettings& settings) {
  std::ofstream file(path, std::ios::binary);
  file << viewSettingsJson(settings);
  if (!file.flush()) throw FileError("cannot write the settings file '" + path + "'");
}

}  // namespace pbvr::tools
