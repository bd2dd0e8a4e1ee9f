#pragma once
// The random floor: a goal drawn uniformly among the voxel-frontier baseline's candidate
// viewpoints (one per frontier cluster, VoxelFrontierPlanner::candidates, with the same
// frontier and viewpoint settings), re-drawn until the Navigator reaches one. The draw of
// decision k is a pure function of (seed, k), so a run is reproducible for a seed.
#include <cstdint>
#include <string>

#include "dsgx/baselines/voxel_frontier_planner.h"
#include "dsgx/core/config.h"

namespace dsgx::baselines {

struct RandomPlannerConfig {
  std::uint64_t seed = 1;           // offset by the run's seed (app::makePlanner)
  int max_navigation_attempts = 6;  // draws tried until one is reachable

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("seed", seed, "seed of the goal draws", Range{0, 1.8e19});
    v.field("max_navigation_attempts", max_navigation_attempts,
            "draws tried until one is reachable", Range{1, 1000});
  }
};

class RandomPlanner : public planner::Planner {
 public:
  // Throws InputError naming "random_planner.<key>" or "voxel_frontier.<key>".
  RandomPlanner(const RandomPlannerConfig& config, const VoxelFrontierConfig& candidates,
                const SharedSetup& shared, core::Timings* timings = nullptr);

  std::string name() const override { return "random"; }
  planner::PlanResult plan(const planner::PlannerState& state,
                           const planner::TerminationCondition& stop) override;
  void goalFinished(const planner::PlannerState& state, bool reached) override {
    frontier_.goalFinished(state, reached);
  }

 private:
  RandomPlannerConfig config_;
  core::Timings* timings_;
  VoxelFrontierPlanner frontier_;  // candidate generation and bookkeeping
};

}  // namespace dsgx::baselines
