// pbvr-rfa built without CUDA: the CPU path only.
#include "treatment.hpp"

namespace rfa::app {

bool gpuAvailable() {
  return false;
}

std::unique_ptr<TreatmentRun> makeGpuRun(const Mesh&, const Tissue&, const Treatment&) {
  return nullptr;
}

}  // namespace rfa::app
