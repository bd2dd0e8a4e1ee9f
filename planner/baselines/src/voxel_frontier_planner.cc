#include "dsgx/baselines/voxel_frontier_planner.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

namespace dsgx::baselines {

namespace {

VoxelFrontierConfig validated(const VoxelFrontierConfig& config) {
  config::validateConfig(config, "voxel_frontier");
  places::validateFrontierConfig(config.frontier, "voxel_frontier.frontier");
  return config;
}

}  // namespace

VoxelFrontierPlanner::VoxelFrontierPlanner(const VoxelFrontierConfig& config,
                                           const SharedSetup& shared, core::Timings* timings)
    : config_(validated(config)),
      timings_(timings),
      navigation_(shared, timings),
      extractor_(config_.frontier, timings, "voxel_frontier.frontier") {}

std::vector<FrontierCandidate> VoxelFrontierPlanner::candidates(
    const planner::PlannerState& state, const planner::TerminationCondition& stop) {
  last_ = {};
  navigation_.sync(state);
  last_.extraction = extractor_.update(*state.map, state.floor_z_m);
  std::vector<places::GlobalIndex> voxels;
  {
    core::ScopedTimer timer(timings_, "baselines/frontier_filter");
    for (const places::GlobalIndex& g : extractor_.voxels()) {
      auto it = visits_.find(g);
      if (it == visits_.end() || it->second < config_.max_visits_per_voxel) voxels.push_back(g);
    }
  }
  last_.frontier_voxels = voxels.size();
  std::vector<places::FrontierCluster> clusters;
  {
    core::ScopedTimer timer(timings_, "baselines/frontier_cluster");
    clusters = places::clusterFrontiers(voxels, state.map->geometry(), config_.frontier.max_cluster_voxels,
                                config_.frontier.min_cluster_voxels);
  }
  last_.clusters = clusters.size();
  // Nearest clusters first (stable: ties keep the cluster order).
  std::vector<std::size_t> order(clusters.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return (clusters[a].centroid.head<2>() - state.robot.xy).norm() <
           (clusters[b].centroid.head<2>() - state.robot.xy).norm();
  });
  if (static_cast<int>(order.size()) > config_.max_clusters)
    order.resize(static_cast<std::size_t>(config_.max_clusters));
  std::vector<FrontierCandidate> out;
  core::ScopedTimer timer(timings_, "baselines/frontier_viewpoints");
  for (const std::size_t i : order) {
    if (stop && stop()) break;
    const places::FrontierCluster& c = clusters[i];
    auto view = bestViewpoint(c, *state.map, navigation_, navigation_.setup().camera, config_.views,
                              state.floor_z_m, state.decision_index);
    if (!view) continue;
    FrontierCandidate cand;
    cand.view = std::move(*view);
    cand.centroid = c.centroid;
    cand.cluster_voxels = c.voxels.size();
    cand.path_length_m = navigation_.pathLengthM(state.robot.xy, cand.view.pose.xy);
    cand.score = cand.view.gain * std::exp(-config_.lambda_per_m * cand.path_length_m);
    out.push_back(std::move(cand));
  }
  last_.candidates = out.size();
  return out;
}

std::vector<std::size_t> VoxelFrontierPlanner::tspOrder(const planner::PlannerState& state,
                                                        const std::vector<FrontierCandidate>& cands) {
  std::vector<planner::Viewpoint> vps;
  for (const FrontierCandidate& c : cands) vps.push_back({c.view.pose, 0, c.view.gain});
  planner::TspConfig tsp = navigation_.setup().tsp;
  tsp.utility_weight = 0.0;  // FUEL's global tour: the shortest open path
  planner::TspProblem problem = planner::tourProblem(navigation_.places(), state.robot, vps,
                                                     tsp.turn_weight_m_per_rad);
  constexpr double kUnreachableCost = 1e4;
  for (Eigen::Index a = 0; a < problem.cost.rows(); ++a)
    for (Eigen::Index b = 0; b < problem.cost.cols(); ++b)
      if (!std::isfinite(problem.cost(a, b))) problem.cost(a, b) = kUnreachableCost;
  const planner::TspSolution solution = planner::solveTour(problem, tsp);
  std::vector<std::size_t> order;
  for (const std::size_t node : solution.order) order.push_back(node - 1);
  return order;
}

