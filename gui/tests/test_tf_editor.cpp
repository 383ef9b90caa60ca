// The TF editor's operations on the opacity curve, and its TF files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "pbvr/error.hpp"
#include "pbvr_gui/tf_editor.hpp"

namespace pbvr::gui {
namespace {

using tools::OpacityPoint;
using tools::TfDesign;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pbvr_gui_" + name)).string();
}

TEST(TfEditor, AddedPointsKeepTheCurveSorted) {
  TfDesign tf;  // (0, 0), (1, 1)
  EXPECT_EQ(addPoint(tf, 0.5f, 0.2f), 1);
  EXPECT_EQ(addPoint(tf, 0.25f, 0.9f), 1);
  EXPECT_EQ(addPoint(tf, 2.0f, -1.0f), 4);  // clamped into [0, 1]
  ASSERT_EQ(tf.opacity.size(), 5u);
  EXPECT_EQ(tf.opacity[4], (OpacityPoint{1.0f, 0.0f}));
  EXPECT_NO_THROW(tf.validate());
}

TEST(TfEditor, AMovedPointStaysBetweenItsNeighbours) {
  TfDesign tf;
  addPoint(tf, 0.5f, 0.5f);
  EXPECT_TRUE(movePoint(tf, 1, 0.7f, 0.9f));
  EXPECT_EQ(tf.opacity[1], (OpacityPoint{0.7f, 0.9f}));
  EXPECT_TRUE(movePoint(tf, 1, 1.5f, 1.5f));
  EXPECT_EQ(tf.opacity[1], (OpacityPoint{1.0f, 1.0f}));  // at its right neighbour, not past it
  EXPECT_TRUE(movePoint(tf, 0, 0.9f, 0.3f));
  EXPECT_FLOAT_EQ(tf.opacity[0].t, 0.9f);
  EXPECT_FALSE(movePoint(tf, 3, 0.0f, 0.0f));
  EXPECT_NO_THROW(tf.validate());
}

TEST(TfEditor, RemovingKeepsAtLeastOnePoint) {
  TfDesign tf;
  EXPECT_TRUE(removePoint(tf, 0));
  EXPECT_FALSE(removePoint(tf, 0));
  EXPECT_FALSE(removePoint(tf, -1));
  ASSERT_EQ(tf.opacity.size(), 1u);
  EXPECT_EQ(tf.opacity[0], (OpacityPoint{1.0f, 1.0f}));
}

TEST(TfEditor, PickFindsTheNearestPointWithinTheTolerance) {
  TfDesign tf;
  addPoint(tf, 0.5f, 0.5f);
  EXPECT_EQ(pickPoint(tf, 0.52f, 0.49f, 0.05f, 0.05f), 1);
  EXPECT_EQ(pickPoint(tf, 0.01f, 0.02f, 0.05f, 0.05f), 0);
  EXPECT_EQ(pickPoint(tf, 0.3f, 0.5f, 0.05f, 0.05f), -1);
}

TEST(TfEditor, TheDesignsTableIsThePresetsForAPresetAndItsRamp) {
  TfDesign tf;
  tf.colorMap = "viridis";
  tf.opacity = {{0.0f, 0.0f}, {1.0f, 0.6f}};
  const TransferFunction built = tools::buildTransferFunction(tf, 2.0f, 5.0f);
  const TransferFunction preset = TransferFunction::preset("viridis", 0.6f);
  ASSERT_EQ(built.table().size(), preset.table().size());
  for (std::size_t i = 0; i < built.table().size(); ++i) {
    EXPECT_NEAR(built.table()[i].r, preset.table()[i].r, 1e-6);
    EXPECT_NEAR(built.table()[i].g, preset.table()[i].g, 1e-6);
    EXPECT_NEAR(built.table()[i].b, preset.table()[i].b, 1e-6);
    EXPECT_NEAR(built.table()[i].a, preset.table()[i].a, 1e-6);
  }
  EXPECT_EQ(built.rangeMin(), 2.0f);
}

TEST(TfEditor, ASavedFileLoadsAsTheSameTableAndRange) {
  TfDesign tf;
  tf.colorMap = "hot";
  tf.opacity = {{0.0f, 0.0f}, {0.3f, 0.05f}, {0.6f, 0.8f}, {1.0f, 0.2f}};
  const std::string path = tempPath("saved.tf");
  saveTfFile(path, tf, std::pair{-1.5f, 7.25f});
  const TransferFunction loaded = TransferFunction::load(path);
  const TransferFunction built = tools::buildTransferFunction(tf, -1.5f, 7.25f);
  ASSERT_TRUE(loaded.hasExplicitRange());
  EXPECT_EQ(loaded.rangeMin(), -1.5f);
  EXPECT_EQ(loaded.rangeMax(), 7.25f);
  ASSERT_EQ(loaded.table().size(), built.table().size());
  for (std::size_t i = 0; i < built.table().size(); ++i) {
    EXPECT_NEAR(loaded.table()[i].r, built.table()[i].r, 1e-6);
    EXPECT_NEAR(loaded.table()[i].a, built.table()[i].a, 1e-6);
  }
  // And back into the editor: the curve's few points, not one per entry.
  const LoadedTf again = loadTfFile(path);
  EXPECT_EQ(again.design.colorMap, TfDesign::kCustom);
  EXPECT_LE(again.design.opacity.size(), 8u);
  for (const OpacityPoint& p : tf.opacity)
    EXPECT_NEAR(again.design.opacityAt(p.t), p.alpha, 5e-3) << p.t;
  std::filesystem::remove(path);
}

TEST(TfEditor, AFileOfAFewControlPointsComesBackAsAboutThosePoints) {
  const std::string path = tempPath("three.tf");
  std::ofstream(path) << "range 0.2 1.0\n0 0 0 1 0\n0.5 0 1 0 0.2\n1 1 0 0 0.8\n";
  const LoadedTf loaded = loadTfFile(path);
  ASSERT_TRUE(loaded.range);
  EXPECT_EQ(*loaded.range, (std::pair{0.2f, 1.0f}));
  EXPECT_LE(loaded.design.opacity.size(), 4u);  // the knot at 0.5 may fall between two entries
  EXPECT_NEAR(loaded.design.opacityAt(0.5f), 0.2f, 2e-3);
  EXPECT_NEAR(loaded.design.opacityAt(1.0f), 0.8f, 1e-6);
  const auto mid = loaded.design.colorAt(0.5f);
  EXPECT_NEAR(mid[1], 1.0f, 1e-2);
  std::filesystem::remove(path);
}

TEST(TfEditor, ACorruptTfFileThrowsFileErrorNamingTheLine) {
  const std::string path = tempPath("corrupt.tf");
  std::ofstream(path) << "0 0 0 0 0\n0.5 1 1\n";
  try {
    loadTfFile(path);
    FAIL() << "no error";
  } catch (const FileError& error) {
    EXPECT_NE(std::string(error.what()).find(":2:"), std::string::npos) << error.what();
  }
  EXPECT_THROW(loadTfFile(tempPath("missing.tf")), FileError);
  std::filesystem::remove(path);
}

TEST(TfEditor, SavingToAnUnwritablePathThrowsFileError) {
  EXPECT_THROW(saveTfFile("/nonexistent-dir/x.tf", TfDesign{}, std::nullopt), FileError);
}

}  // namespace
}  // namespace pbvr::gui
