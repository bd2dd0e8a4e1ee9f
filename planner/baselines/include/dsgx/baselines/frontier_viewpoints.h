#pragma once
// Viewpoints for frontier clusters (as FUEL samples them): candidate robot positions on rings
// around the cluster's centroid (ring_radii_m x samples_per_ring, the bearings of each ring
// offset by a seeded random phase), accepted in observed free space with the robot's clearance
// (BaselineNavigation::acceptable), facing the centroid; each is scored by how many of the
// cluster's frontier voxels it sees and the best one is the cluster's viewpoint.
//
// Seeing a voxel: dsgx/planner/visibility.h (the camera frustum and a ray through the map).
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/baselines/baseline_navigation.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/core/config.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/planner/viewpoints.h"
#include "dsgx/planner/visibility.h"

namespace dsgx::baselines {

struct FrontierViewConfig {
  std::vector<double> ring_radii_m = {1.0, 1.5, 2.0, 2.5};  // around the cluster centroid [m]
  int samples_per_ring = 12;
  int max_scored_voxels = 150;  // a cluster's voxels are subsampled (evenly) to this many
  int min_visible_voxels = 4;   // viewpoints that see fewer are rejected
  std::uint64_t seed = 1;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("ring_radii_m", ring_radii_m, "ring radii around a cluster's centroid [m]",
            Range{0.05, 100.0});
    v.field("samples_per_ring", samples_per_ring, "viewpoints sampled per ring", Range{1, 360});
    v.field("max_scored_voxels", max_scored_voxels, "cluster voxels scored per viewpoint",
            Range{1, 100000});
    v.field("min_visible_voxels", min_visible_voxels, "least frontier voxels a viewpoint must see",
            Range{1, 100000});
    v.field("seed", seed, "seed of the ring phases", Range{0, 1.8e19});
  }
};

using planner::CameraModel;
using planner::lineOfSight;
using planner::subsample;
using planner::visibleVoxels;

struct ClusterViewpoint {
  planner::Pose2 pose;
  std::size_t visible = 0;                   // scored voxels seen
  double gain = 0.0;                          // estimated frontier voxels seen (scaled to the cluster)
  std::vector<places::GlobalIndex> seen;      // the scored voxels seen
};

// Candidates on the rings around the cluster, deterministic for (seed, decision, cluster's first
// voxel); the best by `visible` (ties: the first sampled), or nullopt when none is acceptable
// and sees min_visible_voxels.
std::optional<ClusterViewpoint> bestViewpoint(const places::FrontierCluster& cluster,
                                              const places::VoxelMap& map,
                                              BaselineNavigation& navigation,
                                              const planner::ViewpointConfig& camera,
                                              const FrontierViewConfig& config, double floor_z_m,
                                              std::uint64_t salt);

}  // namespace dsgx::baselines
