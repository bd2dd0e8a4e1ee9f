#pragma once
// Voxel regions of interest of the utility (utility.h): unions of spheres (a place's sphere of
// influence), segments with a radius (potential edges between places) and box shells (around
// objects), and the entropy of the occupancy voxels they contain. Private to planner/src.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"

namespace dsgx::planner::detail {

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;
};

// Voxels whose centre lies in the box [lo - t, hi + t] but not in the closed box [lo, hi].
struct Shell {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  // m
  double thickness_m = 0.0;
};

// A voxel belongs to the region when it belongs to any of its primitives (once). A place's
// segments are shared between places (utility_segments.h) and kept apart.
struct Region {
  std::vector<Sphere> spheres;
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
};

struct RegionEntropy {
  double entropy = 0.0;           // sum of the voxels' entropy [nats]
  std::size_t num_voxels = 0;     // voxels of interest
  std::size_t region_voxels = 0;  // every voxel of the region
  std::size_t visited = 0;        // voxels read by the last evaluation
};

// Occupancy probability of a voxel's log-odds.
double occupancyProbability(const places::OccupancyVoxel& voxel);

// A voxel as (its block, its linear index in the block: GridGeometry::linear); sorted by
// block, then index.
using VoxelRef = std::pair<places::BlockIndex, std::uint32_t>;

// The voxels whose centre lies in one primitive, sorted. Only the voxels near the primitive
// are tested (its bounding box).
std::vector<VoxelRef> primitiveVoxels(const Sphere& sphere, const places::GridGeometry& geometry);
// The same, with the squared radii [m^2] for which a sphere of the same centre holds the same
// voxels: [*lo2, *hi2) (the contains test compares each voxel's squared distance, computed the
// same way, with radius^2).
std::vector<VoxelRef> primitiveVoxels(const Sphere& sphere, const places::GridGeometry& geometry,
                                      double* lo2, double* hi2);
std::vector<VoxelRef> primitiveVoxels(const Shell& shell, const places::GridGeometry& geometry);

}  // namespace dsgx::planner::detail