planner::PlanResult VoxelFrontierPlanner::navigateInOrder(
    const planner::PlannerState& state, const std::vector<FrontierCandidate>& cands,
    const std::vector<std::size_t>& order, int max_attempts,
    const planner::TerminationCondition& stop) {
  planner::PlanResult result;
  result.status = planner::PlannerStatus::kUnreachable;
  std::map<std::string, int> failures;
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < max_attempts; ++k) {
    if (stop && stop()) {
      result.status = planner::PlannerStatus::kAborted;
      result.message = "stopped while planning the path";
      return result;
    }
    const FrontierCandidate& c = cands[order[k]];
    ++last_.navigation_attempts;
    const planner::NavigationResult nav = navigation_.navigate(state, c.view.pose.xy);
    if (!nav.ok()) {
      failures[planner::toString(nav.status)] += 1;
      countVisit(c.view.seen);
      continue;
    }
    result.status = planner::PlannerStatus::kGoalFound;
    result.goal = {c.view.pose, 0, c.view.gain};
    result.path = nav.waypoints;
    for (std::size_t j = k + 1; j < order.size(); ++j)
      result.tour.push_back({cands[order[j]].view.pose, 0, cands[order[j]].view.gain});
    result.message = fmt::format(
        "{} frontier voxels in {} clusters, {} with a viewpoint; goal sees {} of a {}-voxel "
        "cluster at ({:.2f}, {:.2f}) via a {:.1f} m path",
        last_.frontier_voxels, last_.clusters, last_.candidates, c.view.visible, c.cluster_voxels,
        c.centroid.x(), c.centroid.y(), nav.length_m);
    current_ = c;
    return result;
  }
  result.message = "no frontier viewpoint is reachable (navigation:";
  for (const auto& [status, count] : failures) result.message += fmt::format(" {} x{}", status, count);
  result.message += ")";
  return result;
}

planner::PlanResult VoxelFrontierPlanner::plan(const planner::PlannerState& state,
                                               const planner::TerminationCondition& stop) {
  core::ScopedTimer timer(timings_, "baselines/voxel_frontier_decide");
  current_.reset();
  const std::vector<FrontierCandidate> cands = candidates(state, stop);
  planner::PlanResult result;
  if (stop && stop()) {
    result.status = planner::PlannerStatus::kAborted;
    result.message = "stopped before a decision";
    return result;
  }
  if (cands.empty()) {
    result.status = planner::PlannerStatus::kNoCandidates;
    result.message = fmt::format("{} frontier voxels in {} clusters, none with a viewpoint",
                                 last_.frontier_voxels, last_.clusters);
    return result;
  }
  std::vector<std::size_t> order;
  if (config_.mode == "tsp") {
    order = tspOrder(state, cands);
  } else {
    order.resize(cands.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return cands[a].score > cands[b].score; });
  }
  return navigateInOrder(state, cands, order, config_.max_navigation_attempts, stop);
}

void VoxelFrontierPlanner::countVisit(const std::vector<places::GlobalIndex>& seen) {
  for (const places::GlobalIndex& g : seen) ++visits_[g];
}

void VoxelFrontierPlanner::goalFinished(const planner::PlannerState& state, bool reached) {
  (void)state;
  (void)reached;
  if (current_) countVisit(current_->view.seen);
  current_.reset();
}

bool VoxelFrontierPlanner::shouldReplan(const planner::PlannerState& state) {
  if (!current_ || current_->view.seen.empty()) return false;
  core::ScopedTimer timer(timings_, "baselines/voxel_frontier_replan");
  extractor_.update(*state.map, state.floor_z_m);
  std::size_t left = 0;
  for (const places::GlobalIndex& g : current_->view.seen) left += extractor_.contains(g) ? 1 : 0;
  return static_cast<double>(left) <
         config_.replan_remaining_fraction * static_cast<double>(current_->view.seen.size());
}

}  // namespace dsgx::baselines
