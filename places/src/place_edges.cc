// Edges of the region's clusters (along the GVD and straight lines) and the component filter.
#include <algorithm>
#include <cmath>
#include <deque>
#include <tuple>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_queries.h"
#include "place_region.h"
#include "place_support.h"

namespace dsgx::places::place_detail {

namespace {

using dsg::NodeId;
// GVD adjacency of the region's clusters, as sets for membership tests.
struct Adjacency {
  std::set<std::pair<std::size_t, std::size_t>> clusters;  // (smaller, larger)
  std::set<std::pair<std::size_t, NodeId>> outside;        // (cluster, place outside the region)
  explicit Adjacency(const Clustering& c)
      : clusters(c.adjacent.begin(), c.adjacent.end()), outside(c.touching.begin(), c.touching.end()) {}
};

class EdgeBuilder {
 public:
  EdgeBuilder(const PlaceIndex& index, const RegionPlan& plan, const std::vector<Candidate>& candidates,
              const std::vector<Cluster>& clusters, const Layer<EsdfVoxel>& esdf,
              const PlacesConfig& config)
      : index_(index), plan_(plan), candidates_(candidates), clusters_(clusters), esdf_(esdf),
        config_(config) {}

  Eigen::Vector3d position(std::size_t c) const { return candidates_[clusters_[c].node].position_m; }

  void addGvdEdges(const Adjacency& adj, std::vector<PendingEdge>& out) const {
    for (const auto& [a, b] : adj.clusters)
      if (const auto w = segmentClearance(esdf_, position(a), position(b)))
        out.push_back({a, b, 0, *w, true});
    for (const auto& [c, p] : adj.outside)
      if (const auto w = segmentClearance(esdf_, position(c), index_.places.at(p).position_m))
        out.push_back({c, std::nullopt, p, *w, true});
  }

  // Straight-line edges to clusters and outside places within max_edge_length_m.
  void addLineEdges(const Adjacency& adj, std::vector<PendingEdge>& out) const {
    if (config_.max_edge_length_m <= 0.0) return;
    const GridGeometry& geo = esdf_.geometry();
    std::unordered_map<BlockIndex, std::vector<std::size_t>, BlockIndexHash> by_cell;
    for (std::size_t c = 0; c < clusters_.size(); ++c)
      by_cell[geo.blockOf(candidates_[clusters_[c].node].index)].push_back(c);
    const int r = static_cast<int>(std::ceil(config_.max_edge_length_m / geo.blockSizeM()));
    const double max2 = config_.max_edge_length_m * config_.max_edge_length_m;
    const auto limit = static_cast<std::size_t>(config_.max_line_edges_per_place);
    if (limit == 0) return;
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      const Eigen::Vector3d pc = position(c);
      // (length, other cluster or place) in increasing length: the shortest free ones win.
      std::vector<std::tuple<double, bool, std::uint64_t>> near;
      const BlockIndex cell = geo.blockOf(candidates_[clusters_[c].node].index);
      for (int dz = -r; dz <= r; ++dz)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const BlockIndex b(cell.x + dx, cell.y + dy, cell.z + dz);
            if (const auto it = by_cell.find(b); it != by_cell.end())
              for (const std::size_t d : it->second) {
                const double d2 = (position(d) - pc).squaredNorm();
                if (d <= c || d2 > max2 || adj.clusters.count({c, d})) continue;
                near.emplace_back(d2, false, d);
              }
            if (const auto it = index_.place_cells.find(b); it != index_.place_cells.end())
              for (const NodeId p : it->second) {
                if (plan_.old_set.count(p) || adj.outside.count({c, p})) continue;
                const double d2 = (index_.places.at(p).position_m - pc).squaredNorm();
                if (d2 <= max2) near.emplace_back(d2, true, p);
              }
          }
      std::sort(near.begin(), near.end());
      std::size_t added = 0;
      for (const auto& [d2, outside, other] : near) {
        if (added >= limit) break;
        const Eigen::Vector3d q =
            outside ? index_.places.at(other).position_m : position(static_cast<std::size_t>(other));
        const auto w = lineClearance(pc, q);
        if (!w) continue;
        ++added;
        if (outside)
          out.push_back({c, std::nullopt, other, *w, false});
        else
          out.push_back({c, static_cast<std::size_t>(other), 0, *w, false});
      }
    }
  }

