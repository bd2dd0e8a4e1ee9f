#include "dsgx/ssmi/ssmi_planner.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "dsgx/core/error.h"
#include "dsgx/planner/exploration.h"
#include "dsgx/render/frame.h"
#include "dsgx/ssmi/mutual_information.h"

namespace dsgx::ssmi {

using planner::PlannerStatus;
using planner::Pose2;

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> informationRays(
    const SsmiCamera& camera, const Pose2& pose, double floor_z_m, int stride, double fraction) {
  const Eigen::Vector3d position(pose.xy.x(), pose.xy.y(), floor_z_m + camera.camera_height_m);
  const Eigen::Isometry3d T = render::sensorPose(position, pose.yaw_rad, camera.camera_pitch_rad);
  const render::Intrinsics& k = camera.intrinsics;
  const long rows = static_cast<long>(std::floor(fraction * k.height + 1e-9));
  const long pixels = rows * k.width;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  rays.reserve(static_cast<std::size_t>((pixels + stride - 1) / stride));
  for (long i = 0; i < pixels; i += stride) {
    const int u = static_cast<int>(i % k.width), v = static_cast<int>(i / k.width);
    rays.emplace_back(position, T * (k.rayDirection(u, v) * camera.max_range_m));
  }
  return rays;
}

SsmiPlanner::SsmiPlanner(const SsmiConfig& config, const SsmiCamera& camera,
                         const SsmiNavigation& navigation, core::Timings* timings)
    : config_(config),
      camera_(camera),
      navigation_config_(navigation),
      timings_(timings),
      octree_((config::validateConfig(config, "ssmi"), config.octree), "ssmi.octree"),
      place_paths_(navigation.place_graph, timings),
      navigator_(navigation.navigation, timings) {
  if (config_.grid_min_height_m >= config_.grid_max_height_m)
    throw InputError(fmt::format("config key 'ssmi.grid_min_height_m': {} is not below "
                                 "grid_max_height_m {}", config_.grid_min_height_m,
                                 config_.grid_max_height_m));
  if (camera_.intrinsics.width <= 0 || camera_.intrinsics.height <= 0 || camera_.max_range_m <= 0)
    throw InputError("ssmi: the camera has no pixels or no range");
}

SsmiPlanner::~SsmiPlanner() = default;

void SsmiPlanner::observe(const render::Frame& frame) {
  core::ScopedTimer timer(timings_, "ssmi/integrate");
  const int stride = config_.integration_pixel_stride;
  const render::Intrinsics& k = frame.intrinsics;
  const Eigen::Vector3d origin = frame.T_world_sensor.translation();
  std::vector<RayObservation> rays;
  rays.reserve(static_cast<std::size_t>((k.width / stride + 1) * (k.height / stride + 1)));
  for (int v = stride / 2; v < k.height; v += stride)
    for (int u = stride / 2; u < k.width; u += stride) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const float d = frame.depth_m[i];
      if (!(d > 0.0f)) continue;  // no return (miss, dropout): no information
      const std::uint16_t cls = frame.class_id[i];
      if (cls >= octree_.model().num_classes) continue;
      rays.push_back({origin, frame.T_world_sensor * (k.rayDirection(u, v) * d), true, cls});
    }
  octree_.insertRays(rays);
}

double SsmiPlanner::poseInformation(const Pose2& pose, double floor_z_m, std::size_t* rays) const {
  double info = 0.0;
  const auto cast = informationRays(camera_, pose, floor_z_m, config_.mi_pixel_stride,
                                    config_.mi_image_fraction);
  const SemanticModel& model = octree_.model();
  for (const auto& [a, b] : cast) {
    if (config_.use_rle)
      info += rayInformation(model, octree_.raySegments(a, b), config_.min_reach_probability);
    else
      info += rayInformation(model, octree_.rayCells(a, b), config_.min_reach_probability);
  }
  if (rays) *rays += cast.size();
  return info;
}

double SsmiPlanner::pathInformation(const std::vector<Eigen::Vector2d>& path, double floor_z_m,
                                    Pose2& goal, std::size_t& rays) const {
  goal.xy = path.back();
  goal.yaw_rad = 0.0;
  // The goal's heading: its last leg of non-zero length.
  for (std::size_t i = path.size(); i-- > 1;) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    if (d.norm() > 0) {
      goal.yaw_rad = std::atan2(d.y(), d.x());
      break;
    }
  }
  double info = poseInformation(goal, floor_z_m, &rays);
  // Back from the goal every pose_spacing_m, heading along the leg (the robot's own position,
  // the path's start, is not a pose: it has seen it).
  double next = config_.pose_spacing_m, walked = 0.0;
  for (std::size_t i = path.size(); i-- > 1;) {
    const Eigen::Vector2d d = path[i - 1] - path[i];  // backwards
    const double len = d.norm();
    if (len <= 0) continue;
    const double yaw = std::atan2(-d.y(), -d.x());  // the direction of travel
    while (next < walked + len - 1e-9) {
      info += poseInformation({path[i] + d * ((next - walked) / len), yaw}, floor_z_m, &rays);
      next += config_.pose_spacing_m;
    }
    walked += len;
  }
  return info;
}

