#pragma once
// Voxel frontiers (Yamauchi's frontiers in 3D, as FUEL computes them): observed-free voxels of
// the occupancy layer next to unobserved ones, at heights the camera can see, clustered with
// 26-connectivity, with large clusters split along their principal axis. Used by the
// voxel-frontier baseline (planner/baselines/) and by the DSG planner's frontier fallback
// (DsgPlannerConfig::frontier_source "clusters", in the robot's driving band).
//
// Definitions.
//  - free: the occupancy voxel is observed with log-odds < free_max_log_odds.
//  - unobserved: neither the occupancy layer nor the TSDF has observed the voxel (block missing,
//    or occupancy.observed == false and tsdf.weight == 0). The TSDF is consulted because the
//    occupancy hit band (half a voxel along the ray) is thinner than a voxel for oblique rays:
//    the voxel just behind a wall may miss it while the TSDF, which integrates up to the
//    truncation behind the surface, has seen it. Without that, every wall seen at a grazing
//    angle would be lined with false frontiers.
//  - frontier: free, at min_height_m <= z - floor <= max_height_m (voxel centre), and with at
//    least one unobserved voxel among its 6 face neighbours (26 with use_26_neighbourhood).
//
// Incremental update. The frontier voxels are kept per block. update() re-extracts only the
// blocks whose TSDF generation changed since the last call (occupancy and TSDF are integrated
// together, so the TSDF block's generation counts both) and their 26 neighbour blocks, whose
// border voxels read them; a change of floor height or of the map object re-extracts all.
// extractAll() is the full re-extraction (reference and benchmark baseline).
#include <cstddef>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/places/index.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::places {

struct FrontierConfig {
  double min_height_m = 0.2;           // lowest frontier voxel centre above the floor [m]
  double max_height_m = 1.8;           // highest [m]: the camera (1 m, pitched down) sees this band
  bool use_26_neighbourhood = false;   // unobserved neighbour among 26 instead of 6
  double free_max_log_odds = 0.0;      // observed voxels below this log-odds are free
  int max_cluster_voxels = 200;        // larger clusters are split along their principal axis
  int min_cluster_voxels = 8;          // smaller clusters are dropped (noise, slivers)
  bool incremental = true;             // false: full re-extraction on every update

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("min_height_m", min_height_m, "lowest frontier height above the floor [m]",
            Range{-1.0, 10.0});
    v.field("max_height_m", max_height_m, "highest frontier height above the floor [m]",
            Range{-1.0, 10.0});
    v.field("use_26_neighbourhood", use_26_neighbourhood,
            "an unobserved voxel among 26 (not 6) neighbours makes a frontier");
    v.field("free_max_log_odds", free_max_log_odds, "observed voxels below this are free",
            Range{-50.0, 50.0});
    v.field("max_cluster_voxels", max_cluster_voxels, "clusters above this size are split",
            Range{2, 1000000});
    v.field("min_cluster_voxels", min_cluster_voxels, "clusters below this size are dropped",
            Range{1, 1000000});
    v.field("incremental", incremental, "re-extract only the changed blocks");
  }
};

// Throws InputError naming "<prefix>.<key>" (also for min_height_m > max_height_m).
void validateFrontierConfig(const FrontierConfig& config, const std::string& prefix);

// Voxel predicates (see the header comment).
bool isFreeVoxel(const places::VoxelMap& map, const places::GlobalIndex& g, double free_max_log_odds);
bool isUnobservedVoxel(const places::VoxelMap& map, const places::GlobalIndex& g);
bool isFrontierVoxel(const places::VoxelMap& map, const places::GlobalIndex& g,
                     const FrontierConfig& config, double floor_z_m);

struct FrontierUpdateStats {
  std::size_t blocks_extracted = 0;  // blocks whose frontier voxels were recomputed
  std::size_t blocks_total = 0;      // allocated occupancy blocks
  std::size_t frontier_voxels = 0;
  bool full = false;                 // everything was re-extracted
};

