#pragma once
// The exploration strategies `dsgx explore --planner NAME` (and `dsgx compare`) can run, by
// name. Every strategy shares the sensor, front end, DSG building and navigation; only the
// decision differs, so each is built from the same AppConfig: the DSG planner from `planner`,
// the baselines from their own sections plus the DSG planner's navigation, clearance and
// place-graph sections (plannerConfig), so that navigation is identical for all.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app_config.h"
#include "dsgx/core/timing.h"
#include "dsgx/mesh/scene.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/planner.h"

namespace dsgx::app {

// The DSG planner's configuration for this scene and seed: the camera from the sensor and
// agent sections, the robot's size from the scene's ground truth, seeds offset by `seed`.
// The DSG planner's clearance band for this scene: planner.clearance with the scene robot's
// radius and height (the frontier nodes of the DSG lie in the same band).
planner::ClearanceConfig clearanceConfig(const AppConfig& cfg, const mesh::Scene& scene);

planner::DsgPlannerConfig plannerConfig(const AppConfig& cfg, const mesh::Scene& scene,
                                        std::uint64_t seed);

// Names accepted by makePlanner, in the order `dsgx compare` lists them.
std::vector<std::string> plannerNames();

// Throws InputError naming `--planner` and the available names for an unknown name.
std::unique_ptr<planner::Planner> makePlanner(const std::string& name, const AppConfig& cfg,
                                              const mesh::Scene& scene, std::uint64_t seed,
                                              core::Timings* timings);

}  // namespace dsgx::app
