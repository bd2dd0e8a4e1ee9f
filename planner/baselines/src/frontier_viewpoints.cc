#include "dsgx/baselines/frontier_viewpoints.h"

#include <cmath>
#include <limits>
#include <random>

#include "dsgx/render/camera.h"

namespace dsgx::baselines {

using places::GlobalIndex;

CameraModel::CameraModel(const planner::ViewpointConfig& camera, const planner::Pose2& pose,
                         double floor_z_m)
    : camera_(camera) {
  position_ = Eigen::Vector3d(pose.xy.x(), pose.xy.y(), floor_z_m + camera.camera_height_m);
  R_sw_ = render::sensorPose(position_, pose.yaw_rad, camera.camera_pitch_rad).linear().transpose();
  tan_h_ = std::tan(0.5 * camera.horizontal_fov_deg * M_PI / 180.0);
  tan_v_ = std::tan(0.5 * camera.vertical_fov_deg * M_PI / 180.0);
}

bool CameraModel::inFrustum(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - position_;
  const double range = d.norm();
  if (range < camera_.min_range_m || range > camera_.max_range_m) return false;
  const Eigen::Vector3d q = R_sw_ * d;
  if (q.z() <= 0) return false;
  return std::abs(q.x()) <= tan_h_ * q.z() && std::abs(q.y()) <= tan_v_ * q.z();
}

bool lineOfSight(const places::VoxelMap& map, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const places::GridGeometry& geo = map.geometry();
  const double vs = geo.voxel_size_m;
  GlobalIndex g = geo.globalIndexOf(from);
  const GlobalIndex end = geo.globalIndexOf(to);
  const Eigen::Vector3d d = to - from;
  int step[3];
  double t_max[3], t_delta[3];
  int cur[3] = {g.x, g.y, g.z};
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      t_max[a] = ((cur[a] + 1) * vs - from[a]) / d[a];
      t_delta[a] = vs / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_max[a] = (cur[a] * vs - from[a]) / d[a];
      t_delta[a] = -vs / d[a];
    } else {
      step[a] = 0;
      t_max[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  // Bounded by the number of voxel faces the segment can cross.
  const int max_steps = std::abs(end.x - g.x) + std::abs(end.y - g.y) + std::abs(end.z - g.z) + 3;
  for (int i = 0; i < max_steps; ++i) {
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > 1.0) break;
    cur[a] += step[a];
    t_max[a] += t_delta[a];
    const GlobalIndex c(cur[0], cur[1], cur[2]);
    if (c == end) break;
    const places::OccupancyVoxel* o = map.occupancy().findVoxel(c);
    if (o != nullptr && o->observed && o->log_odds >= 0.0f) return false;
  }
  return true;
}

std::vector<GlobalIndex> visibleVoxels(const places::VoxelMap& map,
                                       const planner::ViewpointConfig& camera,
                                       const planner::Pose2& pose, double floor_z_m,
                                       const std::vector<GlobalIndex>& voxels) {
  const CameraModel model(camera, pose, floor_z_m);
  std::vector<GlobalIndex> out;
  for (const GlobalIndex& g : voxels) {
    const Eigen::Vector3d c = map.geometry().centerOf(g);
    if (model.inFrustum(c) && lineOfSight(map, model.position(), c)) out.push_back(g);
  }
  return out;
}

std::vector<GlobalIndex> subsample(const std::vector<GlobalIndex>& v, int n) {
  if (static_cast<int>(v.size()) <= n) return v;
  std::vector<GlobalIndex> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    out.push_back(v[static_cast<std::size_t>(i) * v.size() / static_cast<std::size_t>(n)]);
  return out;
}

std::optional<ClusterViewpoint> bestViewpoint(const places::FrontierCluster& cluster,
                                              const places::VoxelMap& map,
                                              BaselineNavigation& navigation,
                                              const planner::ViewpointConfig& camera,
                                              const FrontierViewConfig& config, double floor_z_m,
                                              std::uint64_t salt) {
  if (cluster.voxels.empty()) return std::nullopt;
  const GlobalIndex first = cluster.voxels.front();
  std::seed_seq seq{static_cast<std::uint32_t>(config.seed), static_cast<std::uint32_t>(config.seed >> 32),
                    static_cast<std::uint32_t>(salt), static_cast<std::uint32_t>(salt >> 32),
                    static_cast<std::uint32_t>(first.x), static_cast<std::uint32_t>(first.y),
                    static_cast<std::uint32_t>(first.z)};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const std::vector<GlobalIndex> scored = subsample(cluster.voxels, config.max_scored_voxels);
  const Eigen::Vector2d c = cluster.centroid.head<2>();
  std::optional<ClusterViewpoint> best;
  for (const double r : config.ring_radii_m) {
    const double phi = phase(rng);
    for (int k = 0; k < config.samples_per_ring; ++k) {
      const double a = phi + 2.0 * M_PI * k / config.samples_per_ring;
      const Eigen::Vector2d xy = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (!navigation.acceptable(xy, floor_z_m)) continue;
      planner::Pose2 pose{xy, std::atan2(c.y() - xy.y(), c.x() - xy.x())};
      std::vector<GlobalIndex> seen = visibleVoxels(map, camera, pose, floor_z_m, scored);
      if (static_cast<int>(seen.size()) < config.min_visible_voxels) continue;
      if (best && seen.size() <= best->visible) continue;
      ClusterViewpoint v;
      v.pose = pose;
      v.visible = seen.size();
      v.gain = static_cast<double>(seen.size()) * static_cast<double>(cluster.voxels.size()) /
               static_cast<double>(scored.size());
      v.seen = std::move(seen);
      best = std::move(v);
    }
  }
  return best;
}

}  // namespace dsgx::baselines