bool SsmiPlanner::blacklisted(const Eigen::Vector2d& goal, double sim_time_s) const {
  for (const FailedGoal& f : failed_) {
    if ((f.xy - goal).norm() > config_.blacklist_radius_m) continue;
    if (f.failures >= config_.max_goal_failures) return true;
    if (sim_time_s < f.last_failure_s + config_.blacklist_retry_s) return true;
  }
  return false;
}

std::optional<Eigen::Vector2d> SsmiPlanner::snapGoal(const OccupancyGrid2D& grid,
                                                     const Eigen::Vector2d& centroid,
                                                     double floor_z_m) const {
  const double res = grid.resolution_m;
  const int radius = static_cast<int>(std::ceil(config_.goal_snap_radius_m / res));
  const Eigen::Vector2d g = (centroid - grid.origin_m) / res;
  const int r0 = static_cast<int>(std::floor(g.y())), c0 = static_cast<int>(std::floor(g.x()));
  std::vector<std::pair<double, Eigen::Vector2i>> cells;
  for (int r = r0 - radius; r <= r0 + radius; ++r)
    for (int c = c0 - radius; c <= c0 + radius; ++c) {
      if (r < 0 || c < 0 || r >= grid.cells.rows || c >= grid.cells.cols) continue;
      if (grid.at(r, c) != kFreeCell) continue;
      const double d = (grid.cellCenter(r, c) - centroid).norm();
      if (d <= config_.goal_snap_radius_m) cells.push_back({d, Eigen::Vector2i(r, c)});
    }
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return a.second.x() != b.second.x() ? a.second.x() < b.second.x() : a.second.y() < b.second.y();
  });
  for (const auto& [d, rc] : cells) {
    const Eigen::Vector2d xy = grid.cellCenter(rc.x(), rc.y());
    if (clearance_->isFree(xy, floor_z_m)) return xy;
  }
  return std::nullopt;
}

std::optional<SsmiCandidate> SsmiPlanner::failsafeGoal(const planner::PlannerState& state,
                                                        const OccupancyGrid2D& grid,
                                                        const planner::NavigationMaps& maps) {
  std::vector<Eigen::Vector2i> free;
  for (int r = 0; r < grid.cells.rows; ++r)
    for (int c = 0; c < grid.cells.cols; ++c)
      if (grid.at(r, c) == kFreeCell) free.emplace_back(r, c);
  if (free.empty()) return std::nullopt;
  std::mt19937_64 rng(config_.seed * 0x9E3779B97F4A7C15ull + state.decision_index);
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  for (int k = 0; k < config_.failsafe_samples; ++k) {
    const Eigen::Vector2i rc = free[pick(rng)];
    const Eigen::Vector2d xy = grid.cellCenter(rc.x(), rc.y());
    if (!clearance_->isFree(xy, state.floor_z_m)) continue;
    const planner::NavigationResult nav = navigator_.plan(state.robot.xy, xy, maps);
    if (!nav.ok() || nav.length_m <= config_.min_candidate_path_m) continue;
    SsmiCandidate c;
    c.frontier_centroid = xy;
    c.path = nav.waypoints;
    c.path_length_m = nav.length_m;
    c.information_nats = pathInformation(c.path, state.floor_z_m, c.goal, c.rays);
    c.score = c.information_nats / std::max(c.path_length_m, config_.min_path_length_m);
    return c;
  }
  return std::nullopt;
}

