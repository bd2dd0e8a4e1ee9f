// End-to-end exploration: the scene-graph planner explores a scene it has never seen, through
// the real sensor (depth noise and label confusion on), front end and DSG stages: a small
// generated office must have every room found, the studio the rooms its segmentation can
// separate; the same seed must give the same trajectory and the same DSG.
#include <gtest/gtest.h>

#include <regex>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/eval/observed_floor.h"
#include "dsgx/mesh/office_generator.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/exploration.h"

namespace dsgx::planner {
namespace {

struct Explored {
  std::vector<builder::TrajectorySample> trajectory;
  std::string dsg_json;
  ExplorationResult result;
  eval::DsgMetrics metrics;
};

Explored explore(const mesh::Scene& scene, double budget_s, std::uint64_t seed,
                 const DsgPlannerConfig& base = {}) {
  render::SensorConfig sensor;
  sensor.noise.depth_noise_coeff_per_m = 0.0025;
  sensor.noise.label_confusion_probability = 0.1;
  sensor.noise.seed = seed;
  DsgPlannerConfig pc = base;
  pc.viewpoints.seed += seed;
  pc.tsp.seed += seed;
  pc.navigation.seed += seed;
  builder::SessionConfig session_config;
  session_config.dsg.frontiers = frontierLayerFor(pc.clearance);  // the fallback's frontier nodes
  builder::MappingSession session(scene, sensor, session_config);
  const mesh::StartPose start = *scene.ground_truth.start;
  builder::SimulatedAgent agent({}, {start.position.head<2>(), start.yaw_rad}, start.position.z());
  DsgPlanner planner(pc);
  ExplorationConfig ec;
  ec.budget_s = budget_s;
  ExplorationLoop loop(ec, session, agent, planner, pc.clearance, nullptr);
  Explored out;
  out.result = loop.run({});
  session.finish();
  out.trajectory = session.trajectory();
  out.dsg_json = dsg::dumpDsg(session.dsg().graph());
  const auto& m = session.frontEnd().mesh();
  eval::ObservedMesh observed;
  for (const auto& v : m.vertices) observed.vertices.push_back(v.cast<double>());
  observed.faces = m.triangles;
  observed.classes = m.classes;
  const eval::EvalConfig ecfg;
  out.metrics = eval::evaluateDsg(session.dsg().graph(), scene.ground_truth,
                                  eval::observeFloor(observed, scene.ground_truth, ecfg), ecfg);
  return out;
}

Explored explore(const std::string& scene_name, double budget_s, std::uint64_t seed) {
  return explore(mesh::loadScene(scene_name, {}), budget_s, seed);
}

// The studio's three counted rooms: room segmentation finds two of them even from the
// exhaustive tour (`dsgx map --tour`: coverage 0.67), so the explorer is held to that; the
// issue's "every room" waits for the segmentation (README, exploration targets).
TEST(Exploration, FindsTheStudiosRoomsAndObjects) {
  const Explored run = explore("studio", 240.0, 0);
  EXPECT_NE(run.result.stop_reason, "unreachable");
  EXPECT_GT(run.result.decisions.size(), 10u);
  EXPECT_GE(run.metrics.rooms.matched, 2u)
      << run.metrics.rooms.matched << " of " << run.metrics.rooms.gt_count << " rooms ("
      << run.metrics.rooms.count << " in the DSG); stop " << run.result.stop_reason << " after "
      << run.trajectory.back().t_s << " s";
  EXPECT_GT(run.metrics.objects.coverage, 0.5);
  EXPECT_GT(run.metrics.objects.precision, 0.8);
}

// A generated 60 m2 office floor (a corridor and three rooms, each behind its own door; the
// exhaustive tour finds them all): the explorer must find every room within its budget of
// 240 s of simulated time, with a reachable goal to the end. The stop is the budget or no
// candidates: on the generated offices the places keep candidates above the utility's epsilon
// until the budget (README, exploration figures), unlike the studio.
TEST(Exploration, FindsEveryRoomOfASmallGeneratedOffice) {
  mesh::OfficeConfig office;
  office.area_m2 = 60.0;
  office.seed = 1;
  const mesh::Scene scene = mesh::generateOffice(office);
  ASSERT_EQ(scene.ground_truth.countedRooms(), 4u);
  const Explored run = explore(scene, 240.0, 0);
  EXPECT_EQ(run.metrics.rooms.gt_count, 4u);
  EXPECT_EQ(run.metrics.rooms.matched, run.metrics.rooms.gt_count)
      << run.metrics.rooms.count << " DSG rooms; stop " << run.result.stop_reason << " after "
      << run.trajectory.back().t_s << " s";
  EXPECT_TRUE(run.result.stop_reason == "no_candidates" || run.result.stop_reason == "budget")
      << run.result.stop_reason << " after " << run.trajectory.back().t_s << " s: "
      << (run.result.decisions.empty() ? "" : run.result.decisions.back().message);
  EXPECT_GT(run.metrics.objects.precision, 0.8);
}

// The coarse pass (planner.coarse_epsilon_nats): goals above the coarse threshold first, then
// the driving-height frontier, then the residues between ε and the threshold. Read back from
// the decision log: each goal's utility lies in the range of the pass that chose it, every
// pass is used, and the floor's rooms are all found as with the pass off.
TEST(Exploration, CoarsePassChoosesLargeUtilitiesFirst) {
  mesh::OfficeConfig office;
  office.area_m2 = 60.0;
  office.seed = 1;
  const mesh::Scene scene = mesh::generateOffice(office);
  DsgPlannerConfig pc;
  pc.coarse_epsilon_nats = 200.0;
  const Explored run = explore(scene, 240.0, 0, pc);
  const std::regex goal(R"(goal \S+ \(utility ([0-9.]+)\))");
  std::size_t coarse = 0, fine = 0, frontier = 0;
  for (const auto& d : run.result.decisions) {
    std::smatch m;
    if (!std::regex_search(d.message, m, goal)) continue;
    const double u = std::stod(m[1]);
    if (d.message.starts_with("coarse: ")) {
      ++coarse;
      EXPECT_GT(u, pc.coarse_epsilon_nats) << d.message;
    } else if (d.message.starts_with("fine (")) {
      ++fine;
      EXPECT_GT(u, pc.utility.epsilon - 0.05) << d.message;
      EXPECT_LE(u, pc.coarse_epsilon_nats + 0.05) << d.message;
    } else {
      ASSERT_TRUE(d.message.starts_with("frontier (")) << d.message;
      ++frontier;
    }
  }
  EXPECT_GT(coarse, 0u);
  EXPECT_GT(fine + frontier, 0u);
  EXPECT_EQ(run.metrics.rooms.matched, run.metrics.rooms.gt_count)
      << run.metrics.rooms.count << " DSG rooms; stop " << run.result.stop_reason;
}

TEST(Exploration, SameSeedSameTrajectoryAndGraph) {
  const Explored a = explore("studio", 60.0, 3);
  const Explored b = explore("studio", 60.0, 3);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    ASSERT_TRUE(a.trajectory[i].T_world_sensor.isApprox(b.trajectory[i].T_world_sensor, 0.0)) << i;
  EXPECT_EQ(a.dsg_json, b.dsg_json);
}

}  // namespace
}  // namespace dsgx::planner
