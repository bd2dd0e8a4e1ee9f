#pragma once
// The driving-height frontier as scene-graph entities: where observed free space continues,
// unobserved, at the robot's body height (frontier_voxels.h), each 26-connected cluster of the
// voxel map's frontier becomes a frontier node of the DSG. The DSG planner's fallback takes
// its candidates from these nodes (planner/dsg_planner.h, frontier_source "clusters"), so the
// planner does no frontier search of its own; every planner's DSG carries them (dsg.json).
//
// Layout (dsgx_layout.h): layer 3 (PLACES), partition 1 (kFrontierLayer), symbol 'F', as
// Spark-DSG's PlaceNodeAttributes with real_place = false and active_frontier = true (Hydra
// keeps its frontiers in the places layer the same way; dsgx puts them in a partition of their
// own so that every reader of the places proper — rooms, eval, the place graph — sees only
// real places):
//   position             the centroid of the cluster's voxel centres [m]
//   distance             the largest distance of a voxel centre from it + half a voxel [m]
//   frontier_scale       the extent of the voxels' axis-aligned box, voxel faces included [m]
//   orientation          the rotation of x onto the cluster's principal axis
//   num_frontier_voxels  the cluster's voxels
//   last_update_time_ns  the update that last changed its cluster
//   edge                 to the place nearest the centroid (places::findNearestPlace: the
//                        sphere holding it, else the nearest centre; none before the first
//                        place), not a parent edge; its only edge (the layer removes others)
// The nodes are rebuilt after every update: ids F0, F1, ... follow the clusters' order
// (clusterFrontiers: by their first voxel), so an id names a cluster of this update only.
// The voxels themselves stay here (findCluster), beside the voxel map they index, not in the
// graph.
//
// Cost: the voxel frontier is re-extracted incrementally (changed blocks only), and so is the
// clustering: a 26-connected component none of whose voxels lies in or beside (26 blocks) a
// block whose frontier voxels changed is the same component as before, with the same clusters;
// only the others are clustered again. The result is clusterFrontiers' over every frontier
// voxel, exactly (a test compares them frame by frame). Nodes are rewritten in place. Timers
// "places/frontier_extract", "places/frontier_cluster", "places/frontier_nodes".
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::places {

struct FrontierLayerConfig {
  bool enable = true;             // false: no frontier nodes (the DSG planner's "clusters" needs them)
  int min_cluster_voxels = 5;     // smaller clusters are no node (slivers)
  int max_cluster_voxels = 200;   // larger clusters are split along their principal axis
  // The robot's body band above the floor [m]. Not a key of its own: the app copies the DSG
  // planner's clearance band (planner.clearance.min_height_m, the scene robot's height), so
  // that the frontier is where the robot drives.
  double min_height_m = 0.30;
  double max_height_m = 1.20;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("enable", enable, "frontier nodes in the DSG (the dsg planner's fallback needs them)");
    v.field("min_cluster_voxels", min_cluster_voxels, "frontier clusters below this size are no node",
            Range{1, 1000000});
    v.field("max_cluster_voxels", max_cluster_voxels,
            "frontier clusters above this size are split along their principal axis",
            Range{2, 1000000});
  }
};

struct FrontierLayerStats {
  std::size_t frontier_voxels = 0;
  std::size_t nodes = 0;            // frontier nodes after the update
  std::size_t components = 0;       // 26-connected components (clusters before the split)
  std::size_t components_kept = 0;  // of them, kept from the last update without clustering
};

class FrontierLayer {
 public:
  // Throws InputError naming "<prefix>.<key>" on a bad config.
  explicit FrontierLayer(const FrontierLayerConfig& config = {}, core::Timings* timings = nullptr,
                         const std::string& prefix = "dsg.frontiers");

  // Brings the frontier nodes of `graph` up to date with `map` (floor height under the robot
  // [m]; stamp = last_update_time_ns of the nodes whose cluster changed). One layer writes
  // one graph. A disabled layer does nothing.
  FrontierLayerStats update(const VoxelMap& map, double floor_z_m, dsg::SceneGraph& graph,
                            std::uint64_t stamp_ns);

  // The cluster behind frontier node `id` of the last update; nullptr when there is none.
  const FrontierCluster* findCluster(dsg::NodeId id) const;
  // The frontier voxel predicate the layer extracts with (band, free threshold).
  const FrontierConfig& voxelConfig() const { return extractor_.config(); }
  const FrontierLayerConfig& config() const { return config_; }

 private:
  // A 26-connected component of the frontier voxels and what it was split into.
  struct Component {
    std::vector<BlockIndex> blocks;      // holding its voxels, sorted
    std::vector<GlobalIndex> voxels;     // sorted
    std::vector<FrontierCluster> pieces;  // componentClusters (none: too small)
  };
  // The components after an incremental extraction (full: every one is clustered again).
  void updateComponents(const GridGeometry& geometry, bool full, FrontierLayerStats& stats);
  void writeNodes(const VoxelMap& map, dsg::SceneGraph& graph, std::uint64_t stamp_ns);

  FrontierLayerConfig config_;
  core::Timings* timings_;
  FrontierExtractor extractor_;
  std::vector<Component> components_;
  std::vector<FrontierCluster> clusters_;   // clusters_[i] is node F<i>
  std::vector<FrontierCluster> previous_;  // the last update's clusters_
};

// The frontier node id of cluster `index` ('F' symbol).
dsg::NodeId frontierNodeId(std::size_t index);

}  // namespace dsgx::places
