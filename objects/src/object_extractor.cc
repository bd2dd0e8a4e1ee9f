#include "dsgx/objects/object_extractor.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <tuple>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/objects/euclidean_clustering.h"
#include "dsgx/objects/place_attachment.h"
#include "dsgx/objects/row_split.h"
#include "dsgx/objects/surface_voxels.h"
#include "dsgx/objects/floor_completion.h"
#include "dsgx/objects/wall_completion.h"

namespace dsgx::objects {

using places::BlockIndex;
using places::GlobalIndex;
using Voxels = std::vector<GlobalIndex>;

// The outcome of one recluster before it is written: the new member sets of the objects it
// touched (existing or new ids) and the objects it ends.
struct ObjectExtractor::Pending {
  std::map<dsg::NodeId, Voxels> voxels;
  std::map<dsg::NodeId, std::uint16_t> classes;
  std::set<dsg::NodeId> created;
  std::set<dsg::NodeId> removed;  // support vanished
  std::set<dsg::NodeId> merged;   // merged into another object
  // The cluster each id's voxels were cut from (row_split.h): pieces of one row never merge.
  std::map<dsg::NodeId, std::size_t> source;
  std::unordered_map<GlobalIndex, SurfaceVoxel, places::GlobalIndexHash> surface;
};

namespace {

// Share of the smaller box's volume inside the other box.
double containment(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::AlignedBox3d i = a.intersection(b);
  if (i.isEmpty()) return 0.0;
  const double smaller = std::min(a.volume(), b.volume());
  return smaller > 0 ? i.volume() / smaller : 0.0;
}

// Distance from a point to a block's box [m].
double distanceToBlock(const places::GridGeometry& g, const BlockIndex& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo = b.vec().cast<double>() * g.blockSizeM();
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(g.blockSizeM());
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

// Distance between two axis-aligned boxes (0 when they touch or overlap) [m].
double boxGap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0).norm();
}

// Share of the footprint (x-y rectangle) of `a` inside the footprint of `b`; a footprint
// without area counts by its extent along the other axis.
double footprintShare(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::AlignedBox2d fa(a.min().head<2>(), a.max().head<2>());
  const Eigen::AlignedBox2d fb(b.min().head<2>(), b.max().head<2>());
  const Eigen::AlignedBox2d i = fa.intersection(fb);
  if (i.isEmpty()) return 0.0;
  const double area = fa.volume();
  return area > 0 ? i.volume() / area : 1.0;
}

Voxels unite(const Voxels& a, const Voxels& b) {
  Voxels out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::pair<std::uint64_t, std::uint64_t> generations(const places::VoxelMap& map, const BlockIndex& b) {
  const auto* s = map.semantics().findBlock(b);
  const auto* t = map.tsdf().findBlock(b);
  return {s ? s->generation : 0, t ? t->generation : 0};
}

}  // namespace

ObjectExtractor::ObjectExtractor(const ObjectsConfig& config) : config_(config) {
  validateObjectsConfig(config_, "objects");
}

const TrackedObject* ObjectExtractor::findObject(dsg::NodeId id) const {
  const auto it = objects_.find(id);
  return it == objects_.end() ? nullptr : &it->second;
}

void ObjectExtractor::checkGrid(const places::VoxelMap& map) {
  const places::GridGeometry& g = map.geometry();
  if (!has_grid_) {
    grid_ = g;
    has_grid_ = true;
    return;
  }
  if (g.voxel_size_m != grid_.voxel_size_m || g.voxels_per_side != grid_.voxels_per_side)
    throw InputError("objects: the voxel map's grid (voxel " + std::to_string(g.voxel_size_m) +
                     " m, " + std::to_string(g.voxels_per_side) +
                     " per block side) differs from the one this extractor was fed first");
}

bool ObjectExtractor::shouldMerge(const Eigen::AlignedBox3d& a, std::size_t a_voxels,
                                  std::uint16_t a_class, const Eigen::AlignedBox3d& b,
                                  std::size_t b_voxels, std::uint16_t b_class) const {
  if (containment(a, b) >= config_.merge_containment_ratio) return true;
  // A fragment: same class, close, and smaller than the object it lies beside.
  if (a_class != b_class) return false;
  const double small = static_cast<double>(std::min(a_voxels, b_voxels));
  const double large = static_cast<double>(std::max(a_voxels, b_voxels));
  const double gap = boxGap(a, b);
  // A small piece touching its object (within one voxel).
  const double touch_ratio = instanceWidthM(a_class) > 0 ? config_.fragment_touch_max_ratio_rows
                                                         : config_.fragment_touch_max_ratio;
  if (small <= touch_ratio * large && gap <= config_.fragment_touch_gap_m + 1e-6) return true;
  const double fragment_gap_m = fragmentGapM(a_class);
  if (fragment_gap_m <= 0.0 || small > config_.fragment_max_ratio * large || gap > fragment_gap_m)
    return false;
  const Eigen::AlignedBox3d& smaller = a_voxels <= b_voxels ? a : b;
  const Eigen::AlignedBox3d& larger = a_voxels <= b_voxels ? b : a;
  return footprintShare(smaller, larger) >= config_.fragment_min_footprint_overlap;
}

Eigen::Vector3d ObjectExtractor::wallExtensionOf(const places::VoxelMap& map, std::uint16_t class_id,
                                                 const mesh::OrientedBox& box) const {
  const std::string name(mesh::className(mesh::ClassId{class_id}));
  const auto& classes = config_.wall_completion_classes;
  if (std::find(classes.begin(), classes.end(), name) == classes.end()) return Eigen::Vector3d::Zero();
  const WallCompletion c{config_.wall_completion_max_m, config_.wall_completion_lateral_m,
                         config_.wall_completion_min_voxels};
  return wallExtension(box, map, c).value_or(Eigen::Vector3d::Zero());
}

double ObjectExtractor::floorExtensionOf(const places::VoxelMap& map, std::uint16_t class_id,
                                         const mesh::OrientedBox& box) const {
  const auto& classes = config_.floor_completion_classes;
  if (!classes.empty() &&
      std::find(classes.begin(), classes.end(), mesh::className(mesh::ClassId{class_id})) == classes.end())
    return 0.0;
  const auto& legs = config_.floor_completion_on_legs_classes;
  FloorCompletion c;
  c.max_extension_m = config_.floor_completion_max_m;
  c.floor_search_margin_m = config_.floor_completion_margin_m;
  c.max_open_fraction = config_.floor_completion_max_open_fraction;
  c.on_legs = std::find(legs.begin(), legs.end(), mesh::className(mesh::ClassId{class_id})) != legs.end();
  c.max_support_fraction = config_.floor_completion_max_support_fraction;
  return floorExtension(box, map, c).value_or(0.0);
}

double ObjectExtractor::instanceWidthM(std::uint16_t class_id) const {
  const auto it = config_.instance_width_per_class_m.find(
      std::string(mesh::className(mesh::ClassId{class_id})));
  return it == config_.instance_width_per_class_m.end() ? 0.0 : it->second;
}

std::size_t ObjectExtractor::minPoints(std::uint16_t class_id) const {
  const auto it = config_.min_points_per_class.find(std::string(mesh::className(mesh::ClassId{class_id})));
  if (it == config_.min_points_per_class.end()) return static_cast<std::size_t>(config_.min_points);
  return static_cast<std::size_t>(std::lround(it->second));
}

double ObjectExtractor::fragmentGapM(std::uint16_t class_id) const {
  const auto it =
      config_.fragment_gap_per_class_m.find(std::string(mesh::className(mesh::ClassId{class_id})));
  return it == config_.fragment_gap_per_class_m.end() ? config_.fragment_gap_m : it->second;
}

double ObjectExtractor::maxExtentM(std::uint16_t class_id) const {
  const auto it = config_.max_extent_per_class_m.find(
      std::string(mesh::className(mesh::ClassId{class_id})));
  return it == config_.max_extent_per_class_m.end() ? config_.max_extent_m : it->second;
}

std::vector<BlockIndex> ObjectExtractor::dirtyBlocks(const places::VoxelMap& map,
                                                     const Eigen::Vector3d* sensor_m) const {
  std::vector<BlockIndex> out;
  for (const BlockIndex& b : map.semantics().sortedBlockIndices()) {
    if (sensor_m && distanceToBlock(map.geometry(), b, *sensor_m) > config_.active_radius_m) continue;
    const auto it = seen_.find(b);
    if (!sensor_m || it == seen_.end() || it->second != generations(map, b)) out.push_back(b);
  }
  return out;
}

void ObjectExtractor::markSeen(const places::VoxelMap& map, const std::vector<BlockIndex>& blocks) {
  for (const BlockIndex& b : blocks) seen_[b] = generations(map, b);
}

ObjectUpdateStats ObjectExtractor::update(const places::VoxelMap& map, dsg::SceneGraph& graph,
                                          const Eigen::Vector3d& sensor_m, core::Timings* timings) {
  core::ScopedTimer timer(timings, "objects/update");
  checkGrid(map);
  const auto dirty = dirtyBlocks(map, &sensor_m);
  ObjectUpdateStats stats = recluster(map, graph, dirty, timings);
  searchOwedBoxes(graph, stats, timings);
  if (config_.attach_to_places) {
    core::ScopedTimer attach_timer(timings, "objects/attach");
    // Objects near the sensor or without a parent (attaching one changes no other's parent).
    std::vector<dsg::NodeId> due;
    for (const auto& [id, object] : objects_) {
      const dsg::Node* node = graph.findNode(id);
      if (!node) continue;
      const bool near = (object.summary.centroid() - sensor_m).norm() <= config_.active_radius_m;
      if (near || !node->parent()) due.push_back(id);
    }
    places::NearestPlaceBatch nearest(graph, due.size());  // attaching changes edges, not places
    for (const dsg::NodeId id : due)
      stats.attached += attachToNearestPlace(graph, nearest, id, config_.attach_max_distance_m) ? 1 : 0;
  }
  return stats;
}

ObjectUpdateStats ObjectExtractor::updateAll(const places::VoxelMap& map, dsg::SceneGraph& graph,
                                             core::Timings* timings) {
  core::ScopedTimer timer(timings, "objects/update");
  checkGrid(map);
  ObjectUpdateStats stats;
  const auto all = dirtyBlocks(map, nullptr);
  stats.dirty_blocks = all.size();
  // The batch extraction: an extractor without history clusters every voxel of the map (its
  // ids are scratch ids, replaced by matchOntoTracked).
  ObjectExtractor fresh(config_);
  fresh.checkGrid(map);
  dsg::SceneGraph scratch;
  Pending pending = matchOntoTracked(fresh.plan(map, scratch, all, stats, timings), map, graph);
  commit(map, graph, pending, stats, timings, true);
  markSeen(map, all);
  if (config_.attach_to_places) {
    core::ScopedTimer attach_timer(timings, "objects/attach");
    stats.attached = attachAll(graph);
  }
  return stats;
}

ObjectExtractor::Pending ObjectExtractor::matchOntoTracked(Pending batch, const places::VoxelMap& map,
                                                           const dsg::SceneGraph& graph) {
  // Shared voxels between each batch object and each tracked object of its class; the most
  // shared first (ties: smaller tracked id, then smaller batch id), one to one.
  struct Candidate {
    std::size_t shared;
    dsg::NodeId tracked, batch;
  };
  std::vector<Candidate> candidates;
  for (const auto& [bid, voxels] : batch.voxels) {
    std::map<dsg::NodeId, std::size_t> votes;
    for (const GlobalIndex& v : voxels) {
      const auto it = owner_.find(v);
      if (it != owner_.end() && objects_.at(it->second).summary.class_id == batch.classes.at(bid))
        ++votes[it->second];
    }
    for (const auto& [id, n] : votes) candidates.push_back({n, id, bid});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(b.shared, a.tracked, a.batch) < std::tie(a.shared, b.tracked, b.batch);
  });
  std::map<dsg::NodeId, dsg::NodeId> id_of;  // batch id -> node id
  std::set<dsg::NodeId> kept;
  for (const Candidate& c : candidates)
    if (!id_of.count(c.batch) && !kept.count(c.tracked)) {
      id_of[c.batch] = c.tracked;
      kept.insert(c.tracked);
    }
  // No shared voxel (a re-integrated surface moved by a voxel): the nearest tracked object of
  // the class within match_centroid_tolerance_m that kept no other (ties: smaller id).
  Pending out;
  for (const auto& [bid, voxels] : batch.voxels) {
    if (id_of.count(bid)) continue;
    const Eigen::Vector3d centre = voxelCubesAabb(voxels, map.geometry()).center();
    std::optional<dsg::NodeId> match;
    double best = 0.0;
    for (const auto& [id, o] : objects_) {
      const double d = (o.summary.centroid() - centre).norm();
      if (!kept.count(id) && o.summary.class_id == batch.classes.at(bid) &&
          d <= config_.match_centroid_tolerance_m && (!match || d < best))
        best = d, match = id;
    }
    if (match) {
      id_of[bid] = *match;
      kept.insert(*match);
    }
  }
  // The others are new nodes, numbered in the batch's order.
  for (const auto& [bid, voxels] : batch.voxels)
    if (!id_of.count(bid)) {
      id_of[bid] = newId(graph);
      out.created.insert(id_of[bid]);
    }
  for (const auto& [id, o] : objects_)
    if (!kept.count(id)) out.removed.insert(id);
  for (auto& [bid, voxels] : batch.voxels) {
    out.voxels[id_of.at(bid)] = std::move(voxels);
    out.classes[id_of.at(bid)] = batch.classes.at(bid);
  }
  out.surface = std::move(batch.surface);
  return out;
}

