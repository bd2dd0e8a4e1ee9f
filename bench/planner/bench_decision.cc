// Whole decisions of the DSG planner (planner/dsg_planner.h) at the states an exploration of the
// office really reaches: office_600 is explored by the ExplorationLoop for `budget` simulated
// seconds with the exploration's sensor noise (depth 0.25 %/m, dropout 0.5 %, label confusion
// 10 %, as `dsgx explore`), the library's other defaults and the scene's robot. The exploring
// planner is dsgx's: incremental, its caches (utility regions and block codes, segment checks,
// place-graph trees, sector states) carried from decision to decision and poll to poll. Beside
// each of its decisions, on the same state, a fresh DsgPlanner of the same configuration decides
// too: the thesis's method, a full re-evaluation per decision (the whole utility from the
// voxels, every shortest-path tree anew). The fresh planner has no history (visited targets,
// blacklisted sectors), so its goal may differ; it does the same kind of work.
// Times are the deciding thread's CPU times (the machine is shared), as summary.json counts them.
// Counters: decisions; decision_median_ms / decision_max_ms (plan()); poll_median_ms
// (shouldReplan); full_median_ms (the fresh planner's plan()); full_over_incremental (ratio of
// the medians); share (incremental plan() + polls over the simulated time).
// Args: the simulated budget [s]; 1 to time the fresh planner beside each decision, 0 not to
// (for profiling the exploring planner alone: full_* counters are then 0); the sensor profile:
// 0 full resolution (640 x 480 at 5 Hz), 1 the quick profile of issue 5's office runs (320 x 240
// at 2 Hz: `--set sensor.camera.width_px=320 --set sensor.camera.height_px=240 --set
// agent.frame_rate_hz=2`), whose 1800 s is the target state.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/builder/simulated_agent.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/exploration.h"
#include "dsgx/render/camera.h"
#include "dsgx/rooms/rooms_config.h"

namespace dsgx::planner {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The planner configuration `dsgx explore` derives from the sensor, the agent and the scene.
DsgPlannerConfig plannerConfig(const mesh::Scene& scene, const render::SensorConfig& sensor,
                               const builder::AgentConfig& agent) {
  DsgPlannerConfig p;
  p.viewpoints.horizontal_fov_deg = sensor.camera.horizontal_fov_deg;
  p.viewpoints.vertical_fov_deg = render::Intrinsics::fromConfig(sensor.camera).verticalFovDeg();
  p.viewpoints.camera_height_m = agent.camera_height_m;
  p.viewpoints.camera_pitch_rad = agent.camera_pitch_rad;
  p.viewpoints.min_range_m = sensor.camera.min_range_m;
  p.viewpoints.max_range_m = sensor.camera.max_range_m;
  p.clearance.robot_radius_m = scene.ground_truth.robot.radius_m;
  p.clearance.max_height_m = scene.ground_truth.robot.height_m;
  p.place_graph.robot_radius_m = scene.ground_truth.robot.radius_m;
  return p;
}

// The exploring planner, with a fresh planner's decision timed beside each of its own.
class ComparingPlanner : public Planner {
 public:
  ComparingPlanner(const DsgPlannerConfig& config, const rooms::RoomsConfig& rooms, bool compare)
      : config_(config),
        rooms_(rooms),
        compare_(compare),
        inner_(config, rooms::makeObjectRoomModel(rooms)) {}

  std::string name() const override { return "dsg"; }
  PlanResult plan(const PlannerState& state, const TerminationCondition& stop) override {
    double t0 = threadCpuSeconds();
    PlanResult r = inner_.plan(state, stop);
    decision_ms.push_back(1e3 * (threadCpuSeconds() - t0));
    if (!compare_) return r;
    DsgPlanner fresh(config_, rooms::makeObjectRoomModel(rooms_));
    t0 = threadCpuSeconds();
    fresh.plan(state, stop);
    full_ms.push_back(1e3 * (threadCpuSeconds() - t0));
    return r;
  }
  void goalFinished(const PlannerState& state, bool reached) override {
    inner_.goalFinished(state, reached);
  }
  bool shouldReplan(const PlannerState& state) override {
    const double t0 = threadCpuSeconds();
    const bool r = inner_.shouldReplan(state);
    poll_ms.push_back(1e3 * (threadCpuSeconds() - t0));
    return r;
  }

  std::vector<double> decision_ms, poll_ms, full_ms;

 private:
  DsgPlannerConfig config_;
  rooms::RoomsConfig rooms_;
  bool compare_;
  DsgPlanner inner_;
};

void BM_DecisionIncrementalVsFull(benchmark::State& state) {
  const double budget_s = static_cast<double>(state.range(0));
  const mesh::Scene scene = mesh::loadScene("office_600", mesh::ImportConfig{});
  const mesh::StartPose start = *scene.ground_truth.start;
  const bool quick = state.range(2) != 0;
  render::SensorConfig sensor = builder::explorationSensorDefaults();
  builder::AgentConfig agent_config;
  if (quick) {
    sensor.camera.width_px = 320;
    sensor.camera.height_px = 240;
    agent_config.frame_rate_hz = 2.0;
  }
  state.SetLabel("office_600, " + std::to_string(static_cast<int>(budget_s)) + " s simulated" +
                 (quick ? ", quick profile" : ", full resolution") +
                 (state.range(1) != 0 ? ", fresh planner beside" : ""));
  for (auto _ : state) {
    const DsgPlannerConfig config = plannerConfig(scene, sensor, agent_config);
    builder::SessionConfig session_config;
    session_config.dsg.frontiers = frontierLayerFor(config.clearance);  // in the robot's band
    builder::MappingSession session(scene, sensor, session_config);
    builder::SimulatedAgent agent(agent_config, {start.position.head<2>(), start.yaw_rad},
                                  start.position.z());
    ComparingPlanner planner(config, session_config.dsg.rooms, state.range(1) != 0);
    ExplorationConfig exploration;
    exploration.budget_s = budget_s;
    ExplorationLoop loop(exploration, session, agent, planner, config.clearance, nullptr);
    loop.run({});
    const double sim_s = std::max(1e-9, agent.timeS());
    double total_ms = 0.0;
    for (double v : planner.decision_ms) total_ms += v;
    for (double v : planner.poll_ms) total_ms += v;
    const double inc = median(planner.decision_ms), full = median(planner.full_ms);
    state.counters["decisions"] = static_cast<double>(planner.decision_ms.size());
    state.counters["decision_median_ms"] = inc;
    state.counters["decision_max_ms"] =
        planner.decision_ms.empty() ? 0.0
                                    : *std::max_element(planner.decision_ms.begin(), planner.decision_ms.end());
    state.counters["poll_median_ms"] = median(planner.poll_ms);
    state.counters["full_median_ms"] = full;
    state.counters["full_over_incremental"] = inc > 0 ? full / inc : 0.0;
    state.counters["share"] = 1e-3 * total_ms / sim_s;
  }
}
BENCHMARK(BM_DecisionIncrementalVsFull)
    ->Args({120, 1, 0})
    ->Args({120, 0, 0})
    ->Args({1800, 1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace dsgx::planner

BENCHMARK_MAIN();
