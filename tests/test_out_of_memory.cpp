// A host allocation that fails inside a public entry point leaves it as
// pbvr::OutOfMemoryError naming what was being allocated, never as
// std::bad_alloc. The failures are forced by AllocationLimit (no real memory
// is used up), so each test knows its data is larger than the limit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_failure.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/io.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/allocation_limit.hpp"

namespace pbvr {
namespace {

namespace fs = std::filesystem;
using test::AllocationLimit;

// Above every message and path string, below every array the tests allocate.
constexpr std::size_t kLimit = 16 << 10;

// The message of the OutOfMemoryError that `work` throws under `limitBytes`;
// a test failure (and "") when it throws something else or nothing.
template <typename Work>
std::string outOfMemoryMessage(Work&& work, std::size_t limitBytes = kLimit) {
  try {
    const AllocationLimit limit(limitBytes);
    static_cast<void>(work());
  } catch (const OutOfMemoryError& error) {
    return error.what();
  } catch (const std::exception& error) {
    ADD_FAILURE() << "not an OutOfMemoryError: " << error.what();
    return "";
  }
  ADD_FAILURE() << "no error under a limit of " << limitBytes << " bytes";
  return "";
}

// The graded box of 10^3 cubes: 6000 tets, 1331 points (arrays of 20 to 96 KiB).
TetMesh box() {
  return makeGradedBoxMesh({.cubesPerAxis = 10});
}

class OutOfMemory : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const {
    return (fs::path(testing::TempDir()) / ("pbvr_oom_" + name)).string();
  }
};

TEST(AllocationFailure, BadAllocAndLengthErrorBecomeOutOfMemoryErrorOthersPass) {
  const auto badAlloc = [] { throw std::bad_alloc(); };
  EXPECT_THROW(detail::convertAllocationFailure("the data", badAlloc), OutOfMemoryError);
  try {
    detail::convertAllocationFailure("the 3 MiB of data", [] {
      std::vector<double> values;
      values.reserve(values.max_size() + 1);  // std::length_error
    });
    ADD_FAILURE() << "no error";
  } catch (const OutOfMemoryError& error) {
    EXPECT_EQ(std::string(error.what()),
              "the 3 MiB of data could not be allocated (larger than a host array can be)");
  }
  const auto invalid = [] { throw InvalidMeshError("bad"); };
  EXPECT_THROW(detail::convertAllocationFailure("the data", invalid), InvalidMeshError);
  EXPECT_EQ(detail::convertAllocationFailure("the data", [] { return 7; }), 7);
}

TEST_F(OutOfMemory, SceneConstruction) {
  const TetMesh mesh = box();
  EXPECT_EQ(outOfMemoryMessage([&] { return Scene(mesh.view(), "radial"); }),
            "the scene's copy of the mesh (1331 points, 6000 cells, about 0 MiB) could not be "
            "allocated (out of host memory)");
  EXPECT_NO_THROW(Scene(mesh.view(), "radial"));
}

TEST_F(OutOfMemory, MeshGenerator) {
  EXPECT_EQ(outOfMemoryMessage(box),
            "the graded box mesh of 6000 tetrahedra could not be allocated (out of host memory)");
}

TEST_F(OutOfMemory, MeshFilesReadAndWritten) {
  const TetMesh mesh = box();
  const std::string pbvm = path("box.pbvm");
  EXPECT_EQ(outOfMemoryMessage([&] {
              writePbvrMesh(pbvm, mesh);
              return 0;
            }),
            "the text written to '" + pbvm + "' could not be allocated (out of host memory)");
  writePbvrMesh(pbvm, mesh);
  const std::string expected =
      "the mesh read from '" + pbvm + "' could not be allocated (out of host memory)";
  EXPECT_EQ(outOfMemoryMessage([&] { return readPbvrMesh(pbvm); }), expected);
  EXPECT_EQ(outOfMemoryMessage([&] { return readMesh(pbvm); }), expected);

  // AVS UCD: the same points and tets, one node value each.
  const std::string inp = path("box.inp");
  {
    std::ofstream file(inp);
    file << mesh.pointCount() << ' ' << mesh.cellCount() << " 1 0 0\n";
    for (std::int64_t p = 0; p < mesh.pointCount(); ++p)
      file << p + 1 << ' ' << mesh.xyz[3 * p] << ' ' << mesh.xyz[3 * p + 1] << ' '
           << mesh.xyz[3 * p + 2] << '\n';
    for (std::int64_t c = 0; c < mesh.cellCount(); ++c)
      file << c + 1 << " 0 tet " << mesh.tets[4 * c] + 1 << ' ' << mesh.tets[4 * c + 1] + 1 << ' '
           << mesh.tets[4 * c + 2] + 1 << ' ' << mesh.tets[4 * c + 3] + 1 << '\n';
    file << "1 1\ns, unit\n";
    for (std::int64_t p = 0; p < mesh.pointCount(); ++p) file << p + 1 << " 0.5\n";
  }
  ASSERT_EQ(readAvsUcd(inp).cellCount(), 6000);
  EXPECT_EQ(outOfMemoryMessage([&] { return readAvsUcd(inp); }),
            "the mesh read from '" + inp + "' could not be allocated (out of host memory)");
}

TEST_F(OutOfMemory, TransferFunctionFile) {
  // 2000 control points: a text of about 50 KiB.
  const std::string file = path("tf.txt");
  {
    std::ofstream out(file);
    for (int i = 0; i < 2000; ++i) out << i / 1999.0 << " 0.5 0.5 0.5 0.5\n";
  }
  ASSERT_NO_THROW(TransferFunction::load(file));
  EXPECT_EQ(outOfMemoryMessage([&] { return TransferFunction::load(file); }),
            "the text of '" + file + "' could not be allocated (out of host memory)");
}

TEST_F(OutOfMemory, PortableFloatMap) {
  const std::string file = path("image.pfm");
  writePfm(file, Image(128, 128));
  EXPECT_EQ(outOfMemoryMessage([&] { return readPfm(file); }),
            "the 128x128 image of " + file + " could not be allocated (out of host memory)");
}

TEST_F(OutOfMemory, RenderedImageAndTheProgressiveRunKeepsItsFrames) {
  const TetMesh mesh = box();
  const Scene scene(mesh.view(), "radial");
  TransferFunction tf = TransferFunction::preset("rainbow", 0.5f);
  tf.setRange(scene.scalarMin(), scene.scalarMax());
  Camera camera;
  camera.eye = {0.0, 0.0, 5.0};
  RenderSettings small;
  small.width = small.height = 16;
  small.particleBudget = 20'000;
  small.threads = 1;  // the limit holds on this thread only
  RenderSettings large = small;
  large.width = large.height = 64;  // a 64 KiB image

  Renderer renderer(BackendKind::Cpu);
  EXPECT_EQ(outOfMemoryMessage([&] { return renderer.render(scene, tf, camera, large); }),
            "the 64x64 image (0 MiB) could not be allocated (out of host memory)");

  ProgressiveRenderer progressive(BackendKind::Cpu);
  progressive.renderNext(scene, tf, camera, small);
  const Image firstFrame = progressive.average();
  // The 64 KiB frame renders within 100 KiB; the new run's 224 KiB of sums and
  // squared deviations do not.
  EXPECT_EQ(outOfMemoryMessage(
                [&] { return progressive.renderNext(scene, tf, camera, large).width; }, 100 << 10),
            "the running mean and variance of the 64x64 image (0 MiB) could not be allocated (out "
            "of host memory)");
  EXPECT_EQ(progressive.frameCount(), 1);
  EXPECT_EQ(progressive.average().pixels, firstFrame.pixels);
}

}  // namespace
}  // namespace pbvr
