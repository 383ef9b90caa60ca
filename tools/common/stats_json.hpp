// FrameStats as JSON, for the tools' --stats (the library itself writes no JSON).
//
// One object, keys in this order and with these names (scripts read them):
// backend, device, cells, cells_skipped, density, expected_candidates,
// density_scale, budget_capped, budget_reused, particles_generated,
// particles_culled, particles_emitted, particles_projected, bytes_uploaded,
// bytes_downloaded, bytes_converted, gpu_ms, frames_accumulated,
// estimated_rmse (null before 2 frames), stopped_by (null for one frame), region_frames, ms (stage
// name -> milliseconds, in pipeline order) and total_ms; a frame rendered over MPI ranks adds ranks
// (their number) and cells_per_rank (the cells each rank rendered, a list in rank order). JSON has
// no NaN or infinity: those become null.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pbvr/stats.hpp"

namespace pbvr::tools {

/// The object on one line, without a trailing newline. `cellsPerRank`: a
/// distributed frame's cells by rank (empty: one process, no such keys).
std::string statsJson(const FrameStats& stats, const std::vector<std::int64_t>& cellsPerRank = {});

}  // namespace pbvr::tools
