#include "planner_factory.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dsgx/baselines/mesh_frontier_planner.h"
#include "dsgx/baselines/random_planner.h"
#include "dsgx/baselines/voxel_frontier_planner.h"
#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/render/sensor.h"
#include "dsgx/rooms/rooms_config.h"
#include "dsgx/ssmi/ssmi_planner.h"

namespace dsgx::app {

planner::ClearanceConfig clearanceConfig(const AppConfig& cfg, const mesh::Scene& scene) {
  planner::ClearanceConfig c = cfg.planner.clearance;
  c.robot_radius_m = scene.ground_truth.robot.radius_m;
  c.max_height_m = scene.ground_truth.robot.height_m;
  return c;
}

planner::DsgPlannerConfig plannerConfig(const AppConfig& cfg, const mesh::Scene& scene,
                                        std::uint64_t seed) {
  planner::DsgPlannerConfig p = cfg.planner;
  const render::Intrinsics intr = render::Intrinsics::fromConfig(cfg.sensor.camera);
  p.viewpoints.horizontal_fov_deg = cfg.sensor.camera.horizontal_fov_deg;
  p.viewpoints.vertical_fov_deg = intr.verticalFovDeg();
  p.viewpoints.camera_height_m = cfg.agent.camera_height_m;
  p.viewpoints.camera_pitch_rad = cfg.agent.camera_pitch_rad;
  p.viewpoints.min_range_m = cfg.sensor.camera.min_range_m;
  p.viewpoints.max_range_m = cfg.sensor.camera.max_range_m;
  p.viewpoints.seed = seed + p.viewpoints.seed;
  p.tsp.seed = seed + p.tsp.seed;
  p.navigation.seed = seed + p.navigation.seed;
  p.clearance = clearanceConfig(cfg, scene);
  p.place_graph.robot_radius_m = scene.ground_truth.robot.radius_m;
  // The utility's uncertain band: this run's map's single observations (band_from_map).
  planner::useMapBand(p.utility, cfg.front_end.map, "planner.utility");
  return p;
}

std::vector<std::string> plannerNames() {
  // Baselines add their names here, in the order of the comparison table's columns.
  return {"dsg", "voxel-frontier", "mesh-frontier", "ssmi", "random"};
}

std::unique_ptr<planner::Planner> makePlanner(const std::string& name, const AppConfig& cfg,
                                              const mesh::Scene& scene, std::uint64_t seed,
                                              core::Timings* timings) {
  if (name == "dsg") {
    if (cfg.planner.frontier_fallback && cfg.planner.frontier_source == "clusters" &&
        !cfg.dsg.frontiers.enable)
      throw InputError("dsg.frontiers.enable is false, but planner.frontier_source 'clusters' "
                       "takes the fallback's candidates from the DSG's frontier nodes");
    return std::make_unique<planner::DsgPlanner>(
        plannerConfig(cfg, scene, seed), rooms::makeObjectRoomModel(cfg.dsg.rooms, "dsg.rooms"),
        timings);
  }
  // Baselines: one branch each, below.
  if (name == "voxel-frontier" || name == "mesh-frontier" || name == "random") {
    // Frontier baselines and the random floor: their own sections, the DSG planner's
    // navigation, clearance, place graph, camera and TSP (baselines::sharedSetup).
    const baselines::SharedSetup shared = baselines::sharedSetup(plannerConfig(cfg, scene, seed));
    baselines::VoxelFrontierConfig vf = cfg.voxel_frontier;
    vf.views.seed += seed;
    if (name == "voxel-frontier")
      return std::make_unique<baselines::VoxelFrontierPlanner>(vf, shared, timings);
    if (name == "mesh-frontier") {
      baselines::MeshFrontierConfig mf = cfg.mesh_frontier;
      mf.seed += seed;
      return std::make_unique<baselines::MeshFrontierPlanner>(mf, shared, timings);
    }
    baselines::RandomPlannerConfig rc = cfg.random_planner;
    rc.seed += seed;
    return std::make_unique<baselines::RandomPlanner>(rc, vf, shared, timings);
  }
  if (name == "ssmi") {
    // SSMI: its own section, the DSG planner's navigation, the sensor's camera for its rays.
    const planner::DsgPlannerConfig p = plannerConfig(cfg, scene, seed);
    if (cfg.ssmi.octree.num_classes != static_cast<int>(mesh::classCount()))
      throw InputError(fmt::format("config key 'ssmi.octree.num_classes': {} is not the label "
                                   "set's {} classes", cfg.ssmi.octree.num_classes, mesh::classCount()));
    ssmi::SsmiCamera camera;
    camera.intrinsics = render::Intrinsics::fromConfig(cfg.sensor.camera);
    camera.max_range_m = cfg.sensor.camera.max_range_m;
    camera.camera_height_m = cfg.agent.camera_height_m;
    camera.camera_pitch_rad = cfg.agent.camera_pitch_rad;
    ssmi::SsmiConfig sc = cfg.ssmi;
    sc.seed += seed;  // its fail-safe random goal, like the other planners' random choices
    return std::make_unique<ssmi::SsmiPlanner>(
        sc, camera, ssmi::SsmiNavigation{p.navigation, p.place_graph, p.clearance}, timings);
  }
  throw InputError(fmt::format("--planner '{}': unknown planner (available: {})", name,
                               fmt::join(plannerNames(), ", ")));
}

}  // namespace dsgx::app
