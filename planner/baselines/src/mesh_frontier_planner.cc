#include "dsgx/baselines/mesh_frontier_planner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "dsgx/baselines/frontier_viewpoints.h"
#include "dsgx/core/error.h"

namespace dsgx::baselines {

namespace {

MeshFrontierConfig validated(const MeshFrontierConfig& config) {
  config::validateConfig(config, "mesh_frontier");
  if (config.min_height_m > config.max_height_m)
    throw InputError(fmt::format("config key 'mesh_frontier.min_height_m': value {} exceeds "
                                 "max_height_m {}",
                                 config.min_height_m, config.max_height_m));
  return config;
}

}  // namespace

std::vector<MeshFrontierCluster> meshFrontierClusters(const IndexedMesh& mesh,
                                                      const MeshFrontierConfig& config,
                                                      double floor_z_m) {
  const IndexedMesh welded = weldVertices(mesh, config.weld_epsilon_m);
  std::vector<Eigen::Vector3d> points;
  for (const std::uint32_t i : boundaryVertices(welded)) {
    const Eigen::Vector3d& p = welded.vertices[i];
    const double h = p.z() - floor_z_m;
    if (h >= config.min_height_m && h <= config.max_height_m) points.push_back(p);
  }
  std::vector<MeshFrontierCluster> out;
  for (const auto& idx : euclideanClusters(points, config.cluster_tolerance_m,
                                           static_cast<std::size_t>(config.min_cluster_points))) {
    MeshFrontierCluster c;
    for (const std::uint32_t i : idx) {
      c.points.push_back(points[i]);
      c.centroid += points[i];
    }
    c.centroid /= static_cast<double>(idx.size());
    out.push_back(std::move(c));
  }
  return out;
}

MeshFrontierPlanner::MeshFrontierPlanner(const MeshFrontierConfig& config, const SharedSetup& shared,
                                         core::Timings* timings)
    : config_(validated(config)), timings_(timings), navigation_(shared, timings) {}

places::GlobalIndex MeshFrontierPlanner::keyOf(const Eigen::Vector3d& p) const {
  return {static_cast<int>(std::floor(p.x() / voxel_size_m_)),
          static_cast<int>(std::floor(p.y() / voxel_size_m_)),
          static_cast<int>(std::floor(p.z() / voxel_size_m_))};
}

IndexedMesh MeshFrontierPlanner::currentMesh(const planner::PlannerState& state) {
  core::ScopedTimer timer(timings_, "baselines/mesh_weld");
  if (state.mesh == nullptr)
    throw std::logic_error("mesh-frontier planner: the planner state carries no mesh");
  voxel_size_m_ = state.map->geometry().voxel_size_m;
  const places::SemanticMesh m = state.mesh->weldedMesh();
  IndexedMesh out;
  out.vertices.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.vertices.push_back(v.cast<double>());
  out.triangles = m.triangles;
  return out;
}

std::optional<planner::Pose2> MeshFrontierPlanner::viewpointFor(const MeshFrontierCluster& cluster,
                                                                const planner::PlannerState& state) {
  const planner::ViewpointConfig& camera = navigation_.setup().camera;
  std::seed_seq seq{static_cast<std::uint32_t>(config_.seed), static_cast<std::uint32_t>(config_.seed >> 32),
                    static_cast<std::uint32_t>(state.decision_index),
                    static_cast<std::uint32_t>(std::lround(cluster.centroid.x() * 1000)),
                    static_cast<std::uint32_t>(std::lround(cluster.centroid.y() * 1000))};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const Eigen::Vector2d c = cluster.centroid.head<2>();
  std::optional<planner::Pose2> best;
  double best_d = 0.0;
  for (const double r : config_.view_radii_m) {
    const double phi = phase(rng);
    for (int k = 0; k < config_.samples_per_ring; ++k) {
      const double a = phi + 2.0 * M_PI * k / config_.samples_per_ring;
      const Eigen::Vector2d xy = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      const double d = (xy - state.robot.xy).norm();
      if (best && d >= best_d) continue;
      if (!navigation_.acceptable(xy, state.floor_z_m)) continue;
      const planner::Pose2 pose{xy, std::atan2(c.y() - xy.y(), c.x() - xy.x())};
      const CameraModel model(camera, pose, state.floor_z_m);
      if (!model.inFrustum(cluster.centroid) ||
          !lineOfSight(*state.map, model.position(), cluster.centroid))
        continue;
      best = pose;
      best_d = d;
    }
  }
  return best;
}

planner::PlanResult MeshFrontierPlanner::plan(const planner::PlannerState& state,
                                              const planner::TerminationCondition& stop) {
  core::ScopedTimer timer(timings_, "baselines/mesh_frontier_decide");
  current_keys_.clear();
  navigation_.sync(state);
  IndexedMesh mesh = currentMesh(state);
  std::vector<MeshFrontierCluster> clusters;
  {
    core::ScopedTimer t(timings_, "baselines/mesh_frontier_extract");
    // Drop ignored points before clustering, by their voxel key.
    clusters = meshFrontierClusters(mesh, config_, state.floor_z_m);
    for (MeshFrontierCluster& cl : clusters) {
      std::vector<Eigen::Vector3d> kept;
      for (const Eigen::Vector3d& p : cl.points) {
        auto it = visits_.find(keyOf(p));
        if (it == visits_.end() || it->second < config_.max_visits_per_point) kept.push_back(p);
      }
      cl.points = std::move(kept);
      if (!cl.points.empty()) {
        cl.centroid.setZero();
        for (const auto& p : cl.points) cl.centroid += p;
        cl.centroid /= static_cast<double>(cl.points.size());
      }
    }
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                  [&](const MeshFrontierCluster& cl) {
                                    return static_cast<int>(cl.points.size()) < config_.min_cluster_points;
                                  }),
                   clusters.end());
  }
  planner::PlanResult result;
  // Score every cluster, then give viewpoints to the best max_clusters.
  std::vector<double> score(clusters.size());
  std::vector<double> length(clusters.size());
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    length[i] = navigation_.pathLengthM(state.robot.xy, clusters[i].centroid.head<2>());
    score[i] = static_cast<double>(clusters[i].points.size()) - config_.lambda_points_per_m * length[i];
  }
  std::vector<std::size_t> order(clusters.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  int attempts = 0, considered = 0;
  std::map<std::string, int> failures;
  for (const std::size_t i : order) {
    if (considered >= config_.max_clusters || attempts >= config_.max_navigation_attempts) break;
    if (stop && stop()) {
      result.status = planner::PlannerStatus::kAborted;
      result.message = "stopped while deciding";
      return result;
    }
    ++considered;
    const auto pose = viewpointFor(clusters[i], state);
    if (!pose) continue;
    ++attempts;
    std::vector<places::GlobalIndex> keys;
    for (const auto& p : clusters[i].points) keys.push_back(keyOf(p));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    const planner::NavigationResult nav = navigation_.navigate(state, pose->xy);
    if (!nav.ok()) {
      failures[planner::toString(nav.status)] += 1;
      for (const auto& k : keys) ++visits_[k];
      continue;
    }
    result.status = planner::PlannerStatus::kGoalFound;
    result.goal = {*pose, 0, score[i]};
    result.path = nav.waypoints;
    result.message = fmt::format(
        "{} frontier clusters; goal looks at a {}-point cluster at ({:.2f}, {:.2f}), score {:.1f}, "
        "via a {:.1f} m path",
        clusters.size(), clusters[i].points.size(), clusters[i].centroid.x(), clusters[i].centroid.y(),
        score[i], nav.length_m);
    current_keys_ = std::move(keys);
    return result;
  }
  if (attempts == 0) {
    result.status = planner::PlannerStatus::kNoCandidates;
    result.message = fmt::format("{} mesh frontier clusters, none with a viewpoint", clusters.size());
  } else {
    result.status = planner::PlannerStatus::kUnreachable;
    result.message = "no mesh-frontier goal is reachable (navigation:";
    for (const auto& [status, count] : failures) result.message += fmt::format(" {} x{}", status, count);
    result.message += ")";
  }
  return result;
}

void MeshFrontierPlanner::goalFinished(const planner::PlannerState& state, bool reached) {
  (void)state;
  (void)reached;
  for (const auto& k : current_keys_) ++visits_[k];
  current_keys_.clear();
}

}  // namespace dsgx::baselines
