#pragma once
// The files every mapping or exploration run writes into its output folder, each atomically
// (a temp file renamed into place), so that an interrupted run leaves complete files only:
//   dsg.json        the scene graph (Spark-DSG 1.1.3 JSON; the mesh too with output.dsg_with_mesh)
//   mesh.ply        the reconstructed metric-semantic mesh
//   trajectory.tum  camera poses (TUM: t x y z qx qy qz qw, optical frame)
//   timing.json     the named timers
//   metrics.json    `dsgx eval`'s metrics against the scene's ground truth
//   coverage.csv    observed volume, objects, rooms and places over simulated time
//   coverage.png    the same, plotted
//   map.png         top-down: mesh, places by room, edges, rooms and labels, objects, the
//                   trajectory, and (explore) the viewpoints and the planned tour
//   summary.json    scene, planner, seed, times, frames, stop reason and what was built
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_config.h"
#include "dsgx/builder/mapping_session.h"
#include "dsgx/core/timing.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/mesh/scene.h"
#include "plan_image.h"

namespace dsgx::app {

struct RunReport {
  std::string planner;  // "exhaustive_tour", "trajectory", or the exploration planner's name
  std::uint64_t seed = 0;
  double wall_time_s = 0.0;
  double decision_time_s = 0.0;
  std::string stop_reason;
  nlohmann::json extra = nlohmann::json::object();  // merged into summary.json
  std::vector<PlanViewpoint> viewpoints;            // drawn in map.png
  std::vector<Eigen::Vector2d> tour;
};

struct RunOutputs {
  eval::DsgMetrics metrics;
  nlohmann::json summary;
};

// Writes every file above into `dir` (created if needed). Returns what metrics.json and
// summary.json hold.
RunOutputs writeRunOutputs(const std::filesystem::path& dir, const mesh::Scene& scene,
                                 const builder::MappingSession& session, const AppConfig& config,
                                 const RunReport& report, core::Timings& timings);

// The one-paragraph summary printed at the end of a run.
std::string describeRun(const std::filesystem::path& dir, const nlohmann::json& summary,
                        const eval::DsgMetrics& metrics);

}  // namespace dsgx::app
