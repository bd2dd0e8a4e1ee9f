#include "dsgx/places/frontier_layer.h"

#include <algorithm>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_locator.h"

namespace dsgx::places {
namespace {

FrontierConfig voxelConfigOf(const FrontierLayerConfig& config) {
  FrontierConfig c;
  c.min_height_m = config.min_height_m;
  c.max_height_m = config.max_height_m;
  c.min_cluster_voxels = config.min_cluster_voxels;
  c.max_cluster_voxels = config.max_cluster_voxels;
  return c;
}

const FrontierLayerConfig& validated(const FrontierLayerConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  if (!(config.min_height_m <= config.max_height_m))
    throw InputError(prefix + ": the height band [" + std::to_string(config.min_height_m) + ", " +
                     std::to_string(config.max_height_m) + "] m is empty");
  return config;
}

// Node attributes of one cluster (the header's table).
dsg::PlaceNodeAttributes attributesOf(const FrontierCluster& c, const GridGeometry& geometry,
                                      std::uint64_t stamp_ns) {
  dsg::PlaceNodeAttributes a;
  a.position = c.centroid;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double radius = 0.0;
  for (const GlobalIndex& g : c.voxels) {
    const Eigen::Vector3d p = geometry.centerOf(g);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    radius = std::max(radius, (p - c.centroid).norm());
  }
  const double voxel = geometry.voxel_size_m;
  a.distance = radius + 0.5 * voxel;
  a.frontier_scale = (hi - lo).array() + voxel;
  a.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), c.principal_axis);
  a.num_frontier_voxels = c.voxels.size();
  a.real_place = false;
  a.active_frontier = true;
  a.last_update_time_ns = stamp_ns;
  return a;
}

}  // namespace

dsg::NodeId frontierNodeId(std::size_t index) {
  return dsg::NodeSymbol(dsg::layout::kFrontierPrefix, index).id();
}

FrontierLayer::FrontierLayer(const FrontierLayerConfig& config, core::Timings* timings,
                             const std::string& prefix)
    : config_(validated(config, prefix)),
      timings_(timings),
      extractor_(voxelConfigOf(config_), timings, prefix) {}

FrontierLayerStats FrontierLayer::update(const VoxelMap& map, double floor_z_m,
                                         dsg::SceneGraph& graph, std::uint64_t stamp_ns) {
  FrontierLayerStats stats;
  if (!config_.enable) return stats;
  const FrontierUpdateStats extracted = extractor_.update(map, floor_z_m);
  stats.frontier_voxels = extracted.frontier_voxels;
  updateComponents(map.geometry(), extracted.full, stats);
  writeNodes(map, graph, stamp_ns);
  stats.nodes = clusters_.size();
  return stats;
}

void FrontierLayer::updateComponents(const GridGeometry& geometry, bool full,
                                     FrontierLayerStats& stats) {
  core::ScopedTimer timer(timings_, "places/frontier_cluster");
  // Blocks in or beside a changed one: a component reaching none of them is unchanged (its
  // voxels are, and no changed voxel can touch it).
  std::vector<BlockIndex> near;
  if (!full)
    for (const BlockIndex& b : extractor_.changedBlocks())
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near.emplace_back(b.x + dx, b.y + dy, b.z + dz);
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  const auto isNear = [&near](const BlockIndex& b) {
    return std::binary_search(near.begin(), near.end(), b);
  };
  // What is clustered again: the voxels of the near blocks (as they are now) and the other
  // voxels of the components that reach them (unchanged, their blocks did not change).
  std::vector<GlobalIndex> pool;
  std::vector<Component> kept;
  if (full) {
    pool = extractor_.voxels();
  } else {
    for (Component& c : components_) {
      if (std::none_of(c.blocks.begin(), c.blocks.end(), isNear)) {
        kept.push_back(std::move(c));
        continue;
      }
      for (const GlobalIndex& g : c.voxels)
        if (!isNear(geometry.blockOf(g))) pool.push_back(g);
    }
    for (const BlockIndex& b : near)
      if (const auto* voxels = extractor_.findBlockVoxels(b))
        pool.insert(pool.end(), voxels->begin(), voxels->end());
    std::sort(pool.begin(), pool.end());
  }
  stats.components_kept = kept.size();
  for (std::vector<GlobalIndex>& voxels : frontierComponents(pool)) {
    Component c;
    c.voxels = voxels;
    std::sort(c.voxels.begin(), c.voxels.end());
    for (const GlobalIndex& g : c.voxels) c.blocks.push_back(geometry.blockOf(g));
    std::sort(c.blocks.begin(), c.blocks.end());
    c.blocks.erase(std::unique(c.blocks.begin(), c.blocks.end()), c.blocks.end());
    c.pieces = componentClusters(std::move(voxels), geometry, config_.max_cluster_voxels,
                                 config_.min_cluster_voxels);
    kept.push_back(std::move(c));
  }
  components_ = std::move(kept);
  stats.components = components_.size();
  previous_.swap(clusters_);
  clusters_.clear();
  for (const Component& c : components_)
    clusters_.insert(clusters_.end(), c.pieces.begin(), c.pieces.end());
  std::sort(clusters_.begin(), clusters_.end(), [](const FrontierCluster& a, const FrontierCluster& b) {
    return a.voxels.front() < b.voxels.front();
  });
}

