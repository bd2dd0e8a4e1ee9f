#include "dsgx/planner/place_paths.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using QueueEntry = std::pair<double, int>;  // (key, slot); ties broken by slot: deterministic
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

double bearing(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0;
}

}  // namespace

PlaceGraphPaths::PlaceGraphPaths(PlaceGraphConfig config, core::Timings* timings)
    : config_(config), timings_(timings) {
  config::validateConfig(config_, "place_graph");
}

std::size_t PlaceGraphPaths::update(const dsg::SceneGraph& graph) {
  core::ScopedTimer timer(timings_, "planner/place_paths");
  // Places: keep slots stable, mark the vanished ones dead.
  for (Slot& s : slots_) s.alive = false;
  live_lo_ = std::numeric_limits<dsg::NodeId>::max();
  live_hi_ = std::numeric_limits<dsg::NodeId>::min();
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto* attrs = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (!attrs) continue;
    live_lo_ = std::min(live_lo_, id);
    live_hi_ = std::max(live_hi_, id);
    auto [it, inserted] = slot_of_.try_emplace(id, static_cast<int>(slots_.size()));
    if (inserted) slots_.emplace_back();
    Slot& s = slots_[static_cast<std::size_t>(it->second)];
    s.place = {id, attrs->position.head<2>(), attrs->position.z(), attrs->distance};
    s.alive = true;
  }
  // Traversable edges, sorted by slot pair (each pair once: slots are one per place). The
  // graph's edges are walked with their attributes (no copy of the layer's key set, no
  // look-up per edge): an edge both of whose ends hold a live slot joins two places of the
  // place layer, so these are the layer's intra-layer edges between places.
  // Only the edges whose lower id lies between the smallest and the largest live slot's id
  // can join two of them (the map is sorted by lower id, then higher); consecutive edges share
  // their lower id, looked up once.
  std::vector<std::pair<std::pair<int, int>, double>> edges;
  edges.reserve(edge_length_.size() + 64);
  const auto& all_edges = graph.edges();
  auto first = all_edges.end(), last = all_edges.end();
  if (live_lo_ <= live_hi_) {
    first = all_edges.lower_bound(dsg::EdgeKey(live_lo_, live_lo_));
    last = live_hi_ == std::numeric_limits<dsg::NodeId>::max()
               ? all_edges.end()
               : all_edges.lower_bound(dsg::EdgeKey(live_hi_ + 1, live_hi_ + 1));
  }
  std::optional<dsg::NodeId> lo_id;
  std::optional<int> a;
  for (auto it = first; it != last; ++it) {
    const auto& [key, e] = *it;
    if (lo_id != key.lo) {
      lo_id = key.lo;
      a = slotOf(key.lo);
    }
    if (!a) continue;
    const auto b = slotOf(key.hi);
    if (!b) continue;
    const Slot& sa = slots_[static_cast<std::size_t>(*a)];
    const Slot& sb = slots_[static_cast<std::size_t>(*b)];
    const double clearance = e.attributes.weighted ? e.attributes.weight
                                                   : std::min(sa.place.radius_m, sb.place.radius_m);
    if (clearance < config_.robot_radius_m) continue;
    edges.push_back({{std::min(*a, *b), std::max(*a, *b)}, (sa.place.xy - sb.place.xy).norm()});
  }
  std::sort(edges.begin(), edges.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  // Diff against the previous edge set and drop the trees the changes affect.
  std::vector<std::tuple<int, int, double, double>> changes;  // (a, b, old, new)
  auto ia = edge_length_.begin();
  auto ib = edges.begin();
  while (ia != edge_length_.end() || ib != edges.end()) {
    if (ib == edges.end() || (ia != edge_length_.end() && ia->first < ib->first)) {
      changes.emplace_back(ia->first.first, ia->first.second, ia->second, kInf);
      ++ia;
    } else if (ia == edge_length_.end() || ib->first < ia->first) {
      changes.emplace_back(ib->first.first, ib->first.second, kInf, ib->second);
      ++ib;
    } else {
      if (ia->second != ib->second)
        changes.emplace_back(ia->first.first, ia->first.second, ia->second, ib->second);
      ++ia;
      ++ib;
    }
  }
  std::size_t dropped = 0;
  for (auto it = trees_.begin(); it != trees_.end();) {
    bool affected = !slots_[static_cast<std::size_t>(it->first)].alive;
    const Tree& t = it->second;
    for (const auto& [a, b, old_len, new_len] : changes) {
      if (affected) break;
      const double da = treeDist(t, a), db = treeDist(t, b);
      if (new_len < old_len) {
        affected = da + new_len < db || db + new_len < da;
      } else {
        auto parentOf = [&](int s) {
          return static_cast<std::size_t>(s) < t.parent.size() ? t.parent[static_cast<std::size_t>(s)] : -1;
        };
        affected = parentOf(b) == a || parentOf(a) == b;
      }
    }
    if (affected) {
      it = trees_.erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  edge_length_ = std::move(edges);
  adjacency_.resize(slots_.size());
  for (auto& a : adjacency_) a.clear();  // capacities kept
  for (const auto& [k, len] : edge_length_) {
    adjacency_[static_cast<std::size_t>(k.first)].emplace_back(k.second, len);
    adjacency_[static_cast<std::size_t>(k.second)].emplace_back(k.first, len);
  }
  stats_.places = static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.alive; }));
  stats_.edges = edge_length_.size();
  stats_.trees_invalidated += dropped;
  rebuildGrid();
  return dropped;
}

