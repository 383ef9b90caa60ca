// The view settings file pbvr-view saves and pbvr-render --settings reads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pbvr/error.hpp"
#include "view_settings.hpp"

namespace pbvr::tools {
namespace {

ViewSettings tuned() {
  ViewSettings s;
  s.field = "temperature";
  s.range = std::pair{-2.5f, 40.125f};
  s.render.width = 640;
  s.render.height = 480;
  s.render.subpixelLevel = 4;
  s.render.particleBudget = 123456789;
  s.render.density = DensityModel::Paper;
  s.unitDistanceFromMesh = false;
  s.render.unitDistance = 0.3;
  s.render.seed = 18446744073709551615ull;
  s.render.classification = Classification::Pixel;
  s.render.background = {0.1f, 0.2f, 0.3f, 1.0f};
  s.render.depthEnhancement = true;
  s.render.depthStrength = 0.7f;
  s.render.gaussian = true;
  s.progressive = false;
  s.progressiveFrames = 12;
  s.timeBudgetMode = TimeBudgetMode::Share;
  s.timeBudgetValue = 0.15;
  s.tf.colorMap = TfDesign::kCustom;
  s.tf.colors = {{0.0f, 0.1f, 0.2f}, {1.0f, 0.5f, 0.25f}};
  s.tf.opacity = {{0.0f, 0.0f}, {0.4f, 0.9f}, {1.0f, 0.1f}};
  s.tf.tableSize = 512;
  s.camera.azimuthDegrees = -33.3;
  s.camera.elevationDegrees = 12.5;
  s.camera.fovYDegrees = 40.0;
  s.camera.distance = 7.5;
  s.camera.target = Vec3{1.0, -2.0, 3.5};
  return s;
}

// The error message of parsing `json`, or "" when it parses.
std::string errorOf(const std::string& json) {
  try {
    parseViewSettings(json, "view.json");
  } catch (const FileError& error) {
    return error.what();
  }
  return "";
}

// The default settings' JSON with one key changed.
std::string withKey(const std::string& key, const nlohmann::json& value) {
  nlohmann::json root = nlohmann::json::parse(viewSettingsJson(ViewSettings{}));
  root[key] = value;
  return root.dump();
}

TEST(ViewSettings, WrittenSettingsReadBackTheSame) {
  EXPECT_EQ(parseViewSettings(viewSettingsJson(tuned())), tuned());
  EXPECT_EQ(parseViewSettings(viewSettingsJson(ViewSettings{})), ViewSettings{});
}

TEST(ViewSettings, TheFileRoundTripsThroughDisk) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "pbvr_view_settings_test.json").string();
  writeViewSettings(path, tuned());
  EXPECT_EQ(readViewSettings(path), tuned());
  std::filesystem::remove(path);
}

TEST(ViewSettings, DefaultsArePbvrRendersBareCommandLine) {
  const ViewSettings s;
  EXPECT_EQ(s.render.density, DensityModel::OpacityCorrect);
  EXPECT_TRUE(s.unitDistanceFromMesh);
  EXPECT_EQ(s.render.particleBudget, 1'000'000'000u);
  EXPECT_FALSE(s.camera.distance);
  EXPECT_FALSE(s.range);
}

TEST(ViewSettings, AnotherVersionOrFormatIsRejected) {
  EXPECT_NE(
      errorOf(withKey("version", 2)).find("view.json: key 'version': version 2 is not supported"),
      std::string::npos);
  EXPECT_NE(errorOf(withKey("format", "something")).find("key 'format'"), std::string::npos);
}

TEST(ViewSettings, ErrorsNameTheKey) {
  EXPECT_NE(errorOf(withKey("subpixel_level", 17))
                .find("key 'subpixel_level': value 17 is outside 1..16"),
            std::string::npos);
  EXPECT_NE(errorOf(withKey("gaussian", "yes")).find("key 'gaussian': expected true or false"),
            std::string::npos);
  EXPECT_NE(errorOf(withKey("density", "exact")).find("key 'density': 'exact' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf(withKey("colour", 1)).find("key 'colour': unknown key"), std::string::npos);
  EXPECT_NE(errorOf(withKey("range", {3, 1})).find("key 'range'"), std::string::npos);
  EXPECT_NE(errorOf(withKey("background", {0, 0})).find("key 'background'"), std::string::npos);
  EXPECT_NE(errorOf(withKey("seed", -1)).find("key 'seed'"), std::string::npos);
  nlohmann::json root = nlohmann::json::parse(viewSettingsJson(ViewSettings{}));
  root["camera"].erase("fov");
  EXPECT_NE(errorOf(root.dump()).find("key 'camera.fov': missing"), std::string::npos);
  root = nlohmann::json::parse(viewSettingsJson(ViewSettings{}));
  root["transfer_function"]["opacity"] = {{0.5, 0.1}, {0.2, 0.3}};
  EXPECT_NE(errorOf(root.dump()).find("key 'transfer_function': opacity point 1 is not sorted"),
            std::string::npos);
  root["transfer_function"]["color_map"] = "plasma";
  root["transfer_function"]["opacity"] = {{0.5, 0.1}};
  EXPECT_NE(errorOf(root.dump()).find("unknown colour map 'plasma'"), std::string::npos);
}

TEST(ViewSettings, ACorruptOrMissingFileIsAFileError) {
  EXPECT_NE(errorOf("{\"format\": \"pbvr-view-settings\", ").find("view.json: not valid JSON"),
            std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("expected an object"), std::string::npos);
  EXPECT_THROW(readViewSettings("/nonexistent/view.json"), FileError);
  EXPECT_THROW(writeViewSettings("/nonexistent/view.json", ViewSettings{}), FileError);
}

TEST(ViewSettings, TheOrbitCameraIsFramingUntilADistanceOrTargetIsSet) {
  const Bounds box{{0.0, 0.0, 0.0}, {2.0, 1.0, 1.0}};
  OrbitView view;
  view.azimuthDegrees = 30.0;
  EXPECT_EQ(orbitCamera(view, box, 2.0), Camera::frame(box, 2.0, 30.0, 0.0));
  view.distance = 10.0;
  const Camera orbiting = orbitCamera(view, box, 2.0);
  const Camera expected = Camera::orbit(box.center(), 10.0, 30.0, 0.0, box.radius());
  EXPECT_EQ(orbiting.eye, expected.eye);
  EXPECT_EQ(orbiting.nearPlane, expected.nearPlane);
  EXPECT_EQ(orbiting.farPlane, expected.farPlane);
}

}  // namespace
}  // namespace pbvr::tools
