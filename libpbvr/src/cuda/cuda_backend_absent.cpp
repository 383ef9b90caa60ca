// pbvr: stand-in when the library is built without CUDA.
#include "backend.hpp"
#include "pbvr/error.hpp"

namespace pbvr::detail {

int cudaDeviceCount() {
  return 0;
}

PointerMemory pointerMemory(const void*, int*) {
  return PointerMemory::Host;
}

int currentCudaDevice() {
  return 0;
}

void setCudaDevice(int) {
  throw BackendUnavailableError("this pbvr was built without CUDA: there is no device to use");
}

void copyFromDevice(const Rgba*, std::size_t, Rgba*) {
  throw BackendUnavailableError("this pbvr was built without CUDA: there is no device image");
}

std::unique_ptr<Backend> makeCudaBackend(void*) {
  throw BackendUnavailableError(
      "the CUDA backend is not available: this pbvr was built without CUDA (PBVR_WITH_CUDA=OFF)");
}

}  // namespace pbvr::detail
