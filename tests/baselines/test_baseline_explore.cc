// A short exploration of the studio with each baseline through the real sensor (320 x 240),
// front end, DSG and navigation: it must observe more than the start's look-around did, send
// the robot to goals, and give the same trajectory for the same seed.
#include <gtest/gtest.h>

#include <memory>

#include "dsgx/baselines/mesh_frontier_planner.h"
#include "dsgx/baselines/random_planner.h"
#include "dsgx/baselines/voxel_frontier_planner.h"
#include "dsgx/builder/mapping_session.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/planner/exploration.h"

namespace dsgx::baselines {
namespace {

struct Run {
  std::vector<builder::TrajectorySample> trajectory;
  planner::ExplorationResult result;
  std::size_t observed_after_turn = 0;
  std::size_t observed_end = 0;
};

std::unique_ptr<planner::Planner> makeBaseline(const std::string& name, const SharedSetup& shared,
                                               std::uint64_t seed) {
  VoxelFrontierConfig vf;
  vf.views.seed += seed;
  if (name == "voxel-frontier") return std::make_unique<VoxelFrontierPlanner>(vf, shared);
  if (name == "voxel-frontier-tsp") {
    vf.mode = "tsp";
    return std::make_unique<VoxelFrontierPlanner>(vf, shared);
  }
  if (name == "mesh-frontier") {
    MeshFrontierConfig mf;
    mf.seed += seed;
    return std::make_unique<MeshFrontierPlanner>(mf, shared);
  }
  RandomPlannerConfig rc;
  rc.seed += seed;
  return std::make_unique<RandomPlanner>(rc, vf, shared);
}

Run explore(const std::string& name, double budget_s, std::uint64_t seed) {
  static const mesh::Scene scene = mesh::loadScene("studio", {});
  render::SensorConfig sensor;
  sensor.camera.width_px = 320;
  sensor.camera.height_px = 240;
  sensor.noise.depth_noise_coeff_per_m = 0.0025;
  sensor.noise.seed = seed;
  builder::MappingSession session(scene, sensor, {});
  const mesh::StartPose start = *scene.ground_truth.start;
  builder::SimulatedAgent agent({}, {start.position.head<2>(), start.yaw_rad}, start.position.z());
  planner::DsgPlannerConfig pc;
  pc.navigation.seed += seed;
  pc.tsp.seed += seed;
  pc.clearance.robot_radius_m = scene.ground_truth.robot.radius_m;
  pc.clearance.max_height_m = scene.ground_truth.robot.height_m;
  pc.place_graph.robot_radius_m = scene.ground_truth.robot.radius_m;
  const SharedSetup shared = sharedSetup(pc);
  const std::unique_ptr<planner::Planner> baseline = makeBaseline(name, shared, seed);
  planner::ExplorationConfig ec;
  ec.budget_s = budget_s;
  planner::ExplorationLoop loop(ec, session, agent, *baseline, pc.clearance, nullptr);
  Run run;
  const double turn_s = ec.initial_turn_rad / builder::AgentConfig{}.max_turn_rate_rad_s + 0.5;
  run.result = loop.run({}, [&](double t_s) {
    if (run.observed_after_turn == 0 && t_s >= turn_s)
      run.observed_after_turn = session.frontEnd().map().observedVoxelCount();
  });
  session.finish();
  run.observed_end = session.frontEnd().map().observedVoxelCount();
  run.trajectory = session.trajectory();
  return run;
}

void expectExploresDeterministically(const std::string& name) {
  const Run a = explore(name, 30.0, 2);
  ASSERT_GT(a.observed_after_turn, 0u);
  EXPECT_GT(a.result.goals.size(), 1u) << name << ": stop " << a.result.stop_reason;
  EXPECT_GT(static_cast<double>(a.observed_end), 1.2 * static_cast<double>(a.observed_after_turn))
      << name << ": " << a.observed_after_turn << " -> " << a.observed_end;
  for (const auto& d : a.result.decisions) EXPECT_NE(d.status, "aborted");
  // Frontier planners keep no map of their own: their upkeep is only the timing itself.
  EXPECT_LT(a.result.upkeep_cpu_s, 0.01) << name;
  const Run b = explore(name, 30.0, 2);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size()) << name;
  for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    ASSERT_TRUE(a.trajectory[i].T_world_sensor.isApprox(b.trajectory[i].T_world_sensor, 0.0))
        << name << " frame " << i;
}

TEST(BaselineExplore, VoxelFrontierCostUtility) { expectExploresDeterministically("voxel-frontier"); }
TEST(BaselineExplore, VoxelFrontierTsp) { expectExploresDeterministically("voxel-frontier-tsp"); }
TEST(BaselineExplore, MeshFrontier) { expectExploresDeterministically("mesh-frontier"); }
TEST(BaselineExplore, Random) { expectExploresDeterministically("random"); }

}  // namespace
}  // namespace dsgx::baselines