std::size_t ObjectExtractor::attachAll(dsg::SceneGraph& graph) const {
  std::size_t n = 0;
  places::NearestPlaceBatch nearest(graph, objects_.size());  // attaching changes edges only
  for (const auto& [id, object] : objects_)
    if (graph.hasNode(id)) n += attachToNearestPlace(graph, nearest, id, config_.attach_max_distance_m) ? 1 : 0;
  return n;
}

ObjectUpdateStats ObjectExtractor::recluster(const places::VoxelMap& map, dsg::SceneGraph& graph,
                                             const std::vector<BlockIndex>& dirty,
                                             core::Timings* timings) {
  ObjectUpdateStats stats;
  stats.dirty_blocks = dirty.size();
  if (dirty.empty()) return stats;
  Pending pending = plan(map, graph, dirty, stats, timings);
  commit(map, graph, pending, stats, timings, false);
  markSeen(map, dirty);
  return stats;
}

ObjectExtractor::Pending ObjectExtractor::plan(const places::VoxelMap& map, dsg::SceneGraph& graph,
                                               const std::vector<BlockIndex>& dirty,
                                               ObjectUpdateStats& stats, core::Timings* timings) {
  Pending pending;
  const places::GridGeometry& g = map.geometry();
  // Whether the pending object `id` was cut from the cluster `source` (a sibling piece).
  const auto same_source = [&](dsg::NodeId id, std::size_t source) {
    const auto it = pending.source.find(id);
    return it != pending.source.end() && it->second == source;
  };
  const SurfaceFilter filter(config_, map);

  // Region: dirty blocks, dilated, plus the blocks of the objects they touch.
  std::set<BlockIndex> near_change;
  const int k = static_cast<int>(std::ceil(config_.cluster_tolerance_m / g.blockSizeM()));
  for (const BlockIndex& b : dirty)
    for (int x = -k; x <= k; ++x)
      for (int y = -k; y <= k; ++y)
        for (int z = -k; z <= k; ++z) {
          const BlockIndex n = b + BlockIndex(x, y, z);
          if (map.semantics().findBlock(n)) near_change.insert(n);
        }
  std::set<dsg::NodeId> involved;
  for (const BlockIndex& b : near_change) {
    const auto it = block_objects_.find(b);
    if (it != block_objects_.end()) involved.insert(it->second.begin(), it->second.end());
  }
  std::set<BlockIndex> region = near_change;
  for (const dsg::NodeId id : involved)
    for (const GlobalIndex& v : objects_.at(id).voxels) region.insert(g.blockOf(v));
  stats.region_blocks = region.size();

  std::vector<std::vector<std::vector<GlobalIndex>>> clusters_by_class;
  std::vector<std::vector<std::size_t>> source_of_cluster;  // per group, per cluster
  std::vector<std::uint16_t> class_of_group;
  {
    core::ScopedTimer cluster_timer(timings, "objects/cluster");
    std::vector<SurfaceVoxel> surface;
    for (const BlockIndex& b : region) filter.collect(map, b, surface);
    std::map<std::uint16_t, Voxels> by_class;
    for (const SurfaceVoxel& s : surface) {
      const auto it = owner_.find(s.index);
      if (it != owner_.end() && !involved.count(it->second)) continue;  // another object's
      by_class[s.class_id].push_back(s.index);
      pending.surface.emplace(s.index, s);
      ++stats.surface_voxels;
    }
    std::size_t next_source = 0;
    for (const auto& [cls, voxels] : by_class) {
      const RowSplit split{instanceWidthM(cls), config_.split_min_instances,
                           minPoints(cls), config_.cluster_tolerance_m};
      std::vector<Voxels> clusters;
      std::vector<std::size_t> sources;
      for (Voxels& c : euclideanClusters(voxels, config_.cluster_tolerance_m, g.voxel_size_m)) {
        if (c.size() < minPoints(cls) ||
            voxelCubesAabb(c, g).sizes().maxCoeff() > maxExtentM(cls))
          continue;
        auto pieces = splitRow(c, g, split);
        stats.split += pieces.size() - 1;
        for (Voxels& piece : pieces) {
          clusters.push_back(std::move(piece));
          sources.push_back(next_source);
        }
        ++next_source;
      }
      stats.clusters += clusters.size();
      clusters_by_class.push_back(std::move(clusters));
      source_of_cluster.push_back(std::move(sources));
      class_of_group.push_back(cls);
    }
  }

  // Matching: most shared voxels first (ties: smaller id, then earlier cluster).
  struct Candidate {
    std::size_t shared;
    dsg::NodeId id;
    std::size_t group, cluster;
  };
  std::vector<Candidate> candidates;
  for (std::size_t gi = 0; gi < clusters_by_class.size(); ++gi)
    for (std::size_t ci = 0; ci < clusters_by_class[gi].size(); ++ci) {
      std::map<dsg::NodeId, std::size_t> votes;
      for (const GlobalIndex& v : clusters_by_class[gi][ci]) {
        const auto it = owner_.find(v);
        if (it != owner_.end() && objects_.at(it->second).summary.class_id == class_of_group[gi])
          ++votes[it->second];
      }
      for (const auto& [id, n] : votes) candidates.push_back({n, id, gi, ci});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(b.shared, a.id, a.group, a.cluster) < std::tie(a.shared, b.id, b.group, b.cluster);
  });
  std::set<std::pair<std::size_t, std::size_t>> assigned;
  for (const Candidate& c : candidates) {
    if (pending.voxels.count(c.id) || assigned.count({c.group, c.cluster})) continue;
    pending.voxels[c.id] = clusters_by_class[c.group][c.cluster];
    pending.classes[c.id] = class_of_group[c.group];
    pending.source[c.id] = source_of_cluster[c.group][c.cluster];
    assigned.insert({c.group, c.cluster});
  }

  // Unmatched clusters: nearest unmatched involved centroid, then containment, then new.
  for (std::size_t gi = 0; gi < clusters_by_class.size(); ++gi)
    for (std::size_t ci = 0; ci < clusters_by_class[gi].size(); ++ci) {
      if (assigned.count({gi, ci})) continue;
      const Voxels& cluster = clusters_by_class[gi][ci];
      const std::uint16_t cls = class_of_group[gi];
      const std::size_t source = source_of_cluster[gi][ci];
      const Eigen::AlignedBox3d box = voxelCubesAabb(cluster, g);
      std::optional<dsg::NodeId> match;
      double best = config_.match_centroid_tolerance_m;
      for (const dsg::NodeId id : involved) {
        const TrackedObject& o = objects_.at(id);
        const double d = (o.summary.centroid() - box.center()).norm();
        if (!pending.voxels.count(id) && o.summary.class_id == cls && d <= best) best = d, match = id;
      }
      if (match) {
        pending.voxels[*match] = cluster;
        pending.classes[*match] = cls;
        pending.source[*match] = source;
        continue;
      }
      for (const auto& [id, voxels] : pending.voxels)
        if ((config_.merge_across_classes || pending.classes.at(id) == cls) &&
            !same_source(id, source) &&
            containment(voxelCubesAabb(voxels, g), box) >= config_.merge_containment_ratio) {
          match = id;
          break;
        }
      if (!match)
        for (const auto& [id, o] : objects_)
          if (!involved.count(id) &&
              (config_.merge_across_classes || o.summary.class_id == cls) &&
              containment(o.summary.aabb, box) >= config_.merge_containment_ratio) {
            match = id;
            break;
          }
      if (match) {
        Voxels& target = pending.voxels[*match];
        if (target.empty()) {
          target = objects_.at(*match).voxels;
          pending.classes[*match] = objects_.at(*match).summary.class_id;
        }
        target = unite(target, cluster);
        continue;
      }
      const dsg::NodeId id = newId(graph);
      pending.voxels[id] = cluster;
      pending.classes[id] = cls;
      pending.source[id] = source;
      pending.created.insert(id);
    }
  for (const dsg::NodeId id : involved)
    if (!pending.voxels.count(id)) pending.removed.insert(id);

  // Merges: objects whose boxes contain each other join the smaller id, until none is left.
  for (bool changed = true; changed;) {
    changed = false;
    for (auto& [id, voxels] : pending.voxels) {
      const Eigen::AlignedBox3d box = voxelCubesAabb(voxels, g);
      const std::uint16_t cls = pending.classes.at(id);
      std::optional<dsg::NodeId> other;
      for (const auto& [oid, ovoxels] : pending.voxels) {
        if (oid == id || !(config_.merge_across_classes || pending.classes.at(oid) == cls)) continue;
        // Pieces of one row merge only when one's box holds the other's (a cut that
        // separated nothing: a slice's part inside its neighbour's box).
        const Eigen::AlignedBox3d obox = voxelCubesAabb(ovoxels, g);
        const bool siblings = pending.source.count(id) && same_source(oid, pending.source.at(id));
        if (siblings ? containment(obox, box) >= config_.split_remerge_containment_ratio
                     : shouldMerge(obox, ovoxels.size(), pending.classes.at(oid), box, voxels.size(), cls)) {
          other = oid;
          break;
        }
      }
      if (!other)
        for (const auto& [oid, o] : objects_)
          if (oid != id && !pending.voxels.count(oid) && !pending.removed.count(oid) &&
              !pending.merged.count(oid) &&
              (config_.merge_across_classes || o.summary.class_id == cls) &&
              shouldMerge(o.summary.aabb, o.voxels.size(), o.summary.class_id, box, voxels.size(),
                          cls)) {
            other = oid;
            break;
          }
      if (!other) continue;
      const dsg::NodeId keep = std::min(id, *other), drop = std::max(id, *other);
      const Voxels drop_voxels =
          pending.voxels.count(drop) ? pending.voxels.at(drop) : objects_.at(drop).voxels;
      Voxels& keep_voxels = pending.voxels[keep];
      if (keep_voxels.empty()) {
        keep_voxels = objects_.at(keep).voxels;
        pending.classes[keep] = objects_.at(keep).summary.class_id;
      }
      keep_voxels = unite(keep_voxels, drop_voxels);
      pending.voxels.erase(drop);
      pending.classes.erase(drop);
      if (pending.source.count(drop) && !pending.source.count(keep))
        pending.source[keep] = pending.source.at(drop);
      pending.source.erase(drop);
      if (pending.created.erase(drop) == 0) pending.merged.insert(drop);
      changed = true;
      break;
    }
  }
  dropSmallInsideOthers(g, pending);
  return pending;
}

