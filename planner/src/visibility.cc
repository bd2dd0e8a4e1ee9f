#include "dsgx/planner/visibility.h"

#include <cmath>
#include <limits>

#include "dsgx/render/camera.h"

namespace dsgx::planner {

using places::GlobalIndex;

CameraModel::CameraModel(const ViewpointConfig& camera, const Pose2& pose, double floor_z_m,
                         std::optional<double> pitch_rad)
    : camera_(camera) {
  position_ = Eigen::Vector3d(pose.xy.x(), pose.xy.y(), floor_z_m + camera.camera_height_m);
  R_sw_ = render::sensorPose(position_, pose.yaw_rad, pitch_rad.value_or(camera.camera_pitch_rad))
              .linear()
              .transpose();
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

std::vector<GlobalIndex> visibleVoxels(const places::VoxelMap& map, const CameraModel& model,
                                       const std::vector<GlobalIndex>& voxels) {
  std::vector<GlobalIndex> out;
  for (const GlobalIndex& g : voxels) {
    const Eigen::Vector3d c = map.geometry().centerOf(g);
    if (model.inFrustum(c) && lineOfSight(map, model.position(), c)) out.push_back(g);
  }
  return out;
}

std::vector<GlobalIndex> visibleVoxels(const places::VoxelMap& map, const ViewpointConfig& camera,
                                       const Pose2& pose, double floor_z_m,
                                       const std::vector<GlobalIndex>& voxels) {
  return visibleVoxels(map, CameraModel(camera, pose, floor_z_m), voxels);
}

std::vector<GlobalIndex> subsample(const std::vector<GlobalIndex>& v, int n) {
  if (static_cast<int>(v.size()) <= n) return v;
  std::vector<GlobalIndex> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    out.push_back(v[static_cast<std::size_t>(i) * v.size() / static_cast<std::size_t>(n)]);
  return out;
}

}  // namespace dsgx::planner
