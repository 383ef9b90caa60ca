// The view settings file: what pbvr-view's panel tunes (rendering settings,
// progressive frames, the time budget, field and range, the transfer
// function, the camera), as versioned JSON that pbvr-render reads too
// (--settings), so that a view tuned by hand renders the same from the
// command line. Reading is strict: an unknown key, a wrong type, a value out
// of range or another version is an error naming the file and the key.
//
// {"format": "pbvr-view-settings", "version": 1,
//  "field": "", "range": null,                  // null: the field's range
//  "width": 1280, "height": 800, "subpixel_level": 3, "particle_budget": 1000000,
//  "density": "opacity", "unit_distance": "mesh",  // or a number > 0
//  "seed": 1, "classification": "post", "background": [0, 0, 0],
//  "depth_enhancement": false, "depth_strength": 0.5, "gaussian": false,
//  "progressive": {"enabled": true, "frames": 64},
//  "time_budget": {"mode": "off", "value": 0},  // "ms_per_frame" or "share"
//  "transfer_function": {"color_map": "rainbow", "table_size": 256,
//                        "opacity": [[0, 0], [1, 1]]},  // "colors" for "custom"
//  "camera": {"azimuth": 0, "elevation": 0, "fov": 30,
//             "distance": null, "target": null}}  // null: framing the mesh
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "pbvr/camera.hpp"
#include "pbvr/render_settings.hpp"
#include "tf_design.hpp"

namespace pbvr::tools {

/// An orbiting camera as pbvr-render's --azimuth, --elevation, --distance,
/// --target and --fov place it.
struct OrbitView {
  double azimuthDegrees = 0.0;
  double elevationDegrees = 0.0;
  double fovYDegrees = 30.0;
  /// Unset: the distance (and target) that frame the mesh, as pbvr-render's defaults.
  std::optional<double> distance;
  std::optional<Vec3> target;
  bool operator==(const OrbitView&) const = default;
};

/// The camera pbvr-render builds from the same orbit options for an image of
/// `aspect` = width / height: Camera::frame of the bounds while neither
/// distance nor target is set, else Camera::orbit about the target enclosing
/// the mesh.
Camera orbitCamera(const OrbitView& view, const Bounds& bounds, double aspect);

enum class TimeBudgetMode { Off, MsPerFrame, Share };

struct ViewSettings {
  static constexpr int kVersion = 1;

  std::string field;  // empty: the mesh's first field
  std::optional<std::pair<float, float>> range;
  /// Size, subpixel level, budget, density, unit distance, seed,
  /// classification, background, depth enhancement, Gaussian (the other
  /// members of RenderSettings are not stored).
  RenderSettings render;
  bool unitDistanceFromMesh = true;
  bool progressive = true;
  int progressiveFrames = 64;
  TimeBudgetMode timeBudgetMode = TimeBudgetMode::Off;
  double timeBudgetValue = 0.0;
  TfDesign tf;
  OrbitView camera;

  /// The defaults pbvr-render gives a bare command line, where they apply
  /// (opacity-correct density over the mesh's unit distance, a 1e9 cap), at
  /// pbvr-view's window size, 1280x800.
  ViewSettings();
  bool operator==(const ViewSettings&) const = default;
};

/// Throws FileError "SOURCE: key 'a.b': what" for anything that is not a
/// version 1 settings object.
ViewSettings parseViewSettings(std::string_view json, std::string_view sourceName = "<string>");
/// Throws FileError when the file cannot be read, or as parseViewSettings.
ViewSettings readViewSettings(const std::string& path);
/// Pretty-printed JSON that parseViewSettings reads back to the same settings.
std::string viewSettingsJson(const ViewSettings& settings);
/// Throws FileError when the file cannot be written.
void writeViewSettings(const std::string& path, const ViewSettings& settings);

}  // namespace pbvr::tools