std::optional<int> PlaceGraphPaths::slotOf(dsg::NodeId id) const {
  auto it = slot_of_.find(id);
  if (it == slot_of_.end() || !slots_[static_cast<std::size_t>(it->second)].alive) return std::nullopt;
  return it->second;
}

const PathPlace* PlaceGraphPaths::findPlace(dsg::NodeId id) const {
  const auto s = slotOf(id);
  return s ? &slots_[static_cast<std::size_t>(*s)].place : nullptr;
}

double PlaceGraphPaths::treeDist(const Tree& t, int slot) const {
  return static_cast<std::size_t>(slot) < t.dist.size() ? t.dist[static_cast<std::size_t>(slot)] : kInf;
}

namespace {

std::int64_t cellKey(int ix, int iy) {
  return (static_cast<std::int64_t>(ix) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(iy));
}

int cellIndex(double v) { return static_cast<int>(std::floor(v / PlaceGraphPaths::kGridCellM)); }

}  // namespace

void PlaceGraphPaths::rebuildGrid() {
  grid_.clear();
  max_radius_m_ = 0.0;
  grid_lo_ = Eigen::Vector2i::Constant(std::numeric_limits<int>::max());
  grid_hi_ = Eigen::Vector2i::Constant(std::numeric_limits<int>::min());
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Slot& s = slots_[k];
    if (!s.alive) continue;
    const int ix = cellIndex(s.place.xy.x()), iy = cellIndex(s.place.xy.y());
    grid_[cellKey(ix, iy)].push_back(static_cast<int>(k));
    grid_lo_ = grid_lo_.cwiseMin(Eigen::Vector2i(ix, iy));
    grid_hi_ = grid_hi_.cwiseMax(Eigen::Vector2i(ix, iy));
    if (s.place.radius_m > max_radius_m_) max_radius_m_ = s.place.radius_m;
  }
}