void ObjectExtractor::dropSmallInsideOthers(const places::GridGeometry& g, Pending& pending) const {
  // The boxes of every object after this plan: pending ones and tracked ones it leaves alone.
  std::vector<std::pair<std::uint16_t, Eigen::AlignedBox3d>> boxes;
  for (const auto& [id, voxels] : pending.voxels) boxes.emplace_back(pending.classes.at(id), voxelCubesAabb(voxels, g));
  for (const auto& [id, o] : objects_)
    if (!pending.voxels.count(id) && !pending.removed.count(id) && !pending.merged.count(id))
      boxes.emplace_back(o.summary.class_id, o.summary.aabb);
  std::vector<dsg::NodeId> drop;
  for (const auto& [id, voxels] : pending.voxels) {
    if (voxels.size() >= static_cast<std::size_t>(config_.min_points)) continue;
    const std::uint16_t cls = pending.classes.at(id);
    std::size_t inside = 0;
    for (const GlobalIndex& v : voxels) {
      const Eigen::Vector3d c = g.centerOf(v);
      for (const auto& [other_cls, box] : boxes)
        if (other_cls != cls && box.contains(c)) {
          ++inside;
          break;
        }
    }
    if (static_cast<double>(inside) >= config_.small_inside_other_ratio * static_cast<double>(voxels.size()))
      drop.push_back(id);
  }
  for (const dsg::NodeId id : drop) {
    pending.voxels.erase(id);
    pending.classes.erase(id);
    pending.source.erase(id);
    if (pending.created.erase(id) == 0) pending.removed.insert(id);
  }
}

