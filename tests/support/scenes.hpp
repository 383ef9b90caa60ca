// Test helpers: meshes and scenes used by several render tests.
#pragma once

#include <cstddef>
#include <vector>

#include "pbvr/io.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/mesh_generators.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"
#include "support/test_data.hpp"

namespace pbvr::test {

/// spx.inp, read once.
inline const TetMesh& spxMesh() {
  static const TetMesh mesh = readMesh(dataFile("spx.inp"));
  return mesh;
}

/// spx.inp's "density" field with the rainbow preset (opacity ramp up to
/// `maxOpacity`) over the field's range: the scene most render tests share.
struct SpxRainbow {
  Scene scene{spxMesh().view(), "density"};
  TransferFunction tf;
  explicit SpxRainbow(float maxOpacity) : tf(TransferFunction::preset("rainbow", maxOpacity)) {
    tf.setRange(scene.scalarMin(), scene.scalarMax());
  }
};

/// Two unit tets on the z axis, one in front of the other as seen from +z:
/// the front one (z in [1, 2]) has scalar 1, the back one (z in [-2, -1]) 0.
inline TetMesh frontAndBackTets() {
  TetMesh mesh;
  mesh.xyz = {-3, -3, 1,  3, -3, 1,  0, 3, 1,  0, 0, 2,    // front
              -3, -3, -2, 3, -3, -2, 0, 3, -2, 0, 0, -1};  // back
  mesh.tets = {0, 1, 2, 3, 4, 5, 6, 7};
  mesh.fields.push_back({"s", {1, 1, 1, 1, 0, 0, 0, 0}});
  return mesh;
}

/// A uniform box of n^3 cubes (6 tets each) whose only field, "x", is the x
/// coordinate: the scalar is spread evenly over the volume.
inline TetMesh xRampBox(int cubesPerAxis) {
  TetMesh mesh = makeGradedBoxMesh({.cubesPerAxis = cubesPerAxis, .volumeDecades = 0.0});
  std::vector<double> x;
  for (std::size_t p = 0; p < mesh.xyz.size(); p += 3) x.push_back(mesh.xyz[p]);
  mesh.fields = {{"x", x}};
  return mesh;
}

}  // namespace pbvr::test
