// Writes one region's clusters into the scene graph: id matching, removals with re-parenting,
// attributes, edges and the active flags.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "dsgx/dsg/dsgx_layout.h"
#include "place_region.h"

namespace dsgx::places::place_detail {

namespace {

using dsg::NodeId;

// Cluster -> old place id, nearest pairs within compression_distance_m first.
std::map<std::size_t, NodeId> matchClusters(const PlaceIndex& index, const RegionPlan& plan,
                                            const std::vector<Candidate>& candidates,
                                            const std::vector<Cluster>& clusters,
                                            const std::vector<std::size_t>& kept, double radius_m) {
  const GridGeometry& geo = *index.geometry;
  const int r = static_cast<int>(std::ceil(radius_m / geo.blockSizeM()));
  std::vector<std::tuple<double, std::size_t, NodeId>> pairs;
  for (const std::size_t c : kept) {
    const Candidate& node = candidates[clusters[c].node];
    const BlockIndex cell = geo.blockOf(node.index);
    for (int dz = -r; dz <= r; ++dz)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const auto it = index.place_cells.find(BlockIndex(cell.x + dx, cell.y + dy, cell.z + dz));
          if (it == index.place_cells.end()) continue;
          for (const NodeId p : it->second) {
            if (!plan.old_set.count(p)) continue;
            const double d = (index.places.at(p).position_m - node.position_m).norm();
            if (d <= radius_m) pairs.emplace_back(d, c, p);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
  std::map<std::size_t, NodeId> match;
  std::set<NodeId> taken;
  for (const auto& [d, c, p] : pairs) {
    if (match.count(c) || taken.count(p)) continue;
    match.emplace(c, p);
    taken.insert(p);
  }
  return match;
}

void eraseRecord(PlaceIndex& index, NodeId id) {
  const auto it = index.places.find(id);
  if (it == index.places.end()) return;
  for (const GlobalIndex& g : it->second.voxels)
    if (index.labels.get(g) == id) index.labels.at(g) = 0;
  const auto cell = index.place_cells.find(it->second.cell);
  if (cell != index.place_cells.end()) {
    cell->second.erase(id);
    if (cell->second.empty()) index.place_cells.erase(cell);
  }
  index.places.erase(it);
}

std::optional<NodeId> nearestRecord(const PlaceIndex& index, const Eigen::Vector3d& p) {
  std::optional<NodeId> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, rec] : index.places) {
    const double d = (rec.position_m - p).squaredNorm();
    if (d < best_d) best_d = d, best = id;
  }
  return best;
}

void removePlaceEdges(dsg::SceneGraph& graph, NodeId id) {
  for (const NodeId n : graph.neighbours(id))
    if (dsg::layout::isPlace(n)) graph.removeEdge(id, n);
}

// Creates or updates the place node; other attribute fields (metadata, ...) are kept.
void writeNode(dsg::SceneGraph& graph, NodeId id, const Candidate& at, std::uint64_t stamp_ns) {
  dsg::Node* node = graph.findNode(id);
  dsg::PlaceNodeAttributes* attrs = node ? node->as<dsg::PlaceNodeAttributes>() : nullptr;
  if (!attrs) {
    if (node) graph.removeNode(id);  // not a place node any more: replace it
    attrs = graph.addNode(dsg::layout::kPlaceLayer, id, dsg::PlaceNodeAttributes{})
                .as<dsg::PlaceNodeAttributes>();
  }
  attrs->position = at.position_m;
  attrs->distance = at.distance_m;
  attrs->num_basis_points = static_cast<std::uint32_t>(at.num_basis_points);
  attrs->last_update_time_ns = stamp_ns;
  attrs->is_active = true;
}

// A child of a removed place and where it goes.
struct Orphan {
  NodeId child;
  std::optional<NodeId> absorber;
  Eigen::Vector3d old_position_m;
};

}  // namespace

void applyRegion(PlaceIndex& index, const RegionPlan& plan, const std::vector<Candidate>& candidates,
                 const std::vector<Cluster>& clusters, const RegionEdges& edges,
                 dsg::SceneGraph& graph, const PlacesConfig& config, std::uint64_t stamp_ns,
                 PlaceUpdateStats& stats) {
  const GridGeometry& geo = *index.geometry;
  std::vector<std::size_t> kept;
  for (std::size_t c = 0; c < clusters.size(); ++c)
    if (!edges.dropped[c]) kept.push_back(c);
  const std::map<std::size_t, NodeId> match =
      matchClusters(index, plan, candidates, clusters, kept, config.compression_distance_m);

  // Ids: matched clusters keep the old place's id, the others get fresh ones in seed order.
  std::vector<NodeId> id_of(clusters.size(), 0);
  std::unordered_map<GlobalIndex, NodeId, GlobalIndexHash> new_label;
  std::set<NodeId> matched;
  for (const std::size_t c : kept) {
    const auto m = match.find(c);
    id_of[c] = m != match.end()
                   ? m->second
                   : NodeId(dsg::NodeSymbol(dsg::layout::kPlacePrefix, index.next_index++));
    if (m != match.end()) matched.insert(m->second);
    for (const std::size_t i : clusters[c].members) new_label.emplace(candidates[i].index, id_of[c]);
  }

  // Old places without a cluster: remember their children, then remove them.
  std::vector<Orphan> orphans;
  for (const NodeId p : plan.old_places) {
    if (matched.count(p)) continue;
    const Eigen::Vector3d old_pos = index.places.at(p).position_m;
    std::optional<NodeId> absorber;
    if (const auto it = new_label.find(geo.globalIndexOf(old_pos)); it != new_label.end())
      absorber = it->second;
    if (graph.hasNode(p))
      for (const NodeId ch : graph.children(p))
        if (!dsg::layout::isPlace(ch) && !dsg::layout::isRoom(ch))
          orphans.push_back({ch, absorber, old_pos});
    graph.removeNode(p);
    eraseRecord(index, p);
    ++stats.removed;
    if (absorber) ++stats.merged;
  }

  // Matched places: drop their old voxels and place edges (rebuilt below).
  for (const NodeId p : matched) {
    if (graph.hasNode(p)) removePlaceEdges(graph, p);
  }

  std::set<NodeId> now_active;
  for (const std::size_t c : kept) {
    const NodeId id = id_of[c];
    const Candidate& node = candidates[clusters[c].node];
    if (matched.count(id)) {
      ++stats.kept;
      if ((index.places.at(id).position_m - node.position_m).norm() > 1e-9) ++stats.moved;
      eraseRecord(index, id);
    } else {
      ++stats.added;
    }
    writeNode(graph, id, node, stamp_ns);
    PlaceRecord rec;
    rec.position_m = node.position_m;
    rec.cell = geo.blockOf(node.index);
    for (const std::size_t i : clusters[c].members) rec.voxels.push_back(candidates[i].index);
    std::sort(rec.voxels.begin(), rec.voxels.end());
    for (const GlobalIndex& g : rec.voxels) index.labels.at(g) = id;
    index.place_cells[rec.cell].insert(id);
    index.places[id] = std::move(rec);
    now_active.insert(id);
  }

  for (const PendingEdge& e : edges.edges) {
    const NodeId a = id_of[e.cluster];
    const NodeId b = e.other_cluster ? id_of[*e.other_cluster] : e.other_place;
    if (!graph.hasNode(b) || a == b) continue;
    dsg::EdgeAttributes attrs;
    attrs.weighted = true;
    attrs.weight = e.weight_m;
    if (graph.addEdge(a, b, attrs)) ++(e.along_gvd ? stats.gvd_edges : stats.line_edges);
  }

  for (const Orphan& o : orphans) {
    const std::optional<NodeId> target = o.absorber ? o.absorber : nearestRecord(index, o.old_position_m);
    if (!target || !graph.hasNode(o.child)) continue;
    graph.addEdge(*target, o.child, {}, dsg::ParentPolicy::kReplace);
    ++stats.reparented;
  }

  for (const BlockIndex& cell : plan.window) {
    const auto it = index.place_cells.find(cell);
    if (it == index.place_cells.end()) continue;
    for (const NodeId p : it->second) {
      if (!now_active.insert(p).second) continue;
      if (dsg::Node* node = graph.findNode(p))
        if (auto* attrs = node->as<dsg::PlaceNodeAttributes>()) attrs->is_active = true;
    }
  }
  for (const NodeId p : index.active) {
    if (now_active.count(p)) continue;
    if (dsg::Node* node = graph.findNode(p))
      if (auto* attrs = node->as<dsg::PlaceNodeAttributes>()) attrs->is_active = false;
  }
  index.active = std::move(now_active);
}

}  // namespace dsgx::places::place_detail
