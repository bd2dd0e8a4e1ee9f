#pragma once
// Internal to the place extractor: its index of GVD voxels and places, and the three steps of
// one update — plan the active region (place_region.cc), compute the region's edges and drop
// small components (place_edges.cc), write the result into the graph (place_apply.cc).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/gvd.h"
#include "dsgx/places/index.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/places/voxels.h"
#include "place_clustering.h"
#include "place_grid.h"

namespace dsgx::places::place_detail {

// A cell's GVD voxels: a sorted set in one vector. Every update walks the cells near the
// sensor in order (their signatures), which a node-based std::set makes a pointer chase; a cell
// holds at most a few hundred GVD voxels, so an insert or erase shifting the tail is cheap.
class CellVoxels {
 public:
  using const_iterator = std::vector<GlobalIndex>::const_iterator;
  // False when g is there already.
  bool insert(const GlobalIndex& g) {
    const auto it = std::lower_bound(voxels_.begin(), voxels_.end(), g);
    if (it != voxels_.end() && *it == g) return false;
    voxels_.insert(it, g);
    return true;
  }
  // False when g is not there.
  bool erase(const GlobalIndex& g) {
    const auto it = std::lower_bound(voxels_.begin(), voxels_.end(), g);
    if (it == voxels_.end() || *it != g) return false;
    voxels_.erase(it);
    return true;
  }
  bool empty() const { return voxels_.empty(); }
  std::size_t size() const { return voxels_.size(); }
  const_iterator begin() const { return voxels_.begin(); }
  const_iterator end() const { return voxels_.end(); }

 private:
  std::vector<GlobalIndex> voxels_;  // sorted, unique
};

struct PlaceRecord {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  BlockIndex cell;                  // cell (ESDF block) of the position: the owner cell
  std::vector<GlobalIndex> voxels;  // the cluster, sorted
};

// What the extractor remembers between updates.
struct PlaceIndex {
  std::optional<GridGeometry> geometry;
  // Every GVD voxel, by cell; kept in step with Gvd::added() / removed().
  std::unordered_map<BlockIndex, CellVoxels, BlockIndexHash> gvd_cells;
  std::size_t gvd_count = 0;
  // Per cell, a hash of its GVD voxels' indices, distances and basis counts when last seen:
  // a cell whose hash changed is re-extracted.
  std::unordered_map<BlockIndex, std::uint64_t, BlockIndexHash> signatures;
  // Which place holds each clustered voxel (0 = none).
  VoxelGrid<dsg::NodeId> labels;
  std::map<dsg::NodeId, PlaceRecord> places;
  std::unordered_map<BlockIndex, std::set<dsg::NodeId>, BlockIndexHash> place_cells;
  std::set<dsg::NodeId> active;  // places re-extracted by the last update
  std::uint64_t next_index = 0;
  // The robot's footprint (PlaceExtractor::addFootprint): floor voxels it stood on, which
  // count as observed support; disks given before the grid geometry was known wait in
  // pending_footprint. Cells above newly covered floor are re-extracted at the next update.
  std::unordered_set<GlobalIndex, GlobalIndexHash> footprint;
  std::vector<std::pair<Eigen::Vector3d, double>> pending_footprint;  // (floor centre, radius) [m]
  std::set<BlockIndex> footprint_cells;
};

// Rasterizes the pending footprint disks into index.footprint (floor voxel = the one just under
// the floor surface) and records the cells up to max_drop_voxels above newly covered floor.
void addPendingFootprint(PlaceIndex& index, const GridGeometry& geo, int max_drop_voxels);

// The cells to re-extract and the places they own.
struct RegionPlan {
  std::set<BlockIndex> cells;
  std::vector<dsg::NodeId> old_places;  // sorted
  std::unordered_set<dsg::NodeId> old_set;
  std::vector<BlockIndex> window;  // cells within active_radius_m of the sensor (is_active)
  bool resynced = false;
};

// Applies the GVD's added / removed lists to `index` (rebuilding it when it no longer matches
// the GVD) and returns the region: everything when sensor_m is null or after a rebuild; else
// the changed cells — those where GVD voxels entered or left the GVD, and those within radius_m
// of the sensor whose signature changed — plus the owner cells of every place holding a voxel
// in a changed cell.
RegionPlan planRegion(PlaceIndex& index, const Gvd& gvd, const Layer<EsdfVoxel>& esdf,
                      const Eigen::Vector3d* sensor_m, double radius_m);
// Cells within radius_m of p that hold GVD voxels or places, sorted.
std::vector<BlockIndex> cellsNear(const PlaceIndex& index, const GridGeometry& geo,
                                  const Eigen::Vector3d& p, double radius_m);

// An edge of a new cluster: to another cluster (`other_cluster`) or to a place outside the
// region (`other_place`).
struct PendingEdge {
  std::size_t cluster = 0;
  std::optional<std::size_t> other_cluster;
  dsg::NodeId other_place = 0;
  double weight_m = 0.0;
  bool along_gvd = false;
};

struct RegionEdges {
  std::vector<PendingEdge> edges;  // deterministic order
  std::vector<bool> dropped;       // per cluster: part of a component smaller than the minimum
  std::size_t filtered = 0;
};

// GVD-adjacency and straight-line edges of the region's clusters, then the component filter.
RegionEdges regionEdges(const PlaceIndex& index, const RegionPlan& plan,
                        const std::vector<Candidate>& candidates, const Clustering& clustering,
                        const Layer<EsdfVoxel>& esdf,
                        const dsg::SceneGraph& graph, const PlacesConfig& config);

// Matches clusters to old region places, then updates the graph and the index.
void applyRegion(PlaceIndex& index, const RegionPlan& plan, const std::vector<Candidate>& candidates,
                 const std::vector<Cluster>& clusters, const RegionEdges& edges,
                 dsg::SceneGraph& graph, const PlacesConfig& config, std::uint64_t stamp_ns,
                 PlaceUpdateStats& stats);

}  // namespace dsgx::places::place_detail