class FrontierExtractor {
 public:
  // Throws InputError ("<prefix>.<key>") on a bad config. Timer "places/frontier_extract".
  explicit FrontierExtractor(FrontierConfig config, core::Timings* timings = nullptr,
                             const std::string& prefix = "frontier");

  FrontierUpdateStats update(const places::VoxelMap& map, double floor_z_m);
  // Every frontier voxel, sorted.
  std::vector<places::GlobalIndex> voxels() const;
  // The blocks whose frontier voxels the last update changed (gained, lost or replaced), sorted;
  // after a full re-extraction every block that had or has frontier voxels.
  const std::vector<places::BlockIndex>& changedBlocks() const { return changed_; }
  // The frontier voxels of one block, sorted; nullptr when it has none.
  const std::vector<places::GlobalIndex>* findBlockVoxels(const places::BlockIndex& b) const;
  bool contains(const places::GlobalIndex& g) const;
  const FrontierConfig& config() const { return config_; }

 private:
  void extractBlock(const places::VoxelMap& map, const places::BlockIndex& b, double floor_z_m);

  FrontierConfig config_;
  core::Timings* timings_;
  const places::VoxelMap* map_ = nullptr;
  double floor_z_m_ = 0.0;
  // The TSDF generation of each block at its last extraction (one hash look-up a block).
  std::unordered_map<places::BlockIndex, std::uint64_t, places::BlockIndexHash> seen_generation_;
  // Sets block b's frontier voxels (none: erases it), recording b in changed_ if they differ.
  void setBlock(const places::BlockIndex& b, std::vector<places::GlobalIndex> found);

  std::map<places::BlockIndex, std::vector<places::GlobalIndex>> by_block_;  // sorted per block
  std::vector<places::BlockIndex> changed_;
};

// Full re-extraction over every allocated occupancy block (sorted).
std::vector<places::GlobalIndex> extractAllFrontiers(const places::VoxelMap& map,
                                                     const FrontierConfig& config, double floor_z_m);

// A cluster of frontier voxels.
struct FrontierCluster {
  std::vector<places::GlobalIndex> voxels;        // sorted
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the voxel centres [m]
  Eigen::Vector3d principal_axis = Eigen::Vector3d::UnitX();  // unit, largest-variance direction
};

// Mean and principal axis of voxel centres (PCA of the 3x3 covariance, Eigen's self-adjoint
// solver; the axis is signed so that its largest component is positive, for determinism).
FrontierCluster makeCluster(std::vector<places::GlobalIndex> voxels,
                            const places::GridGeometry& geometry);

// The 26-connected components of `sorted` (sorted, without repeats), each in breadth-first
// order from its smallest voxel; components in the order of their smallest voxel.
std::vector<std::vector<places::GlobalIndex>> frontierComponents(
    const std::vector<places::GlobalIndex>& sorted);
// One component's clusters (clusterFrontiers' rule): none below min_cluster_voxels, else the
// component split along its principal axis into pieces of at most max_cluster_voxels.
std::vector<FrontierCluster> componentClusters(std::vector<places::GlobalIndex> component,
                                               const places::GridGeometry& geometry,
                                               int max_cluster_voxels, int min_cluster_voxels);
// 26-connected components of `voxels` (any order), each split recursively in two by the plane
// through its centroid normal to its principal axis while larger than max_cluster_voxels;
// components below min_cluster_voxels are dropped. Sorted by their first voxel.
std::vector<FrontierCluster> clusterFrontiers(const std::vector<places::GlobalIndex>& voxels,
                                              const places::GridGeometry& geometry,
                                              int max_cluster_voxels, int min_cluster_voxels);

// The recursive principal-axis split alone (no connectivity): pieces of <= max_voxels each.
std::vector<FrontierCluster> splitCluster(const FrontierCluster& cluster,
                                          const places::GridGeometry& geometry, int max_voxels);

}  // namespace dsgx::places
