#pragma once
// The exploration loop: the simulated robot explores a scene it has never seen. Each step of
// simulated time (one frame at agent.frame_rate_hz) the agent moves along its current path (and,
// at its end, turns and tilts the camera to the goal's heading and PlanResult::goal_pitch_rad),
// the sensor renders what it sees from the agent's camera pose, and the front end and the DSG
// update; the planner decides again
//   - when the goal viewpoint is reached (or the agent is otherwise idle),
//   - when the path ahead is blocked (an observed obstacle within robot radius + margin of its
//     next path_check_ahead_m, map navigation only),
//   - when the goal's target lost its utility on the way (observed before arrival), and
//   - every replan_period_s when that is > 0 (re-decide as the utility landscape changes).
// The run starts with a turn in place (initial_turn_rad) so that there is a map to reason over,
// and turns in place again after a decision found no reachable viewpoint.
//
// It stops when (the reason is reported, summary.json `stop_reason`):
//   "no_candidates"  the planner has nothing left worth visiting;
//   "budget"         the simulated navigation time reached budget_s;
//   "spectral"       the spectral stopping criterion (thesis eq. 5.15) fired — only when
//                    use_spectral_stop; it is fed every decision with the agent pose graph's
//                    D-opt and the observed floor area A (places/observed_area.h), as in the
//                    thesis; every planner, baselines included, stops on the same evidence;
//   "unreachable"    max_consecutive_failures decisions in a row found no reachable goal (after
//                    the first failure the robot turns in place, after the next ones it drives
//                    back recovery_backtrack_m along its own path);
//   "interrupted"    the caller's interrupt condition fired (SIGINT/SIGTERM).
// Decision time is the deciding thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that runs that
// share cores stay comparable.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/builder/simulated_agent.h"
#include "dsgx/core/config.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/traversability.h"
#include "dsgx/spectral/stopping_criterion.h"

namespace dsgx::planner {

struct ExplorationConfig {
  double budget_s = 1800.0;            // simulated navigation time budget (thesis: 30 min) [s]
  double initial_turn_rad = 6.2832;    // look-around at the start [rad]
  double recovery_turn_rad = 3.1416;   // turn in place after a failed decision [rad]
  double replan_period_s = 0.0;        // re-decide this often while moving; 0 = on events only
  double path_check_ahead_m = 1.0;     // blocked-path look-ahead [m]
  int max_consecutive_failures = 4;    // failed decisions in a row before "unreachable"
  // From the second failed decision in a row on, the robot drives back this far along its own
  // path instead of turning in place (it came that way: planner/src/backtrack.h); 0 = off [m].
  double recovery_backtrack_m = 1.0;
  bool use_spectral_stop = false;      // stop by eq. 5.15 too
  spectral::StoppingConfig stopping;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("budget_s", budget_s, "simulated navigation time budget [s]", Range{1e-3, 1e7});
    v.field("initial_turn_rad", initial_turn_rad, "look-around at the start [rad]", Range{0.0, 50.0});
    v.field("recovery_turn_rad", recovery_turn_rad, "turn after a failed decision [rad]",
            Range{0.0, 50.0});
    v.field("replan_period_s", replan_period_s, "re-decision period while moving, 0 = events only [s]",
            Range{0.0, 1e6});
    v.field("path_check_ahead_m", path_check_ahead_m, "blocked-path look-ahead [m]", Range{0.0, 100.0});
    v.field("max_consecutive_failures", max_consecutive_failures,
            "failed decisions in a row before stopping", Range{1, 1000});
    v.field("recovery_backtrack_m", recovery_backtrack_m,
            "drive back along the own path after repeated failures, 0 = off [m]", Range{0.0, 100.0});
    v.field("use_spectral_stop", use_spectral_stop, "also stop by the spectral criterion (eq. 5.15)");
    v.section("stopping", stopping);
  }
};

struct DecisionRecord {
  double t_s = 0.0;          // simulated time of the decision
  double cpu_s = 0.0;        // deciding thread's CPU time
  std::string status;        // PlannerStatus
  std::string message;
  Viewpoint goal;
  double path_length_m = 0.0;
};

struct ExplorationResult {
  std::string stop_reason;
  std::vector<DecisionRecord> decisions;
  double decision_cpu_s = 0.0;
  // The deciding thread's CPU time in Planner::observe(): a strategy's own map upkeep (SSMI's
  // semantic octree), kept apart from decision time as the published comparisons do; zero for
  // planners that read only the shared front end and DSG.
  double upkeep_cpu_s = 0.0;
  // Of decision_cpu_s, the part Planner::decisionMapCpuS() reports as map work.
  double decision_map_cpu_s = 0.0;
  std::vector<Viewpoint> goals;      // viewpoints the robot was sent to, in order
  std::vector<Viewpoint> last_tour;  // the planner's last intended order
};

class ExplorationLoop {
 public:
  // The session, agent and planner must outlive the loop; `ground_truth` is handed to the
  // planner (ground_truth navigation) and may be null. Throws InputError ("exploration.<key>").
  ExplorationLoop(const ExplorationConfig& config, builder::MappingSession& session,
                  builder::SimulatedAgent& agent, Planner& planner,
                  const ClearanceConfig& clearance, const mesh::GroundTruth* ground_truth);

  // Runs to a stop. `interrupted` is polled every step; `on_step` (may be empty) is called
  // after each frame (for a progress line).
  ExplorationResult run(const std::function<bool()>& interrupted,
                        const std::function<void(double sim_time_s)>& on_step = {});

 private:
  PlannerState state() const;
  bool pathBlocked(const EsdfClearance& clearance) const;
  void stepFrame();
  void observe();  // Planner::observe on the last frame, timed into upkeep_cpu_s_

  ExplorationConfig config_;
  builder::MappingSession& session_;
  builder::SimulatedAgent& agent_;
  Planner& planner_;
  ClearanceConfig clearance_config_;
  const mesh::GroundTruth* ground_truth_;
  std::uint64_t decisions_ = 0;
  double upkeep_cpu_s_ = 0.0;
};

// CPU time of the calling thread [s].
double threadCpuSeconds();

}  // namespace dsgx::planner