 private:
  std::optional<double> lineClearance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const auto w = segmentClearance(esdf_, a, b);
    if (!w || *w < config_.edge_clearance_m) return std::nullopt;
    return w;
  }

  const PlaceIndex& index_;
  const RegionPlan& plan_;
  const std::vector<Candidate>& candidates_;
  const std::vector<Cluster>& clusters_;
  const Layer<EsdfVoxel>& esdf_;
  const PlacesConfig& config_;
};

// Marks clusters whose component (through the new edges and the graph's edges between places
// outside the region) has fewer than min_size places. Each search stops once it has seen
// min_size places, so the cost is bounded by the region, not by the graph.
std::vector<bool> smallComponents(const std::vector<PendingEdge>& edges, std::size_t num_clusters,
                                  const RegionPlan& plan, const dsg::SceneGraph& graph,
                                  std::size_t min_size) {
  // A node is a cluster (index) or an outside place (id), told apart by `outside`.
  struct Ref {
    bool outside;
    std::uint64_t value;
    auto operator<=>(const Ref&) const = default;
  };
  std::vector<std::vector<Ref>> cluster_adj(num_clusters);
  std::map<NodeId, std::vector<Ref>> place_adj;
  for (const PendingEdge& e : edges) {
    if (e.other_cluster) {
      cluster_adj[e.cluster].push_back({false, *e.other_cluster});
      cluster_adj[*e.other_cluster].push_back({false, e.cluster});
    } else {
      cluster_adj[e.cluster].push_back({true, e.other_place});
      place_adj[e.other_place].push_back({false, e.cluster});
    }
  }
  auto neighbours = [&](const Ref& r) {
    if (!r.outside) return cluster_adj[r.value];
    std::vector<Ref> out = place_adj[r.value];
    for (const NodeId n : graph.neighbours(r.value))
      if (dsg::layout::isPlace(n) && !plan.old_set.count(n)) out.push_back({true, n});
    return out;
  };
  std::vector<int> verdict(num_clusters, -1);  // -1 unknown, 0 large, 1 small
  for (std::size_t c = 0; c < num_clusters; ++c) {
    if (verdict[c] != -1) continue;
    std::set<Ref> seen{{false, c}};
    std::deque<Ref> queue{{false, c}};
    bool large = seen.size() >= min_size;
    while (!queue.empty() && !large) {
      const Ref r = queue.front();
      queue.pop_front();
      for (const Ref& n : neighbours(r)) {
        if (!seen.insert(n).second) continue;
        if (seen.size() >= min_size) {
          large = true;
          break;
        }
        queue.push_back(n);
      }
    }
    for (const Ref& r : seen)
      if (!r.outside) verdict[r.value] = large ? 0 : 1;
  }
  std::vector<bool> small(num_clusters);
  for (std::size_t c = 0; c < num_clusters; ++c) small[c] = verdict[c] == 1;
  return small;
}

}  // namespace

RegionEdges regionEdges(const PlaceIndex& index, const RegionPlan& plan,
                        const std::vector<Candidate>& candidates, const Clustering& clustering,
                        const Layer<EsdfVoxel>& esdf, const dsg::SceneGraph& graph,
                        const PlacesConfig& config) {
  const std::vector<Cluster>& clusters = clustering.clusters;
  const Adjacency adj(clustering);
  const EdgeBuilder builder(index, plan, candidates, clusters, esdf, config);
  RegionEdges out;
  // Clusters with no observed ground (or footprint) under them (place_support.h) go first.
  const int drop_voxels = supportDropVoxels(config.max_support_drop_m, esdf.geometry().voxel_size_m);
  std::vector<bool> unsupported(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
    unsupported[c] =
        !clusterHasSupport(esdf, index.footprint, candidates, clusters[c], drop_voxels);
  builder.addGvdEdges(adj, out.edges);
  builder.addLineEdges(adj, out.edges);
  std::erase_if(out.edges, [&](const PendingEdge& e) {
    return unsupported[e.cluster] || (e.other_cluster && unsupported[*e.other_cluster]);
  });
  out.dropped = smallComponents(out.edges, clusters.size(), plan, graph,
                                static_cast<std::size_t>(config.min_component_size));
  for (std::size_t c = 0; c < clusters.size(); ++c) out.dropped[c] = out.dropped[c] || unsupported[c];
  out.filtered = static_cast<std::size_t>(std::count(out.dropped.begin(), out.dropped.end(), true));
  std::erase_if(out.edges, [&](const PendingEdge& e) {
    return out.dropped[e.cluster] || (e.other_cluster && out.dropped[*e.other_cluster]);
  });
  return out;
}

}  // namespace dsgx::places::place_detail
