// Places layer: size and connectivity of the places graph, places outside the scene, and
// paths through the graph between seeded point pairs of the navigable footprint.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <random>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/metrics.h"
#include "eval_support.h"

namespace dsgx::eval {
namespace {

struct PlaceGraph {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radius;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacent;  // (index, length m)
  std::size_t edges = 0;
};

PlaceGraph placeGraph(const dsg::SceneGraph& graph) {
  PlaceGraph g;
  const auto ids = detail::realPlaces(graph);
  std::map<dsg::NodeId, std::size_t> index;
  for (const dsg::NodeId id : ids) {
    const auto* p = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    index[id] = g.centre.size();
    g.centre.push_back(p->position);
    g.radius.push_back(p->distance);
  }
  g.adjacent.resize(ids.size());
  for (const auto& e : graph.intraLayerEdges(dsg::layout::kPlaceLayer)) {
    const auto a = index.find(e.lo), b = index.find(e.hi);
    if (a == index.end() || b == index.end()) continue;
    const double len = (g.centre[a->second] - g.centre[b->second]).norm();
    g.adjacent[a->second].emplace_back(b->second, len);
    g.adjacent[b->second].emplace_back(a->second, len);
    ++g.edges;
  }
  return g;
}

// Component sizes, via breadth-first search in index order.
std::vector<std::size_t> componentSizes(const PlaceGraph& g) {
  std::vector<int> comp(g.centre.size(), -1);
  std::vector<std::size_t> sizes;
  for (std::size_t s = 0; s < comp.size(); ++s) {
    if (comp[s] >= 0) continue;
    const int c = static_cast<int>(sizes.size());
    sizes.push_back(0);
    std::vector<std::size_t> stack{s};
    comp[s] = c;
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      ++sizes.back();
      for (const auto& [v, len] : g.adjacent[u])
        if (comp[v] < 0) {
          comp[v] = c;
          stack.push_back(v);
        }
    }
  }
  return sizes;
}

// A uniform double in [0, 1) from one 64-bit draw (the same on every platform).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

namespace {

Eigen::Vector2d cellCentre(const mesh::NavigableFootprint& fp, std::size_t c) {
  const auto w = static_cast<std::size_t>(fp.width);
  return fp.origin + Eigen::Vector2d(static_cast<double>(c % w) + 0.5,
                                     static_cast<double>(c / w) + 0.5) * fp.resolution_m;
}

std::vector<Eigen::Vector2d> sampleCells(const mesh::NavigableFootprint& fp,
                                         const std::vector<std::size_t>& cells, std::size_t n,
                                         std::uint64_t seed);

}  // namespace

std::vector<Eigen::Vector2d> samplePathPoints(const mesh::NavigableFootprint& fp, std::size_t n,
                                              std::uint64_t seed) {
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < fp.cells.size(); ++i)
    if (fp.cells[i]) cells.push_back(i);
  return sampleCells(fp, cells, n, seed);
}

std::vector<Eigen::Vector2d> samplePathPoints(const mesh::GroundTruth& gt, std::size_t n,
                                              std::uint64_t seed) {
  const mesh::NavigableFootprint& fp = gt.footprint;
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < fp.cells.size(); ++i) {
    if (!fp.cells[i]) continue;
    const Eigen::Vector2d c = cellCentre(fp, i);
    for (const mesh::GtRoom& r : gt.rooms)
      if (r.counted && mesh::pointInPolygon(r.polygon, c)) {
        cells.push_back(i);
        break;
      }
  }
  if (cells.empty()) return samplePathPoints(fp, n, seed);
  return sampleCells(fp, cells, n, seed);
}

namespace {

std::vector<Eigen::Vector2d> sampleCells(const mesh::NavigableFootprint& fp,
                                         const std::vector<std::size_t>& cells, std::size_t n,
                                         std::uint64_t seed) {
  std::vector<Eigen::Vector2d> pts;
  if (cells.empty()) return pts;
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c = cells[rng() % cells.size()];
    const double x = static_cast<double>(c % static_cast<std::size_t>(fp.width)) + unit(rng);
    const double y = static_cast<double>(c / static_cast<std::size_t>(fp.width)) + unit(rng);
    pts.push_back(fp.origin + Eigen::Vector2d(x, y) * fp.resolution_m);
  }
  return pts;
}

// Places whose sphere contains p seen from above (horizontal distance <= radius), with the
// horizontal distance.
std::vector<std::pair<std::size_t, double>> containing(const PlaceGraph& g, const Eigen::Vector2d& p) {
  std::vector<std::pair<std::size_t, double>> out;
  for (std::size_t i = 0; i < g.centre.size(); ++i) {
    const double d = (g.centre[i].head<2>() - p).norm();
    if (d <= g.radius[i]) out.emplace_back(i, d);
  }
  return out;
}

// Shortest a -> place -> ... -> place -> b length (Dijkstra from every place containing a), or
// nullopt when no place containing b is reachable.
std::optional<double> shortestPath(const PlaceGraph& g,
                                   const std::vector<std::pair<std::size_t, double>>& from,
                                   const std::vector<std::pair<std::size_t, double>>& to) {
  if (from.empty() || to.empty()) return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> leg(g.centre.size(), kInf);
  for (const auto& [i, d] : to) leg[i] = d;
  std::vector<double> dist(g.centre.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (const auto& [i, d] : from)
    if (d < dist[i]) queue.emplace(dist[i] = d, i);
  double best = kInf;
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > dist[u]) continue;
    if (du >= best) break;
    best = std::min(best, du + leg[u]);
    for (const auto& [v, len] : g.adjacent[u])
      if (du + len < dist[v]) queue.emplace(dist[v] = du + len, v);
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

}  // namespace

PlaceMetrics evaluatePlaces(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                            const EvalConfig& cfg) {
  config::validateConfig(cfg, "eval");
  PlaceMetrics m;
  const PlaceGraph g = placeGraph(graph);
  m.count = g.centre.size();
  m.edges = g.edges;
  m.avg_degree = m.count ? 2.0 * static_cast<double>(m.edges) / static_cast<double>(m.count) : 0.0;
  std::vector<std::size_t> sizes = componentSizes(g);
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  m.components = sizes.size();
  if (!sizes.empty()) {
    m.disconnected_fraction = detail::ratio(m.count - sizes.front(), m.count);
    m.clusters_gt5 = static_cast<std::size_t>(
        std::count_if(sizes.begin() + 1, sizes.end(), [](std::size_t s) { return s > 5; }));
  }
  std::size_t outside = 0;
  for (const auto& c : g.centre)
    outside += detail::countedRoomAt(gt, c, cfg.room_z_tolerance_m) < 0 &&
               !gt.footprint.navigable(c.head<2>());
  m.outside_fraction = detail::ratio(outside, m.count);

  const auto pts = samplePathPoints(gt, 2 * static_cast<std::size_t>(cfg.path_pairs), cfg.seed);
  m.path_pairs = pts.size() / 2;
  std::size_t found = 0;
  double total_m = 0.0;
  for (std::size_t k = 0; k < m.path_pairs; ++k) {
    const auto len = shortestPath(g, containing(g, pts[2 * k]), containing(g, pts[2 * k + 1]));
    if (!len) continue;
    ++found;
    total_m += *len;
  }
  m.paths_found = detail::ratio(found, m.path_pairs);
  m.mean_shortest_path_m = found ? total_m / static_cast<double>(found) : 0.0;
  return m;
}

}  // namespace dsgx::eval