template <class F>
void PlaceGraphPaths::forEachNear(const Eigen::Vector2d& xy, double reach_m, F&& f) const {
  if (grid_.empty()) return;
  const auto clampedCell = [](double v, int lo, int hi) {
    const double c = std::floor(v / kGridCellM);
    if (!(c > lo)) return lo;  // also NaN
    return c < hi ? static_cast<int>(c) : hi;
  };
  const int x0 = clampedCell(xy.x() - reach_m, grid_lo_.x(), grid_hi_.x());
  const int x1 = clampedCell(xy.x() + reach_m, grid_lo_.x(), grid_hi_.x());
  const int y0 = clampedCell(xy.y() - reach_m, grid_lo_.y(), grid_hi_.y());
  const int y1 = clampedCell(xy.y() + reach_m, grid_lo_.y(), grid_hi_.y());
  const double cells = (static_cast<double>(x1) - x0 + 1) * (static_cast<double>(y1) - y0 + 1);
  if (cells > static_cast<double>(grid_.size())) {  // fewer occupied cells than in range
    for (const auto& [key, list] : grid_) {
      const int ix = static_cast<int>(key >> 32);
      const int iy = static_cast<int>(static_cast<std::uint32_t>(key & 0xFFFFFFFF));
      if (ix < x0 || ix > x1 || iy < y0 || iy > y1) continue;
      for (int slot : list) f(slot);
    }
    return;
  }
  for (int ix = x0; ix <= x1; ++ix)
    for (int iy = y0; iy <= y1; ++iy) {
      const auto it = grid_.find(cellKey(ix, iy));
      if (it == grid_.end()) continue;
      for (int slot : it->second) f(slot);
    }
}

std::optional<dsg::NodeId> PlaceGraphPaths::attach(const Eigen::Vector2d& xy) const {
  return attachWithin(xy, config_.max_attach_distance_m);
}

std::optional<dsg::NodeId> PlaceGraphPaths::attachWithin(const Eigen::Vector2d& xy,
                                                         double max_gap_m) const {
  // Inside a sphere: d <= radius <= max radius; near: d - radius <= max_gap_m.
  int inside = -1, near = -1;
  double inside_d = kInf, near_gap = kInf;
  forEachNear(xy, max_radius_m_ + max_gap_m, [&](int slot) {
    const PathPlace& p = slots_[static_cast<std::size_t>(slot)].place;
    const double d = (p.xy - xy).norm();
    if (d <= p.radius_m && (d < inside_d || (d == inside_d && slot < inside))) {
      inside = slot;
      inside_d = d;
    }
    const double gap = d - p.radius_m;
    if (gap < near_gap || (gap == near_gap && slot < near)) {
      near = slot;
      near_gap = gap;
    }
  });
  if (inside >= 0) return slots_[static_cast<std::size_t>(inside)].place.id;
  if (near >= 0 && near_gap <= max_gap_m) return slots_[static_cast<std::size_t>(near)].place.id;
  return std::nullopt;
}

bool PlaceGraphPaths::inFreeSpace(const Eigen::Vector2d& xy, dsg::NodeId exclude) const {
  bool found = false;
  forEachNear(xy, max_radius_m_, [&](int slot) {
    const PathPlace& p = slots_[static_cast<std::size_t>(slot)].place;
    if (!found && p.id != exclude && (p.xy - xy).norm() <= p.radius_m) found = true;
  });
  return found;
}

double PlaceGraphPaths::freeSpaceGap(const Eigen::Vector2d& xy) const {
  if (grid_.empty()) return kInf;
  // A place beyond max radius + t has a gap > t: once the gap found is <= t it is the least.
  const double span = kGridCellM * ((grid_hi_ - grid_lo_).cast<double>().norm() + 2.0);
  for (double t = kGridCellM;; t *= 4.0) {
    double gap = kInf;
    forEachNear(xy, max_radius_m_ + t, [&](int slot) {
      const PathPlace& p = slots_[static_cast<std::size_t>(slot)].place;
      gap = std::min(gap, (p.xy - xy).norm() - p.radius_m);
    });
    if (gap <= t) return gap;
    if (t > span + (xy - kGridCellM * grid_lo_.cast<double>()).norm()) return gap;  // all read
  }
}

std::optional<dsg::NodeId> PlaceGraphPaths::scanAttach(const Eigen::Vector2d& xy) const {
  const Slot* inside = nullptr;
  const Slot* near = nullptr;
  double inside_d = kInf, near_gap = kInf;
  for (const Slot& s : slots_) {
    if (!s.alive) continue;
    const double d = (s.place.xy - xy).norm();
    if (d <= s.place.radius_m && d < inside_d) {
      inside = &s;
      inside_d = d;
    }
    const double gap = d - s.place.radius_m;
    if (gap < near_gap) {
      near = &s;
      near_gap = gap;
    }
  }
  if (inside) return inside->place.id;
  if (near && near_gap <= config_.max_attach_distance_m) return near->place.id;
  return std::nullopt;
}

