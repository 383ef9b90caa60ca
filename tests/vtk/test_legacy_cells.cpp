// The legacy reader's CELLS check (adapters/vtk/src/legacy_cells.cpp): real
// files pass, a count past the block is a clear error before VTK reads it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "legacy_cells.hpp"
#include "pbvr/error.hpp"
#include "pbvr/vtk/io.hpp"
#include "support/test_data.hpp"

namespace pbvr::vtk {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(LegacyCells, EveryLegacyFileOfTheDataPasses) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::dataDir()))
    if (entry.path().extension() == ".vtk") {
      EXPECT_EQ(detail::checkLegacyCells(entry.path().string()), "") << entry.path();
      ++files;
    }
  EXPECT_GE(files, 5);
}

TEST(LegacyCells, ACountPastTheBlockIsAClearErrorBeforeVtkReads) {
  const std::string header =
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n";
  const std::string good =
      writeFile("pbvr_cells_good.vtk", header + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
  EXPECT_EQ(detail::checkLegacyCells(good), "");
  const std::string bad =
      writeFile("pbvr_cells_bad.vtk", header + "CELLS 2 5\n4 0 1 2 3\nCELL_TYPES 2\n10 10\n");
  EXPECT_NE(detail::checkLegacyCells(bad).find("its CELLS block holds 1 cells, its header says 2"),
            std::string::npos);
  const std::string long_count =
      writeFile("pbvr_cells_long.vtk", header + "CELLS 1 5\n400 0 1 2 3\nCELL_TYPES 1\n10\n");
  EXPECT_NE(detail::checkLegacyCells(long_count).find("claims 400 points"), std::string::npos);
  try {
    readMesh(long_count);
    FAIL() << "no error";
  } catch (const FileError& error) {
    EXPECT_NE(std::string(error.what()).find("claims 400 points"), std::string::npos);
  }
}

TEST(LegacyCells, TheFuzzersCrashInputIsAnError) {
  EXPECT_THROW(readMesh(std::string(PBVR_SOURCE_DIR) + "/tests/fuzz/corpus/vtk_legacy/"
                                                       "legacy_cells_segv.vtk"),
               FileError);
}

}  // namespace
}  // namespace pbvr::vtk
