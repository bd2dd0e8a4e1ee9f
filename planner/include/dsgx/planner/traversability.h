#pragma once
// Whether the ground robot fits at a floor point, from the ESDF: every voxel of the column
// above the point between min_height_m and max_height_m (above the floor) must be observed,
// free, and at least robot_radius_m + margin_m from the nearest surface.
//
// Why a column and not one voxel: the ESDF is 3D, so near the floor it holds the distance to
// the floor itself; starting the column at min_height_m (> radius + margin) keeps the floor
// out while still seeing every obstacle taller than min_height_m. Lower obstacles (< 0.3 m by
// default) are not seen by this check; the places layer and the GT footprint cover them.
// The column holds the voxels whose centres lie between the two heights. Nearest-voxel
// lookup, no interpolation.
#include <utility>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"

namespace dsgx::planner {

struct ClearanceConfig {
  double robot_radius_m = 0.20;  // GroundTruth::robot default
  // Extra clearance beyond the radius [m]. 0 by default: ESDF distances run between voxel
  // centres (0.10 m), and furnished rooms leave passages of 0.21-0.25 m column clearance that
  // a 0.20 m robot fits through.
  double margin_m = 0.0;
  double min_height_m = 0.30;    // lowest checked voxel above the floor [m]
  double max_height_m = 1.20;    // highest checked voxel above the floor (robot height) [m]

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("robot_radius_m", robot_radius_m, "robot radius [m]", Range{0.01, 5.0});
    v.field("margin_m", margin_m, "clearance beyond the robot radius [m]", Range{0.0, 2.0});
    v.field("min_height_m", min_height_m, "lowest checked height above the floor [m]",
            Range{0.0, 5.0});
    v.field("max_height_m", max_height_m, "highest checked height above the floor [m]",
            Range{0.0, 5.0});
  }
};

class EsdfClearance {
 public:
  // Throws InputError (key "clearance.<field>") on a bad config or min_height_m > max_height_m.
  // Keeps a reference to `esdf`, which must outlive this object.
  EsdfClearance(const places::Layer<places::EsdfVoxel>& esdf, ClearanceConfig config);

  // Smallest ESDF distance over the column [m]; -inf when a voxel is unknown, inside or a site.
  double clearance(const Eigen::Vector2d& xy, double floor_z_m) const;
  // clearance >= robot_radius_m + margin_m.
  bool isFree(const Eigen::Vector2d& xy, double floor_z_m) const;
  // Like isFree, but unobserved voxels pass: no observed voxel of the column is an obstacle or
  // closer than robot_radius_m + margin_m to one. For the robot's own surroundings, which its
  // camera (above and looking ahead) cannot see but its body occupies.
  bool isFreeOrUnknown(const Eigen::Vector2d& xy, double floor_z_m) const;
  // Smallest ESDF distance over the column's observed voxels [m]: -inf when an observed voxel
  // is inside an obstacle, 0 for a site (the band at a surface), +inf when none is observed. Unlike clearance(), unknown
  // voxels do not count: the measure of how close the robot is to what it has seen.
  double observedClearance(const Eigen::Vector2d& xy, double floor_z_m) const;
  // Every point of the segment, at steps of half a voxel, is free.
  bool isSegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double floor_z_m) const;

  const ClearanceConfig& config() const { return config_; }
  double voxelSizeM() const { return esdf_.geometry().voxel_size_m; }

 private:
  // First and last voxel z index of the column over a floor at floor_z_m.
  std::pair<int, int> columnRange(double voxel_m, double floor_z_m) const;

  const places::Layer<places::EsdfVoxel>& esdf_;
  ClearanceConfig config_;
};

}  // namespace dsgx::planner
