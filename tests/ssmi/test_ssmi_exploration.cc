// A short studio exploration with the SSMI baseline through the real sensor, front end and DSG
// stages and the shared navigation: it must integrate its octree from the loop's frames, find
// frontiers, reach goals chosen by information per metre, and map part of the studio.
#include <gtest/gtest.h>

#include <iostream>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/planner/exploration.h"
#include "dsgx/ssmi/ssmi_planner.h"

namespace dsgx::ssmi {
namespace {

TEST(SsmiExploration, ExploresTheStudio) {
  const mesh::Scene scene = mesh::loadScene("studio", {});
  render::SensorConfig sensor;
  sensor.camera.width_px = 320;  // a quarter of the pixels: the test's budget
  sensor.camera.height_px = 240;
  sensor.noise.depth_noise_coeff_per_m = 0.0025;
  sensor.noise.label_confusion_probability = 0.1;
  builder::MappingSession session(scene, sensor, {});
  const mesh::StartPose start = *scene.ground_truth.start;
  builder::AgentConfig agent_config;
  builder::SimulatedAgent agent(agent_config, {start.position.head<2>(), start.yaw_rad},
                                start.position.z());
  SsmiCamera camera;
  camera.intrinsics = render::Intrinsics::fromConfig(sensor.camera);
  camera.max_range_m = sensor.camera.max_range_m;
  camera.camera_height_m = agent_config.camera_height_m;
  camera.camera_pitch_rad = agent_config.camera_pitch_rad;
  SsmiConfig config;
  config.integration_pixel_stride = 2;  // the same rays as stride 4 at 640 x 480
  SsmiNavigation nav;
  SsmiPlanner planner(config, camera, nav);
  planner::ExplorationConfig ec;
  ec.budget_s = 40.0;
  planner::ExplorationLoop loop(ec, session, agent, planner, nav.clearance, nullptr);
  const planner::ExplorationResult result = loop.run({});
  session.finish();

  EXPECT_GT(planner.octree().stats().leaves, 1000u);
  std::size_t found = 0;
  for (const auto& d : result.decisions) found += d.status == "goal_found" ? 1 : 0;
  EXPECT_GE(found, 2u) << result.stop_reason;
  EXPECT_GT(agent.distanceTravelledM(), 2.0);
  // The octree integration of every frame (hundreds of rays each) is timed as SSMI's own map
  // upkeep, apart from its decision time.
  EXPECT_GT(result.upkeep_cpu_s, 0.1);
  // The 2D projection at each decision is decision time, also reported apart as map work.
  EXPECT_GT(result.decision_map_cpu_s, 0.0);
  EXPECT_LT(result.decision_map_cpu_s, result.decision_cpu_s);
  EXPECT_EQ(result.decision_map_cpu_s, planner.decisionMapCpuS());
  ASSERT_FALSE(result.decisions.empty());
  EXPECT_NE(result.decisions.front().message.find("frontiers"), std::string::npos);
  // The camera's own cell, crossed by every ray of the last frame, is free.
  const auto cell = planner.octree().findCell(session.trajectory().back().T_world_sensor.translation());
  ASSERT_TRUE(cell.has_value());
  EXPECT_LT(cell->occupancyProbability(), 0.5);
  if (HasFailure())
    for (const auto& d : result.decisions)
      std::cout << d.t_s << " s, " << d.cpu_s * 1e3 << " ms: " << d.status << ": " << d.message << "\n";
}

}  // namespace
}  // namespace dsgx::ssmi
