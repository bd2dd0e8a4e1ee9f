#pragma once
// The application's configuration document: one section per component, each a typed Config.
// Defaults come from the structs; `--config FILE` then each `--set key=value` is applied, and
// unknown keys or bad values fail naming the key.
//
// One deliberate difference from the components' own defaults: the sensor section starts from
// the exploration scenario (depth noise and ~10 % per-object label confusion, see
// builder::explorationSensorDefaults), so that `dsgx map` (the exhaustive reference), `dsgx explore` and
// `dsgx compare` see the same realistic sensor and the semantic terms have uncertainty to work
// on. `--set sensor.noise.label_confusion_probability=0 --set
// sensor.noise.depth_noise_coeff_per_m=0` turns it off.
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dsgx/baselines/mesh_frontier_planner.h"
#include "dsgx/baselines/random_planner.h"
#include "dsgx/baselines/voxel_frontier_planner.h"
#include "dsgx/builder/dsg_builder.h"
#include "dsgx/builder/mapping_session.h"
#include "dsgx/builder/simulated_agent.h"
#include "dsgx/eval/eval_config.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/importer.h"
#include "dsgx/mesh/office_generator.h"
#include "dsgx/places/front_end.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/exploration.h"
#include "dsgx/render/gl/view_config.h"
#include "dsgx/render/sensor.h"
#include "dsgx/ssmi/ssmi_planner.h"

namespace dsgx::app {

// What every run writes beside the DSG.
struct OutputConfig {
  double coverage_period_s = 5.0;  // simulated time between coverage samples [s]
  double map_px_per_m = 40.0;      // map.png scale [pixels / m] (longer side kept 1200-4000 px)
  bool dsg_with_mesh = false;      // also store the mesh in dsg.json (the `mesh` key)

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("coverage_period_s", coverage_period_s, "simulated time between coverage samples [s]",
            Range{0.1, 3600.0});
    v.field("map_px_per_m", map_px_per_m,
            "map.png scale [pixels / m], within what keeps its longer side 1200-4000 px",
            Range{5.0, 400.0});
    v.field("dsg_with_mesh", dsg_with_mesh, "store the mesh in dsg.json too");
  }
};

struct AppConfig {
  mesh::ImportConfig import;
  mesh::OfficeConfig generator;
  render::SensorConfig sensor = builder::explorationSensorDefaults();
  builder::AgentConfig agent;
  mesh::TourConfig tour;
  places::FrontEndConfig front_end;
  builder::DsgBuilderConfig dsg;
  eval::EvalConfig eval;
  planner::DsgPlannerConfig planner;
  planner::ExplorationConfig exploration;
  baselines::VoxelFrontierConfig voxel_frontier;  // `--planner voxel-frontier` (and random's candidates)
  baselines::MeshFrontierConfig mesh_frontier;    // `--planner mesh-frontier`
  baselines::RandomPlannerConfig random_planner;  // `--planner random`
  ssmi::SsmiConfig ssmi;  // the SSMI baseline (`--planner ssmi`)
  OutputConfig output;
  render::gl::ViewConfig view;

  template <class V>
  void declare(V& v) {
    v.section("import", import);
    v.section("generator", generator);
    v.section("sensor", sensor);
    v.section("agent", agent);
    v.section("tour", tour);
    v.section("front_end", front_end);
    v.section("dsg", dsg);
    v.section("eval", eval);
    v.section("planner", planner);
    v.section("exploration", exploration);
    v.section("voxel_frontier", voxel_frontier);
    v.section("mesh_frontier", mesh_frontier);
    v.section("random_planner", random_planner);
    v.section("ssmi", ssmi);
    v.section("output", output);
    v.section("view", view);
  }
};

AppConfig loadAppConfig(const GlobalOptions& options);

}  // namespace dsgx::app