bool PlaceGraphPaths::scanInFreeSpace(const Eigen::Vector2d& xy, dsg::NodeId exclude) const {
  for (const Slot& s : slots_)
    if (s.alive && s.place.id != exclude && (s.place.xy - xy).norm() <= s.place.radius_m) return true;
  return false;
}

double PlaceGraphPaths::scanFreeSpaceGap(const Eigen::Vector2d& xy) const {
  double gap = kInf;
  for (const Slot& s : slots_)
    if (s.alive) gap = std::min(gap, (s.place.xy - xy).norm() - s.place.radius_m);
  return gap;
}

const PlaceGraphPaths::Tree& PlaceGraphPaths::tree(int source) {
  auto it = trees_.find(source);
  if (it != trees_.end()) {
    ++stats_.trees_reused;
    return it->second;
  }
  core::ScopedTimer timer(timings_, "planner/place_dijkstra");
  Tree t;
  t.dist.assign(slots_.size(), kInf);
  t.parent.assign(slots_.size(), -1);
  MinQueue queue;
  t.dist[static_cast<std::size_t>(source)] = 0.0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > t.dist[static_cast<std::size_t>(u)]) continue;
    for (const auto& [v, len] : adjacency_[static_cast<std::size_t>(u)]) {
      const double nd = d + len;
      if (nd < t.dist[static_cast<std::size_t>(v)]) {
        t.dist[static_cast<std::size_t>(v)] = nd;
        t.parent[static_cast<std::size_t>(v)] = u;
        queue.emplace(nd, v);
      }
    }
  }
  ++stats_.trees_computed;
  return trees_.emplace(source, std::move(t)).first->second;
}

PlacePath PlaceGraphPaths::walk(const Tree& t, int target) const {
  PlacePath p;
  p.length_m = treeDist(t, target);
  for (int s = target; s >= 0; s = t.parent[static_cast<std::size_t>(s)])
    p.nodes.push_back(slots_[static_cast<std::size_t>(s)].place.id);
  std::reverse(p.nodes.begin(), p.nodes.end());
  return p;
}

std::optional<double> PlaceGraphPaths::distance(dsg::NodeId from, dsg::NodeId to) {
  const auto a = slotOf(from), b = slotOf(to);
  if (!a || !b) return std::nullopt;
  const double d = treeDist(tree(*a), *b);
  if (d == kInf) return std::nullopt;
  return d;
}

std::optional<PlacePath> PlaceGraphPaths::path(dsg::NodeId from, dsg::NodeId to) {
  const auto a = slotOf(from), b = slotOf(to);
  if (!a || !b) return std::nullopt;
  const Tree& t = tree(*a);
  if (treeDist(t, *b) == kInf) return std::nullopt;
  return walk(t, *b);
}