void ObjectExtractor::commit(const places::VoxelMap& map, dsg::SceneGraph& graph, Pending& pending,
                             ObjectUpdateStats& stats, core::Timings* timings, bool batch) {
  const places::GridGeometry& g = map.geometry();
  for (const dsg::NodeId id : pending.removed) {
    forget(id);
    graph.removeNode(id);
    ++stats.removed;
  }
  for (const dsg::NodeId id : pending.merged) {
    forget(id);
    graph.removeNode(id);
    ++stats.merged;
  }
  core::ScopedTimer boxes_timer(timings, "objects/boxes");
  for (auto& [id, voxels] : pending.voxels) {
    TrackedObject object;
    object.id = id;
    const auto old = objects_.find(id);
    const bool existed = old != objects_.end();
    // Member data: this recluster's candidates, the map for voxels that came with a merge.
    std::vector<SurfaceVoxel> members;
    members.reserve(voxels.size());
    for (const GlobalIndex& v : voxels) {
      const auto it = pending.surface.find(v);
      if (it != pending.surface.end()) {
        members.push_back(it->second);
      } else if (const auto* s = map.semantics().findVoxel(v)) {
        members.push_back({v, map.semanticModel().mapClass(*s), *s});
      }
    }
    ObjectSummary& s = object.summary;
    s.class_id = pending.classes.at(id);
    s.aabb = voxelCubesAabb(voxels, g);
    s.num_points = voxels.size();
    s.class_probabilities =
        meanClassProbabilities(members, map.semanticModel(), config_.min_listed_probability);
    const bool same_set = existed && old->second.voxels == voxels;
    const double n0 = existed ? static_cast<double>(old->second.voxels_at_obb_search) : 0.0;
    // A batch pass searches every box that was not searched on exactly these voxels.
    if (same_set && (!batch || old->second.obb_exact)) {
      s.obb = old->second.summary.obb;
      object.voxels_at_obb_search = old->second.voxels_at_obb_search;
      object.obb_exact = old->second.obb_exact;
    } else if (!batch && existed &&
               std::abs(static_cast<double>(voxels.size()) - n0) <= config_.obb_refit_fraction * n0) {
      s.obb = fitCubesAlong(voxels, g, old->second.summary.obb.rotation);
      object.voxels_at_obb_search = old->second.voxels_at_obb_search;
    } else if (batch || stats.obb_searches < static_cast<std::size_t>(config_.max_obb_searches_per_update)) {
      s.obb = orientedVoxelBox(voxels, g);
      object.voxels_at_obb_search = voxels.size();
      object.obb_exact = true;
      ++stats.obb_searches;
    } else {
      s.obb = uprightVoxelBox(voxels, g);
      object.voxels_at_obb_search = 0;  // search owed
    }
    s.wall_extension = wallExtensionOf(map, s.class_id, s.obb);
    s.floor_extension_m = floorExtensionOf(map, s.class_id, s.obb);
    object.voxels = std::move(voxels);
    if (existed) forget(id);
    ++(pending.created.count(id) ? stats.added : stats.updated);
    writeNode(graph, object);
    remember(std::move(object));
  }
}

