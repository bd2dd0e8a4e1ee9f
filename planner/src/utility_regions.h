#pragma once
// Voxel regions of interest of the utility (utility.h): unions of spheres (a place's sphere of
// influence), segments with a radius (potential edges between places) and box shells (around
// objects), and the entropy of the occupancy voxels they contain. Private to planner/src.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"

namespace dsgx::planner::detail {

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;
};

// Voxels whose centre lies within radius_m of the segment [a, b]; none when `blocked`.
struct Segment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;
  bool blocked = false;
};

// Voxels whose centre lies in the box [lo - t, hi + t] but not in the closed box [lo, hi].
struct Shell {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  // m
  double thickness_m = 0.0;
};

// A voxel belongs to the region when it belongs to any of its primitives (once).
struct Region {
  std::vector<Sphere> spheres;
  std::vector<Segment> segments;
  std::vector<Shell> shells;
};

// Which voxels are of interest and their entropy: unobserved voxels (log 2) and observed ones
// with free_max < p < occupied_min (binary entropy of p); others 0.
struct VoxelInterest {
  double free_max = 0.35;
  double occupied_min = 0.65;
  // Unobserved voxels count only next to (6-neighbour) observed free space.
  bool frontier_only = false;
  // The voxel's entropy [nats] and whether it is of interest; `voxel` null = unobserved.
  double entropy(const places::OccupancyVoxel* voxel, bool& of_interest) const;
  bool settledOccupied(const places::OccupancyVoxel* voxel) const;
  bool nextToObservedFree(const places::Layer<places::OccupancyVoxel>& layer,
                          const places::GlobalIndex& g) const;
};

struct RegionEntropy {
  double entropy = 0.0;          // sum of the voxels' entropy [nats]
  std::size_t num_voxels = 0;    // voxels of interest
  std::size_t region_voxels = 0;  // every voxel of the region
  std::size_t visited = 0;       // voxels tested
};

// Sorted, unique indices of the blocks that the primitives' bounding boxes overlap (blocked
// segments included, so that their unblocking is noticed).
std::vector<places::BlockIndex> regionBlocks(const Region& region,
                                             const places::GridGeometry& geometry);

// Marks the segments whose centre line (sampled every quarter voxel) crosses a settled
// occupied voxel.
void markBlockedSegments(Region& region, const places::Layer<places::OccupancyVoxel>& layer,
                         const VoxelInterest& interest);

// Entropy of the region over `blocks` (regionBlocks' output), summed in block order then
// voxel order, so that equal inputs give bit-identical sums.
RegionEntropy regionEntropy(const Region& region, const std::vector<places::BlockIndex>& blocks,
                            const places::Layer<places::OccupancyVoxel>& layer,
                            const VoxelInterest& interest);

}  // namespace dsgx::planner::detail
