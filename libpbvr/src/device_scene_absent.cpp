// pbvr: stand-in for device Scenes when the library is built without CUDA.
#include "device_scene.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {

Scene DeviceSceneBuilder::mesh(const PointsView&, const TetsView&) {
  throw UnsupportedError("this pbvr was built without CUDA: arrays in GPU memory cannot be read");
}

Scene DeviceSceneBuilder::withField(const Scene&, const FieldView&, bool) {
  throw UnsupportedError("this pbvr was built without CUDA: arrays in GPU memory cannot be read");
}

}  // namespace pbvr::detail