void ObjectExtractor::searchOwedBoxes(dsg::SceneGraph& graph, ObjectUpdateStats& stats,
                                      core::Timings* timings) {
  core::ScopedTimer boxes_timer(timings, "objects/boxes");
  for (auto& [id, object] : objects_) {
    if (stats.obb_searches >= static_cast<std::size_t>(config_.max_obb_searches_per_update)) break;
    if (object.voxels_at_obb_search != 0) continue;
    object.summary.obb = orientedVoxelBox(object.voxels, grid_);
    object.voxels_at_obb_search = object.voxels.size();
    object.obb_exact = true;
    ++stats.obb_searches;
    writeNode(graph, object);
  }
}

void ObjectExtractor::forget(dsg::NodeId id) {
  const auto it = objects_.find(id);
  if (it == objects_.end()) return;
  for (const GlobalIndex& v : it->second.voxels) {
    const auto o = owner_.find(v);
    if (o != owner_.end() && o->second == id) owner_.erase(o);
    const auto b = block_objects_.find(grid_.blockOf(v));
    if (b != block_objects_.end()) {
      b->second.erase(id);
      if (b->second.empty()) block_objects_.erase(b);
    }
  }
  objects_.erase(it);
}

void ObjectExtractor::remember(TrackedObject object) {
  const dsg::NodeId id = object.id;
  for (const GlobalIndex& v : object.voxels) {
    owner_[v] = id;
    block_objects_[grid_.blockOf(v)].insert(id);
  }
  objects_[id] = std::move(object);
}

void ObjectExtractor::writeNode(dsg::SceneGraph& graph, const TrackedObject& object) const {
  dsg::ObjectNodeAttributes attrs = makeObjectAttributes(object.summary);
  if (dsg::Node* node = graph.findNode(object.id)) {
    if (auto* existing = node->as<dsg::ObjectNodeAttributes>()) {
      // Keep what other modules wrote (planner utility, ...), replace dsgx's object keys.
      nlohmann::json metadata = existing->metadata;
      for (const auto& [key, value] : attrs.metadata.items()) metadata[key] = value;
      attrs.metadata = std::move(metadata);
      attrs.last_update_time_ns = existing->last_update_time_ns;
      *existing = std::move(attrs);
      return;
    }
    graph.removeNode(object.id);
  }
  graph.addNode(dsg::layout::kObjectLayer, object.id, std::move(attrs));
}

dsg::NodeId ObjectExtractor::newId(const dsg::SceneGraph& graph) {
  for (;;) {
    const dsg::NodeId id = dsg::NodeSymbol(dsg::layout::kObjectPrefix, next_index_++);
    if (!graph.hasNode(id) && !objects_.count(id)) return id;
  }
}

}  // namespace dsgx::objects
