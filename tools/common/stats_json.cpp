// FrameStats as JSON through nlohmann::ordered_json, which keeps the keys in
// insertion order.
#include "stats_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace pbvr::tools {

namespace {

// nlohmann writes a non-finite double as null too; saying it here keeps the
// promise independent of the library's choice.
nlohmann::ordered_json number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string statsJson(const FrameStats& stats, const std::vector<std::int64_t>& cellsPerRank) {
  nlohmann::ordered_json json;
  json["backend"] = stats.backend;
  json["device"] = stats.device;
  json["cells"] = stats.cells;
  json["cells_skipped"] = stats.cellsSkipped;
  json["density"] = stats.density;
  json["expected_candidates"] = number(stats.expectedCandidates);
  json["density_scale"] = number(stats.densityScale);
  json["budget_capped"] = stats.budgetCapped();
  json["budget_reused"] = stats.budgetReused;
  json["particles_generated"] = stats.particlesGenerated;
  json["particles_culled"] = stats.particlesCulled;
  json["particles_emitted"] = stats.particlesEmitted;
  json["particles_projected"] = stats.particlesProjected;
  json["bytes_uploaded"] = stats.bytesUploaded;
  json["bytes_downloaded"] = stats.bytesDownloaded;
  json["bytes_converted"] = stats.bytesConverted;
  json["gpu_ms"] = number(stats.gpuMs);
  json["frames_accumulated"] = stats.framesAccumulated;
  json["estimated_rmse"] = number(stats.estimatedRmse);
  json["stopped_by"] =
      stats.stoppedBy.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(stats.stoppedBy);
  json["region_frames"] = stats.regionFrames;
  nlohmann::ordered_json& ms = json["ms"] = nlohmann::ordered_json::object();
  for (const auto& [stage, milliseconds] : stats.stageMs) ms[stage] = number(milliseconds);
  json["total_ms"] = number(stats.totalMs);
  if (!cellsPerRank.empty()) {
    json["ranks"] = cellsPerRank.size();
    json["cells_per_rank"] = cellsPerRank;
  }
  // Invalid UTF-8 in a device name is replaced rather than thrown at.
  return json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace pbvr::tools
