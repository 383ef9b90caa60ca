// pbvr: FrameStats lookup.
#include "pbvr/stats.hpp"

#include <string>

namespace pbvr {

double FrameStats::stage(const std::string& name) const {
  for (const auto& [stageName, milliseconds] : stageMs) {
    if (stageName == name) return milliseconds;
  }
  return 0.0;
}

}  // namespace pbvr