void FrontierLayer::writeNodes(const VoxelMap& map, dsg::SceneGraph& graph,
                               std::uint64_t stamp_ns) {
  core::ScopedTimer timer(timings_, "places/frontier_nodes");
  // Nodes F<i> that stay are rewritten in place, or left as they are when their cluster is the
  // last update's F<i> (their one edge kept when the nearest place is the same); whatever else
  // is in the layer goes.
  if (graph.numNodes(dsg::layout::kFrontierLayer) > clusters_.size())
    for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kFrontierLayer))
      if (dsg::NodeSymbol(id).index() >= clusters_.size()) graph.removeNode(id);
  NearestPlaceBatch nearest(graph, clusters_.size());  // the places do not change below
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    const FrontierCluster& c = clusters_[i];
    const dsg::NodeId id = frontierNodeId(i);
    const auto place = nearest.nearest(c.centroid);
    dsg::Node* node = graph.findNode(id);
    const bool same = i < previous_.size() && previous_[i].voxels == c.voxels;
    if (same && node != nullptr && node->layer() == dsg::layout::kFrontierLayer &&
        node->as<dsg::PlaceNodeAttributes>() != nullptr) {
      const auto& adjacent = node->adjacent();
      if (place && adjacent.size() == 1 && *adjacent.begin() == place->id) continue;
    }
    dsg::PlaceNodeAttributes attrs = attributesOf(c, map.geometry(), stamp_ns);
    if (node != nullptr && node->layer() != dsg::layout::kFrontierLayer) {
      throw InputError("node " + dsg::NodeSymbol(id).str() + ": the frontier layer's id is taken "
                       "by a node of layer " + dsg::layerName(node->layer()));
    }
    if (node != nullptr && node->as<dsg::PlaceNodeAttributes>() == nullptr) {
      graph.removeNode(id);  // not what this layer writes: made anew below
      node = nullptr;
    }
    if (node == nullptr) {
      graph.addNode(dsg::layout::kFrontierLayer, id, std::move(attrs));
      if (place) graph.addEdge(id, place->id);
      continue;
    }
    if (!same) *node->as<dsg::PlaceNodeAttributes>() = std::move(attrs);
    bool linked = false;
    const std::vector<dsg::NodeId> adjacent(node->adjacent().begin(), node->adjacent().end());
    for (const dsg::NodeId other : adjacent) {
      if (place && other == place->id) {
        linked = true;
        continue;
      }
      graph.removeEdge(id, other);  // an old nearest place, or an edge of someone else's
    }
    if (place && !linked) graph.addEdge(id, place->id);
  }
}

const FrontierCluster* FrontierLayer::findCluster(dsg::NodeId id) const {
  const dsg::NodeSymbol s(id);
  if (s.prefix() != dsg::layout::kFrontierPrefix || s.index() >= clusters_.size()) return nullptr;
  return &clusters_[s.index()];
}

}  // namespace dsgx::places
