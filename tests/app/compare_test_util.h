#pragma once
// Hand-written run folders for the comparison tests: a metrics.json / summary.json pair with
// chosen numbers, as `dsgx explore` would leave them.
#include <filesystem>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "compare_manifest.h"
#include "compare_pool.h"
#include "dsgx/core/io.h"

namespace dsgx::app::test {

inline CompareRun fixtureRun(const std::string& scene, const std::string& planner,
                             std::uint64_t seed, double budget_s = 60.0) {
  CompareRun r;
  r.scene = scene;
  r.planner = planner;
  r.seed = seed;
  r.budget_s = budget_s;
  r.profile = "quick";
  r.out = scene + "/" + planner + "/" + std::to_string(seed);
  r.argv = {"/bin/true", planner, std::to_string(seed)};
  return r;
}

// Metrics with every Table 7.1 key; the named ones set.
inline nlohmann::json fixtureMetrics(double room_precision, double object_error_m,
                                     std::size_t objects_matched = 10) {
  return {{"rooms", {{"precision", room_precision}, {"coverage", 0.5}, {"recall", 0.5},
                     {"connectivity_precision", 1.0}, {"connectivity_recall", 0.5}}},
          {"places", {{"count", 100}, {"edges", 400}, {"avg_degree", 8.0},
                      {"disconnected_fraction", 0.05}, {"clusters_gt5", 1},
                      {"outside_fraction", 0.01}, {"paths_found", 0.7},
                      {"mean_shortest_path_m", 5.0}}},
          {"objects", {{"count", 20}, {"precision", 0.9}, {"coverage", 0.5}, {"recall", 0.6},
                       {"matched", objects_matched}, {"mean_error_m", object_error_m},
                       {"max_error_m", 2 * object_error_m}}}};
}

inline nlohmann::json fixtureSummary(double decision_time_s, const std::string& stop = "budget") {
  return {{"decision_time_s", decision_time_s}, {"sim_time_s", 60.0}, {"wall_time_s", 5.0},
          {"stop_reason", stop}};
}

inline void writeRunFolder(const std::filesystem::path& dir, const CompareRun& run,
                           const nlohmann::json* metrics, const nlohmann::json* summary,
                           int exit_code = 0, const std::string& log = "") {
  const auto d = dir / run.out;
  std::filesystem::create_directories(d);
  if (metrics) core::writeFileAtomic(d / "metrics.json", metrics->dump());
  if (summary) core::writeFileAtomic(d / "summary.json", summary->dump());
  core::writeFileAtomic(d / kRunStatusFile,
                        nlohmann::json{{"exit_code", exit_code}, {"signal", 0}}.dump());
  core::writeFileAtomic(d / kRunLogFile, log);
}

inline std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("dsgx_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace dsgx::app::test
