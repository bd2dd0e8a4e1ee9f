#pragma once
// What a camera on the robot sees of a set of voxels: its frustum and a ray through the voxel
// map. Shared by the DSG planner (frontier clusters no viewpoint sees are dropped) and the
// voxel- and mesh-frontier baselines (viewpoint scoring).
//
// Seeing a voxel (visibleVoxels): its centre lies in the camera frustum — the camera at
// camera_height_m above the floor, yawed as the pose, pitched down by camera_pitch_rad (or a
// viewpoint's own pitch), with the ViewpointConfig's horizontal and vertical FoV and
// [min_range_m, max_range_m] — and the straight ray from the camera to it crosses no occupied
// voxel (observed, log-odds >= 0; Amanatides-Woo traversal through the voxel map; unobserved
// voxels do not occlude, as the frontier itself borders them).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/places/voxel_map.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/viewpoints.h"

namespace dsgx::planner {

// The frustum of the camera on a robot at `pose` (ViewpointConfig's FoV, range, height; the
// pitch is camera_pitch_rad unless `pitch_rad` is given, positive down).
class CameraModel {
 public:
  CameraModel(const ViewpointConfig& camera, const Pose2& pose, double floor_z_m,
              std::optional<double> pitch_rad = std::nullopt);
  const Eigen::Vector3d& position() const { return position_; }
  bool inFrustum(const Eigen::Vector3d& p) const;

 private:
  ViewpointConfig camera_;
  Eigen::Vector3d position_;
  Eigen::Matrix3d R_sw_;  // world -> camera (x right, y down, z forward)
  double tan_h_ = 0.0, tan_v_ = 0.0;
};

// True when the segment from `from` to `to` crosses no occupied voxel other than the voxels
// containing its ends.
bool lineOfSight(const places::VoxelMap& map, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// Which of `voxels` (their centres) the camera sees.
std::vector<places::GlobalIndex> visibleVoxels(const places::VoxelMap& map, const CameraModel& model,
                                               const std::vector<places::GlobalIndex>& voxels);
// The same for the camera at `pose` with the fixed pitch.
std::vector<places::GlobalIndex> visibleVoxels(const places::VoxelMap& map,
                                               const ViewpointConfig& camera, const Pose2& pose,
                                               double floor_z_m,
                                               const std::vector<places::GlobalIndex>& voxels);

// Evenly spaced subsample of at most `n` elements (all when fewer).
std::vector<places::GlobalIndex> subsample(const std::vector<places::GlobalIndex>& v, int n);

}  // namespace dsgx::planner