std::optional<PlacePath> PlaceGraphPaths::aStar(dsg::NodeId from, dsg::NodeId to,
                                                const EdgeSet& blocked) const {
  const auto a = slotOf(from), b = slotOf(to);
  if (!a || !b) return std::nullopt;
  const Eigen::Vector2d goal = slots_[static_cast<std::size_t>(*b)].place.xy;
  auto h = [&](int s) { return (slots_[static_cast<std::size_t>(s)].place.xy - goal).norm(); };
  Tree t;
  t.dist.assign(slots_.size(), kInf);
  t.parent.assign(slots_.size(), -1);
  std::vector<bool> closed(slots_.size(), false);
  MinQueue queue;
  t.dist[static_cast<std::size_t>(*a)] = 0.0;
  queue.emplace(h(*a), *a);
  while (!queue.empty()) {
    const int u = queue.top().second;
    queue.pop();
    if (closed[static_cast<std::size_t>(u)]) continue;
    closed[static_cast<std::size_t>(u)] = true;
    if (u == *b) return walk(t, *b);
    const double du = t.dist[static_cast<std::size_t>(u)];
    const dsg::NodeId id_u = slots_[static_cast<std::size_t>(u)].place.id;
    for (const auto& [v, len] : adjacency_[static_cast<std::size_t>(u)]) {
      const double nd = du + len;
      if (nd < t.dist[static_cast<std::size_t>(v)]) {
        if (!blocked.empty()) {
          const dsg::NodeId id_v = slots_[static_cast<std::size_t>(v)].place.id;
          if (blocked.count({std::min(id_u, id_v), std::max(id_u, id_v)})) continue;
        }
        t.dist[static_cast<std::size_t>(v)] = nd;
        t.parent[static_cast<std::size_t>(v)] = u;
        queue.emplace(nd + h(v), v);
      }
    }
  }
  return std::nullopt;
}

std::optional<PlaceGraphPaths::Leg> PlaceGraphPaths::leg(const Eigen::Vector2d& a,
                                                         const Eigen::Vector2d& b) {
  const auto pa = attach(a), pb = attach(b);
  if (!pa || !pb) return std::nullopt;
  return leg(a, *pa, b, *pb);
}

std::optional<PlaceGraphPaths::Leg> PlaceGraphPaths::leg(const Eigen::Vector2d& a, dsg::NodeId pa,
                                                         const Eigen::Vector2d& b, dsg::NodeId pb) {
  const auto p = path(pa, pb);
  if (!p) return std::nullopt;
  const Eigen::Vector2d first = findPlace(p->nodes.front())->xy;
  const Eigen::Vector2d last = findPlace(p->nodes.back())->xy;
  Leg l;
  if (p->nodes.size() == 1) {  // both ends inside one convex disc: drive straight
    l.length_m = (b - a).norm();
    l.depart_yaw_rad = l.arrive_yaw_rad = bearing(a, b);
    return l;
  }
  l.length_m = (first - a).norm() + p->length_m + (b - last).norm();
  // Headings: towards the first place that is not where we stand (or b), likewise at the end.
  Eigen::Vector2d next = b, prev = a;
  for (dsg::NodeId id : p->nodes) {
    const Eigen::Vector2d q = findPlace(id)->xy;
    if ((q - a).norm() > 1e-6) { next = q; break; }
  }
  for (auto it = p->nodes.rbegin(); it != p->nodes.rend(); ++it) {
    const Eigen::Vector2d q = findPlace(*it)->xy;
    if ((q - b).norm() > 1e-6) { prev = q; break; }
  }
  l.depart_yaw_rad = bearing(a, next);
  l.arrive_yaw_rad = bearing(prev, b);
  return l;
}

TspProblem tourProblem(PlaceGraphPaths& paths, const Pose2& robot,
                       const std::vector<Viewpoint>& viewpoints, double turn_weight_m_per_rad) {
  const std::size_t n = viewpoints.size() + 1;
  std::vector<Pose2> poses{robot};
  TspProblem p;
  p.utility.push_back(0.0);
  for (const Viewpoint& v : viewpoints) {
    poses.push_back(v.pose);
    p.utility.push_back(std::max(0.0, v.utility));
  }
  p.cost = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  std::vector<std::optional<dsg::NodeId>> attached;
  for (const Pose2& pose : poses) attached.push_back(paths.attach(pose.xy));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 1; j < n; ++j) {
      if (i == j) continue;
      const auto l = attached[i] && attached[j]
                         ? paths.leg(poses[i].xy, *attached[i], poses[j].xy, *attached[j])
                         : std::nullopt;
      p.cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          l ? legCost(l->length_m, poses[i].yaw_rad, l->depart_yaw_rad, l->arrive_yaw_rad,
                      poses[j].yaw_rad, turn_weight_m_per_rad)
            : kInf;
    }
  return p;
}

}  // namespace dsgx::planner
