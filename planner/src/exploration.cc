#include "dsgx/planner/exploration.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "dsgx/core/error.h"
#include "dsgx/places/observed_area.h"
#include "dsgx/spectral/low_rank_dopt.h"
#include "backtrack.h"

namespace dsgx::planner {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ExplorationLoop::ExplorationLoop(const ExplorationConfig& config, builder::MappingSession& session,
                                 builder::SimulatedAgent& agent, Planner& planner,
                                 const ClearanceConfig& clearance,
                                 const mesh::GroundTruth* ground_truth)
    : config_(config),
      session_(session),
      agent_(agent),
      planner_(planner),
      clearance_config_(clearance),
      ground_truth_(ground_truth) {
  config::validateConfig(config_, "exploration");
  try {
    config_.stopping.validate();
  } catch (const spectral::PoseGraphError& e) {
    throw InputError(std::string("exploration.stopping: ") + e.what());
  }
}

PlannerState ExplorationLoop::state() const {
  PlannerState s;
  s.graph = &session_.dsg().graph();
  s.map = &session_.frontEnd().map();
  s.esdf = &session_.frontEnd().esdf();
  s.ground_truth = ground_truth_;
  s.agent_graph = &session_.dsg().agentGraph();
  s.mesh = &session_.frontEnd().meshIntegrator();
  s.frontiers = &session_.dsg().frontierLayer();
  s.robot = {agent_.pose().xy, agent_.pose().yaw_rad};
  s.floor_z_m = agent_.floorZ();
  s.sim_time_s = agent_.timeS();
  s.decision_index = decisions_;
  return s;
}

bool ExplorationLoop::pathBlocked(const EsdfClearance& clearance) const {
  const std::vector<Eigen::Vector2d> path = agent_.remainingPath();
  double ahead = 0.0;
  for (std::size_t i = 1; i < path.size() && ahead < config_.path_check_ahead_m; ++i) {
    Eigen::Vector2d b = path[i];
    const double len = (b - path[i - 1]).norm();
    if (ahead + len > config_.path_check_ahead_m)
      b = path[i - 1] + (b - path[i - 1]) * ((config_.path_check_ahead_m - ahead) / len);
    // Blocked = an observed obstacle on it (unobserved space near the robot is not).
    const double step = 0.5 * clearance.voxelSizeM();
    const int n = std::max(1, static_cast<int>(std::ceil((b - path[i - 1]).norm() / step)));
    for (int k = 0; k <= n; ++k)
      if (!clearance.isFreeOrUnknown(path[i - 1] + (b - path[i - 1]) * (static_cast<double>(k) / n),
                                     agent_.floorZ()))
        return true;
    ahead += len;
  }
  return false;
}

void ExplorationLoop::stepFrame() {
  agent_.step();
  session_.processPose(agent_.cameraPose(), agent_.pose(), agent_.timeS());
  observe();
}

void ExplorationLoop::observe() {
  const double cpu0 = threadCpuSeconds();
  planner_.observe(session_.lastFrame());
  upkeep_cpu_s_ += threadCpuSeconds() - cpu0;
}

ExplorationResult ExplorationLoop::run(const std::function<bool()>& interrupted,
                                       const std::function<void(double)>& on_step) {
  ExplorationResult result;
  const double map_cpu0 = planner_.decisionMapCpuS();  // this run's share only
  spectral::StoppingCriterion stopping(config_.stopping);
  const EsdfClearance clearance(session_.frontEnd().esdf().layer(), clearance_config_);
  const bool map_navigation = ground_truth_ == nullptr;
  const double voxel = session_.frontEnd().map().config().voxel_size_m;

  // The first frame from the start pose, then a look-around.
  session_.processPose(agent_.cameraPose(), agent_.pose(), agent_.timeS());
  observe();
  if (config_.initial_turn_rad > 0) agent_.turnInPlace(config_.initial_turn_rad);
  bool has_goal = false;
  int failures = 0;
  detail::DrivenPath driven;
  driven.add(agent_.pose().xy);
  bool backtracking = false;  // driving back: its positions are not added to `driven`
  double last_decision_t = agent_.timeS();
  double last_replan_check_t = agent_.timeS();
  while (true) {
    if (interrupted && interrupted()) {
      result.stop_reason = "interrupted";
      break;
    }
    if (agent_.timeS() >= config_.budget_s - 1e-9) {
      result.stop_reason = "budget";
      break;
    }
    bool decide = agent_.idle();
    if (!decide && has_goal) {
      const double t = agent_.timeS();
      if (config_.replan_period_s > 0 && t - last_decision_t >= config_.replan_period_s) decide = true;
      if (!decide && map_navigation && pathBlocked(clearance)) decide = true;
      if (!decide && t - last_replan_check_t >= 1.0 - 1e-9) {
        last_replan_check_t = t;
        const double cpu0 = threadCpuSeconds();
        decide = planner_.shouldReplan(state());
        result.decision_cpu_s += threadCpuSeconds() - cpu0;
      }
    }
    if (decide) {
      const PlannerState s = state();
      const double cpu0 = threadCpuSeconds();
      if (has_goal) planner_.goalFinished(s, agent_.idle());
      const PlanResult plan = planner_.plan(s, {});
      const double cpu = threadCpuSeconds() - cpu0;
      ++decisions_;
      result.decision_cpu_s += cpu;
      last_decision_t = last_replan_check_t = agent_.timeS();
      DecisionRecord record{agent_.timeS(), cpu, toString(plan.status), plan.message, plan.goal, 0.0};
      has_goal = false;
      if (plan.status == PlannerStatus::kGoalFound) {
        for (std::size_t i = 1; i < plan.path.size(); ++i)
          record.path_length_m += (plan.path[i] - plan.path[i - 1]).norm();
        agent_.setPath(plan.path, plan.goal.pose.yaw_rad, plan.goal_pitch_rad);
        has_goal = true;
        failures = 0;
        result.goals.push_back(plan.goal);
        result.last_tour = plan.tour;
      }
      result.decisions.push_back(record);
      if (plan.status == PlannerStatus::kNoCandidates) {
        result.stop_reason = "no_candidates";
        break;
      }
      if (plan.status != PlannerStatus::kGoalFound) {
        if (++failures >= config_.max_consecutive_failures) {
          result.stop_reason = "unreachable";
          break;
        }
        // Look around for more map, then decide again; from the second failure on, drive
        // back the way the robot came when it can.
        std::vector<Eigen::Vector2d> back;
        if (failures >= 2 && config_.recovery_backtrack_m > 0)
          back = driven.takeBack(agent_.pose().xy, config_.recovery_backtrack_m);
        if (back.size() >= 2) {
          agent_.setPath(std::move(back), std::nullopt, std::nullopt);
          backtracking = true;
        } else {
          agent_.turnInPlace(config_.recovery_turn_rad);
        }
      }
      if (config_.use_spectral_stop && session_.dsg().agentGraph().numKeyframes() >= 2) {
        const double d = spectral::DOptEvaluator::fromAgentGraph(session_.dsg().agentGraph()).dOpt();
        // A of eq. 5.15: the observed floor area under the robot's floor height [m²].
        const double area_m2 =
            places::observedFloorAreaM2(session_.frontEnd().map(), agent_.floorZ(), voxel);
        if (stopping.update(d, area_m2)) {
          result.stop_reason = spectral::StoppingCriterion::kStopReason;
          break;
        }
      }
    }
    stepFrame();
    if (backtracking && agent_.idle()) backtracking = false;
    if (!backtracking) driven.add(agent_.pose().xy);
    if (on_step) on_step(agent_.timeS());
  }
  result.upkeep_cpu_s = upkeep_cpu_s_;
  result.decision_map_cpu_s = planner_.decisionMapCpuS() - map_cpu0;
  return result;
}

}  // namespace dsgx::planner