planner::PlanResult SsmiPlanner::plan(const planner::PlannerState& state,
                                      const planner::TerminationCondition& stop) {
  core::ScopedTimer timer(timings_, "ssmi/decide");
  last_ = {};
  current_goal_.reset();
  planner::PlanResult result;
  place_paths_.update(*state.graph);
  if (clearance_esdf_ != state.esdf || !clearance_) {
    clearance_ = std::make_unique<planner::EsdfClearance>(state.esdf->layer(), navigation_config_.clearance);
    clearance_esdf_ = state.esdf;
  }
  std::vector<Frontier> frontiers;
  OccupancyGrid2D grid;
  {
    // Two parts: the published system projects the octree in its mapping node after every
    // cloud (its 2D map topic) and finds contours in the exploration node at each plan; here
    // both run at the decision and count as decision time (README, "Decision time").
    core::ScopedTimer t(timings_, "ssmi/frontiers");
    {
      core::ScopedTimer tp(timings_, "ssmi/frontiers_project");
      const double cpu0 = planner::threadCpuSeconds();
      grid = projectOctree(octree_, state.floor_z_m, config_.grid_min_height_m, config_.grid_max_height_m);
      projection_cpu_s_ += planner::threadCpuSeconds() - cpu0;
    }
    frontiers = findFrontiers(grid, config_.min_frontier_cells, config_.max_frontier_cells);
  }
  last_.frontiers = frontiers.size();
  if (frontiers.empty()) {
    result.status = PlannerStatus::kNoCandidates;
    result.message = "the map has no frontier left";
    return result;
  }
  planner::NavigationMaps maps;
  maps.places = &place_paths_;
  maps.clearance = clearance_.get();
  maps.ground_truth = state.ground_truth;
  maps.floor_z_m = state.floor_z_m;
  std::size_t evaluated = 0;
  for (const Frontier& f : frontiers) {
    if (config_.max_candidates > 0 && static_cast<int>(evaluated) >= config_.max_candidates) break;
    if (stop && stop()) {
      result.status = PlannerStatus::kAborted;
      result.message = "stopped while evaluating frontiers";
      return result;
    }
    const auto goal = snapGoal(grid, f.centroid_m, state.floor_z_m);
    if (!goal) {
      ++last_.no_goal;
      continue;
    }
    if (blacklisted(*goal, state.sim_time_s)) {
      ++last_.blacklisted;
      continue;
    }
    ++evaluated;
    const planner::NavigationResult nav = navigator_.plan(state.robot.xy, *goal, maps);
    if (!nav.ok()) {
      ++last_.unreachable;
      continue;
    }
    if (nav.length_m <= config_.min_candidate_path_m) {
      ++last_.too_close;
      continue;
    }
    SsmiCandidate c;
    c.frontier_centroid = f.centroid_m;
    c.path = nav.waypoints;
    c.path_length_m = nav.length_m;
    {
      core::ScopedTimer t(timings_, "ssmi/information");
      c.information_nats = pathInformation(c.path, state.floor_z_m, c.goal, c.rays);
    }
    last_.rays += c.rays;
    c.score = c.information_nats / std::max(c.path_length_m, config_.min_path_length_m);
    if (c.information_nats >= config_.min_information_nats) last_.candidates.push_back(std::move(c));
  }
  std::stable_sort(last_.candidates.begin(), last_.candidates.end(),
                   [](const SsmiCandidate& a, const SsmiCandidate& b) { return a.score > b.score; });
  const std::string counts = fmt::format(
      "{} frontiers: {} without a goal, {} blacklisted, {} unreachable, {} at the robot",
      last_.frontiers, last_.no_goal, last_.blacklisted, last_.unreachable, last_.too_close);
  if (last_.candidates.empty()) {
    std::optional<SsmiCandidate> failsafe;
    if (config_.failsafe_random_goal) {
      core::ScopedTimer t(timings_, "ssmi/failsafe");
      failsafe = failsafeGoal(state, grid, maps);
    }
    if (!failsafe) {
      result.status = PlannerStatus::kUnreachable;
      result.message = counts + (config_.failsafe_random_goal ? "; no fail-safe cell reachable" : "");
      return result;
    }
    last_.failsafe = true;
    last_.rays += failsafe->rays;
    last_.candidates.push_back(std::move(*failsafe));
  }
  const SsmiCandidate& best = last_.candidates.front();
  result.status = PlannerStatus::kGoalFound;
  result.goal.pose = best.goal;
  result.goal.utility = best.information_nats;
  result.path = best.path;
  for (std::size_t i = 1; i < last_.candidates.size(); ++i)
    result.tour.push_back({last_.candidates[i].goal, 0, last_.candidates[i].information_nats});
  result.message = fmt::format(
      "{}; {} ({} rays): goal ({:.2f}, {:.2f}) via a {:.1f} m path: {:.1f} nats, {:.2f} nats/m",
      counts, last_.failsafe ? "no candidate, fail-safe random cell" :
                               fmt::format("{} candidates", last_.candidates.size()),
      last_.rays, best.goal.xy.x(), best.goal.xy.y(), best.path_length_m, best.information_nats,
      best.score);
  current_goal_ = best.goal;
  return result;
}

bool SsmiPlanner::shouldReplan(const planner::PlannerState& state) {
  return current_goal_ && (state.robot.xy - current_goal_->xy).norm() <= config_.goal_check_radius_m;
}

void SsmiPlanner::goalFinished(const planner::PlannerState& state, bool reached) {
  if (!current_goal_) return;
  const Eigen::Vector2d goal = current_goal_->xy;
  current_goal_.reset();
  if (reached || (state.robot.xy - goal).norm() <= config_.goal_check_radius_m) return;
  FailedGoal* failed = nullptr;
  for (FailedGoal& f : failed_)
    if ((f.xy - goal).norm() <= config_.blacklist_radius_m) failed = &f;
  if (failed == nullptr) {
    failed_.push_back({goal, 0, 0.0});
    failed = &failed_.back();
  }
  ++failed->failures;
  failed->last_failure_s = state.sim_time_s;
}

}  // namespace dsgx::ssmi
