#include "dsgx/baselines/random_planner.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <fmt/format.h>

namespace dsgx::baselines {

namespace {
RandomPlannerConfig validated(const RandomPlannerConfig& config) {
  config::validateConfig(config, "random_planner");
  return config;
}
}  // namespace

RandomPlanner::RandomPlanner(const RandomPlannerConfig& config, const VoxelFrontierConfig& candidates,
                             const SharedSetup& shared, core::Timings* timings)
    : config_(validated(config)), timings_(timings), frontier_(candidates, shared, timings) {}

planner::PlanResult RandomPlanner::plan(const planner::PlannerState& state,
                                        const planner::TerminationCondition& stop) {
  core::ScopedTimer timer(timings_, "baselines/random_decide");
  const std::vector<FrontierCandidate> cands = frontier_.candidates(state, stop);
  planner::PlanResult result;
  if (stop && stop()) {
    result.status = planner::PlannerStatus::kAborted;
    result.message = "stopped before a decision";
    return result;
  }
  if (cands.empty()) {
    result.status = planner::PlannerStatus::kNoCandidates;
    result.message = "no frontier cluster with a viewpoint";
    return result;
  }
  // A seeded shuffle (Fisher-Yates with our own uniform draws: std::shuffle's use of the
  // engine is implementation-defined, this is not).
  std::seed_seq seq{static_cast<std::uint32_t>(config_.seed), static_cast<std::uint32_t>(config_.seed >> 32),
                    static_cast<std::uint32_t>(state.decision_index),
                    static_cast<std::uint32_t>(state.decision_index >> 32)};
  std::mt19937_64 rng(seq);
  std::vector<std::size_t> order(cands.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = order.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng() % i);
    std::swap(order[i - 1], order[j]);
  }
  result = frontier_.navigateInOrder(state, cands, order, config_.max_navigation_attempts, stop);
  if (result.status == planner::PlannerStatus::kGoalFound)
    result.message = fmt::format("random draw among {} frontier viewpoints: {}", cands.size(),
                                 result.message);
  result.tour.clear();  // a random order is no plan
  return result;
}

}  // namespace dsgx::baselines
