// tools/common/stats_json: the --stats object, its keys, their order and null
// for what JSON cannot hold.
#include "stats_json.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>

namespace {

pbvr::FrameStats sampleStats() {
  pbvr::FrameStats stats;
  stats.backend = "cpu";
  stats.device = "2 threads \"x\"\n";
  stats.cells = 12936;
  stats.cellsSkipped = 1;
  stats.density = "opacity";
  stats.expectedCandidates = 1234.5;
  stats.densityScale = 0.25;
  stats.budgetReused = true;
  stats.particlesGenerated = 1000;
  stats.particlesCulled = 2;
  stats.particlesEmitted = 900;
  stats.particlesProjected = 800;
  stats.stageMs = {{"generate", 1.5}, {"project", 0.125}};
  stats.totalMs = 2.0;
  return stats;
}

TEST(StatsJson, KeysInTheDocumentedOrder) {
  const auto json = nlohmann::ordered_json::parse(pbvr::tools::statsJson(sampleStats()));
  std::vector<std::string> keys;
  for (const auto& item : json.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"backend",
                                            "device",
                                            "cells",
                                            "cells_skipped",
                                            "density",
                                            "expected_candidates",
                                            "density_scale",
                                            "budget_capped",
                                            "budget_reused",
                                            "particles_generated",
                                            "particles_culled",
                                            "particles_emitted",
                                            "particles_projected",
                                            "bytes_uploaded",
                                            "bytes_downloaded",
                                            "bytes_converted",
                                            "gpu_ms",
                                            "frames_accumulated",
                                            "estimated_rmse",
                                            "stopped_by",
                                            "region_frames",
                                            "ms",
                                            "total_ms"}));
  std::vector<std::string> stages;
  for (const auto& item : json["ms"].items()) stages.push_back(item.key());
  EXPECT_EQ(stages, (std::vector<std::string>{"generate", "project"}));
}

TEST(StatsJson, ValuesRoundTrip) {
  const auto json = nlohmann::json::parse(pbvr::tools::statsJson(sampleStats()));
  EXPECT_EQ(json["backend"], "cpu");
  EXPECT_EQ(json["device"], "2 threads \"x\"\n");
  EXPECT_EQ(json["cells"], 12936);
  EXPECT_EQ(json["cells_skipped"], 1);
  EXPECT_EQ(json["density"], "opacity");
  EXPECT_EQ(json["expected_candidates"], 1234.5);
  EXPECT_EQ(json["density_scale"], 0.25);
  EXPECT_EQ(json["budget_capped"], true);
  EXPECT_EQ(json["budget_reused"], true);
  EXPECT_EQ(json["particles_generated"], 1000);
  EXPECT_EQ(json["particles_culled"], 2);
  EXPECT_EQ(json["particles_emitted"], 900);
  EXPECT_EQ(json["particles_projected"], 800);
  EXPECT_EQ(json["ms"]["generate"], 1.5);
  EXPECT_EQ(json["ms"]["project"], 0.125);
  EXPECT_EQ(json["total_ms"], 2.0);
}

TEST(StatsJson, OneCompactLine) {
  pbvr::FrameStats stats;
  stats.backend = "cpu";
  const std::string text = pbvr::tools::statsJson(stats);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_EQ(text.rfind("{\"backend\":\"cpu\",", 0), 0u);
  EXPECT_NE(text.find("\"budget_capped\":false,\"budget_reused\":false"), std::string::npos);
  EXPECT_NE(text.find("\"ms\":{}"), std::string::npos);
}

TEST(StatsJson, NonFiniteNumbersAreNull) {
  pbvr::FrameStats stats;
  stats.expectedCandidates = std::numeric_limits<double>::quiet_NaN();
  stats.densityScale = std::numeric_limits<double>::infinity();
  stats.stageMs = {{"sort", -std::numeric_limits<double>::infinity()}};
  stats.totalMs = std::numeric_limits<double>::quiet_NaN();
  const auto json = nlohmann::json::parse(pbvr::tools::statsJson(stats));
  EXPECT_TRUE(json["expected_candidates"].is_null());
  EXPECT_TRUE(json["density_scale"].is_null());
  EXPECT_TRUE(json["ms"]["sort"].is_null());
  EXPECT_TRUE(json["total_ms"].is_null());
}

}  // namespace

TEST(StatsJson, RanksAndCellsPerRankCloseADistributedFrame) {
  const auto one = nlohmann::ordered_json::parse(pbvr::tools::statsJson(sampleStats()));
  EXPECT_FALSE(one.contains("ranks"));
  EXPECT_FALSE(one.contains("cells_per_rank"));
  const auto json =
      nlohmann::ordered_json::parse(pbvr::tools::statsJson(sampleStats(), {6000, 6936}));
  EXPECT_EQ(json["ranks"], 2);
  EXPECT_EQ(json["cells_per_rank"], nlohmann::ordered_json({6000, 6936}));
  EXPECT_EQ(std::prev(json.end()).key(), "cells_per_rank");
}
