#include "dsgx/rooms/room_segmentation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <numeric>
#include <queue>
#include <tuple>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::rooms {
namespace {

// Union-find with sizes (path halving, union by size).
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  std::size_t size(std::size_t root) const { return size_[root]; }
  // Returns the new root.
  std::size_t unite(std::size_t a, std::size_t b) {
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return a;
  }

 private:
  std::vector<std::size_t> parent_;
  std::vector<std::size_t> size_;
};

struct Run {
  std::size_t begin = 0;
  std::size_t length = 0;
  std::size_t count = 0;
};

std::vector<Run> plateaus(const std::vector<FiltrationStep>& sweep) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    if (!runs.empty() && runs.back().count == sweep[i].num_components &&
        runs.back().begin + runs.back().length == i)
      ++runs.back().length;
    else if (sweep[i].num_components > 0)
      runs.push_back({i, 1, sweep[i].num_components});
  }
  return runs;
}

}  // namespace

PlaceGraph PlaceGraph::fromSceneGraph(const dsg::SceneGraph& graph) {
  PlaceGraph out;
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto* attrs = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (!attrs) continue;
    out.ids.push_back(id);
    out.positions.push_back(attrs->position);
    out.distances_m.push_back(attrs->distance);
  }
  out.adjacency.resize(out.ids.size());
  for (const dsg::EdgeKey& key : graph.intraLayerEdges(dsg::layout::kPlaceLayer)) {
    const auto a = out.findIndex(key.lo);
    const auto b = out.findIndex(key.hi);
    if (!a || !b) continue;
    const double length = (out.positions[*a] - out.positions[*b]).norm();
    double clearance = std::min(out.distances_m[*a], out.distances_m[*b]);
    const dsg::EdgeAttributes& info = graph.getEdge(key.lo, key.hi).attributes;
    if (info.weighted) clearance = std::min(clearance, info.weight);
    out.adjacency[*a].push_back({*b, length, clearance});
    out.adjacency[*b].push_back({*a, length, clearance});
  }
  for (auto& list : out.adjacency)
    std::sort(list.begin(), list.end(),
              [](const Neighbour& x, const Neighbour& y) { return x.index < y.index; });
  return out;
}

double PlaceGraph::floorHeight() const {
  if (ids.empty()) return 0.0;
  std::vector<double> below(size());
  for (std::size_t i = 0; i < size(); ++i) below[i] = positions[i].z() - distances_m[i];
  const auto k = static_cast<std::ptrdiff_t>(below.size() / 20);
  std::nth_element(below.begin(), below.begin() + k, below.end());
  return below[static_cast<std::size_t>(k)];
}

std::optional<std::size_t> PlaceGraph::findIndex(dsg::NodeId id) const {
  auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it == ids.end() || *it != id) return std::nullopt;
  return static_cast<std::size_t>(it - ids.begin());
}

std::vector<double> dilationThresholds(const RoomsConfig& config) {
  std::vector<double> out;
  const double span = config.max_dilation_m - config.min_dilation_m;
  const auto steps = static_cast<std::size_t>(std::floor(span / config.dilation_step_m + 1e-9));
  for (std::size_t k = 0; k <= steps; ++k)
    out.push_back(config.min_dilation_m + static_cast<double>(k) * config.dilation_step_m);
  return out;
}

std::vector<FiltrationStep> distanceFiltration(const PlaceGraph& places,
                                               const std::vector<double>& thresholds,
                                               std::size_t min_room_places) {
  std::vector<std::size_t> order(places.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return places.distances_m[a] > places.distances_m[b];
  });
  std::vector<std::size_t> by_threshold(thresholds.size());
  std::iota(by_threshold.begin(), by_threshold.end(), std::size_t{0});
  std::sort(by_threshold.begin(), by_threshold.end(),
            [&](std::size_t a, std::size_t b) { return thresholds[a] > thresholds[b]; });

  DisjointSets sets(places.size());
  std::vector<bool> added(places.size(), false);
  std::size_t big = 0;  // components with >= min_room_places places
  auto isBig = [&](std::size_t size) { return size >= min_room_places ? std::size_t{1} : 0; };
  std::vector<FiltrationStep> sweep(thresholds.size());
  std::size_t next = 0;
  for (std::size_t t : by_threshold) {
    while (next < order.size() && places.distances_m[order[next]] >= thresholds[t]) {
      const std::size_t i = order[next++];
      added[i] = true;
      big += isBig(1);
      for (const auto& n : places.adjacency[i]) {
        if (!added[n.index]) continue;
        const std::size_t ra = sets.find(i), rb = sets.find(n.index);
        if (ra == rb) continue;
        big -= isBig(sets.size(ra)) + isBig(sets.size(rb));
        big += isBig(sets.size(sets.unite(ra, rb)));
      }
    }
    sweep[t] = {thresholds[t], big};
  }
  return sweep;
}

std::optional<std::size_t> selectPlateau(const std::vector<FiltrationStep>& sweep,
                                         const RoomsConfig& config) {
  const std::vector<Run> runs = plateaus(sweep);
  if (runs.empty()) return std::nullopt;
  // Orders compared lexicographically; the first run wins ties (lowest threshold).
  auto longest = [](const Run& r) { return std::make_tuple(r.length, r.count); };
  auto most = [](const Run& r) { return std::make_tuple(r.count, r.length); };
  const Run* best = nullptr;
  if (config.plateau_rule == "most_components") {
    for (const Run& r : runs)
      if (r.length >= static_cast<std::size_t>(config.min_plateau_steps) &&
          (!best || most(r) > most(*best)))
        best = &r;
  }
  if (!best)
    for (const Run& r : runs)
      if (!best || longest(r) > longest(*best)) best = &r;
  return best->begin;
}

std::vector<std::vector<std::size_t>> componentsAbove(const PlaceGraph& places, double threshold_m,
                                                      std::size_t min_size) {
  std::vector<std::vector<std::size_t>> out;
  std::vector<bool> seen(places.size(), false);
  for (std::size_t s = 0; s < places.size(); ++s) {
    if (seen[s] || places.distances_m[s] < threshold_m) continue;
    std::vector<std::size_t> component{s};
    seen[s] = true;
    for (std::size_t k = 0; k < component.size(); ++k)
      for (const auto& n : places.adjacency[component[k]])
        if (!seen[n.index] && places.distances_m[n.index] >= threshold_m) {
          seen[n.index] = true;
          component.push_back(n.index);
        }
    if (component.size() < min_size) continue;
    std::sort(component.begin(), component.end());
    out.push_back(std::move(component));
  }
  return out;  // ordered by smallest index: components start at increasing s
}

std::vector<int> growSeeds(const PlaceGraph& places,
                           const std::vector<std::vector<std::size_t>>& seeds) {
  std::vector<int> label(places.size(), -1);
  std::vector<double> cost(places.size(), std::numeric_limits<double>::infinity());
  using Item = std::tuple<double, int, std::size_t>;  // cost, seed, place: ties to lower seed
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (std::size_t i : seeds[s]) {
      cost[i] = 0.0;
      label[i] = static_cast<int>(s);
      queue.emplace(0.0, static_cast<int>(s), i);
    }
  while (!queue.empty()) {
    const auto [c, s, i] = queue.top();
    queue.pop();
    if (c > cost[i] || label[i] != s) continue;
    for (const auto& n : places.adjacency[i]) {
      const double next = c + n.length_m;
      if (next < cost[n.index] || (next == cost[n.index] && s < label[n.index])) {
        cost[n.index] = next;
        label[n.index] = s;
        queue.emplace(next, s, n.index);
      }
    }
  }
  return label;
}

namespace {

// Widest-path bottleneck between seeds a and b through the places labelled a or b: add the
// places by decreasing clearance until one set holds a place of each seed.
double saddleBetween(const PlaceGraph& places, const std::vector<std::size_t>& members,
                     const std::vector<int>& label, const std::vector<bool>& is_seed, int a,
                     int b) {
  std::vector<std::size_t> order = members;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return places.distances_m[x] > places.distances_m[y];
  });
  std::map<std::size_t, std::size_t> local;
  for (std::size_t k = 0; k < order.size(); ++k) local[order[k]] = k;
  DisjointSets sets(order.size());
  std::vector<std::uint8_t> flags(order.size(), 0);  // bit 0: holds a seed of a, bit 1: of b
  std::vector<bool> added(order.size(), false);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    added[k] = true;
    if (is_seed[i]) flags[k] = label[i] == a ? 1 : 2;
    std::size_t root = sets.find(k);
    for (const auto& n : places.adjacency[i]) {
      auto it = local.find(n.index);
      if (it == local.end() || !added[it->second]) continue;
      const std::size_t other = sets.find(it->second);
      if (other == root) continue;
      const std::uint8_t merged = flags[root] | flags[other];
      root = sets.unite(root, other);
      flags[root] = merged;
    }
    if (flags[root] == 3) return places.distances_m[i];
  }
  return -std::numeric_limits<double>::infinity();  // not joined within the two rooms
}

}  // namespace

std::vector<SeedSaddle> seedSaddles(const PlaceGraph& places,
                                    const std::vector<std::vector<std::size_t>>& seeds,
                                    const std::vector<int>& label) {
  std::vector<bool> is_seed(places.size(), false);
  std::vector<double> peak(seeds.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (std::size_t i : seeds[s]) {
      is_seed[i] = true;
      peak[s] = std::max(peak[s], places.distances_m[i]);
    }
  std::vector<std::vector<std::size_t>> members(seeds.size());
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < places.size(); ++i) {
    if (label[i] < 0) continue;
    members[static_cast<std::size_t>(label[i])].push_back(i);
    for (const auto& n : places.adjacency[i])
      if (label[n.index] >= 0 && label[n.index] > label[i]) pairs.emplace(label[i], label[n.index]);
  }
  std::vector<SeedSaddle> out;
  for (const auto& [a, b] : pairs) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    std::vector<std::size_t> both = members[ua];
    both.insert(both.end(), members[ub].begin(), members[ub].end());
    out.push_back({ua, ub, saddleBetween(places, both, label, is_seed, a, b), peak[ua], peak[ub]});
  }
  return out;
}

std::vector<std::vector<std::size_t>> mergeWeakSeeds(
    const PlaceGraph& places, const std::vector<std::vector<std::size_t>>& seeds,
    std::vector<int>& label, double min_persistence_m) {
  std::vector<std::vector<std::size_t>> merged = seeds;
  std::vector<bool> alive(seeds.size(), true);
  while (min_persistence_m > 0.0) {
    // Saddles of the current partition (dead seeds are empty and have no neighbours).
    const std::vector<SeedSaddle> saddles = seedSaddles(places, merged, label);
    const SeedSaddle* weakest = nullptr;
    for (const auto& s : saddles)
      if (s.persistence() < min_persistence_m &&
          (!weakest || s.persistence() < weakest->persistence()))
        weakest = &s;
    if (!weakest) break;
    const std::size_t keep = weakest->a, gone = weakest->b;  // a < b: keep the lower seed
    merged[keep].insert(merged[keep].end(), merged[gone].begin(), merged[gone].end());
    std::sort(merged[keep].begin(), merged[keep].end());
    merged[gone].clear();
    alive[gone] = false;
    for (int& l : label)
      if (l == static_cast<int>(gone)) l = static_cast<int>(keep);
  }
  // Renumber the surviving seeds by their smallest place index.
  std::vector<std::size_t> survivors;
  for (std::size_t s = 0; s < merged.size(); ++s)
    if (alive[s]) survivors.push_back(s);
  std::sort(survivors.begin(), survivors.end(),
            [&](std::size_t x, std::size_t y) { return merged[x].front() < merged[y].front(); });
  std::vector<int> renumber(merged.size(), -1);
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t s : survivors) {
    renumber[s] = static_cast<int>(out.size());
    out.push_back(std::move(merged[s]));
  }
  for (int& l : label)
    if (l >= 0) l = renumber[static_cast<std::size_t>(l)];
  return out;
}

namespace {

// One component of the persistence filtration: its peak place and the places it owns (not
// yet in any seed), and its seed once it has one.
struct FiltrationComponent {
  std::size_t peak = 0;
  std::vector<std::size_t> own;
  std::optional<std::size_t> seed;  // index into the seed list
};

struct FilterEdge {
  double clearance_m = 0.0;
  std::size_t a = 0;
  std::size_t b = 0;
};

}  // namespace

std::vector<std::vector<std::size_t>> persistentSeeds(const PlaceGraph& places,
                                                      const RoomsConfig& config,
                                                      double* seed_level_m,
                                                      const PassageProbe* probe,
                                                      PassageDecisions* passages) {
  const auto min_size = static_cast<std::size_t>(config.min_seed_places);
  const double floor_z = probe ? places.floorHeight() : 0.0;
  // Every place and edge enters (no floor): a component joined to the rest only through a
  // passage narrower than any threshold of the sweep is judged like any other, instead of
  // being a room because it never dies.
  std::vector<std::size_t> order(places.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return places.distances_m[a] > places.distances_m[b];
  });
  std::vector<FilterEdge> edges;
  for (std::size_t i = 0; i < places.size(); ++i)
    for (const auto& n : places.adjacency[i])
      if (n.index > i) edges.push_back({n.clearance_m, i, n.index});
  std::stable_sort(edges.begin(), edges.end(), [](const FilterEdge& x, const FilterEdge& y) {
    return x.clearance_m > y.clearance_m;
  });

  DisjointSets sets(places.size());
  std::map<std::size_t, FiltrationComponent> comps;  // by root
  std::vector<std::vector<std::size_t>> seeds;
  double lowest = std::numeric_limits<double>::infinity();
  // A seed taken at a death is the component's own places above the saddle (places as low
  // as the passage are the passage; growth assigns them), and it needs min_seed_places of
  // them, also for the component a room dies into: the few places a component holds when a
  // room joins it are no room of their own (they stay its own, and it may take its seed
  // later when it has more). `level` is the saddle, or -inf for a component that never dies.
  auto takeSeed = [&](FiltrationComponent& c, double level) {
    if (c.seed) return;
    std::vector<std::size_t> seed;
    for (std::size_t i : c.own)
      if (places.distances_m[i] > level) seed.push_back(i);
    if (seed.size() < min_size) return;
    std::sort(seed.begin(), seed.end());
    double lowest_place = std::numeric_limits<double>::infinity();
    for (std::size_t i : seed) lowest_place = std::min(lowest_place, places.distances_m[i]);
    c.seed = seeds.size();
    seeds.push_back(std::move(seed));
    c.own.clear();
    lowest = std::min(lowest, std::isfinite(level) ? level : lowest_place);
  };
  // Higher peak first; equal peaks: the lower place index is the elder.
  auto elder = [&](std::size_t pa, std::size_t pb) {
    const double da = places.distances_m[pa], db = places.distances_m[pb];
    return da != db ? da > db : pa < pb;
  };
  // With a probe, a death that would make a room must be at a doorway (asked only of those: a
  // few per map).
  auto atDoorway = [&](const FilterEdge& e) {
    if (!probe) return true;
    if (!isOpenPassage(*probe, places.positions[e.a], places.positions[e.b], floor_z, config))
      return true;
    if (passages) passages->open.emplace_back(e.a, e.b);
    return false;
  };
  // Below min_room_persistence_m only a doorway the probe has seen cuts a room.
  auto atSeenDoorway = [&](const FilterEdge& e) {
    if (!probe) return false;
    if (isConfirmedDoorway(*probe, places.positions[e.a], places.positions[e.b], floor_z, config))
      return true;
    if (passages) passages->unconfirmed.emplace_back(e.a, e.b);
    return false;
  };
  auto cutsRoom = [&](const FiltrationComponent& young, const FilterEdge& e) {
    const double persistence = places.distances_m[young.peak] - e.clearance_m;
    if (persistence < config.min_doorway_persistence_m || young.own.size() < min_size ||
        e.clearance_m > config.max_door_clearance_m)
      return false;
    return persistence >= config.min_room_persistence_m ? atDoorway(e) : atSeenDoorway(e);
  };
  std::size_t next = 0;
  for (const FilterEdge& e : edges) {
    for (; next < order.size() && places.distances_m[order[next]] >= e.clearance_m; ++next)
      comps[order[next]] = {order[next], {order[next]}, std::nullopt};
    std::size_t ra = sets.find(e.a), rb = sets.find(e.b);
    if (ra == rb) continue;
    if (!elder(comps[ra].peak, comps[rb].peak)) std::swap(ra, rb);
    FiltrationComponent old = std::move(comps[ra]), young = std::move(comps[rb]);
    comps.erase(ra);
    comps.erase(rb);
    if (young.seed || cutsRoom(young, e)) {
      const std::size_t num_seeds = seeds.size();
      takeSeed(young, e.clearance_m);
      takeSeed(old, e.clearance_m);
      if (passages && seeds.size() > num_seeds) {
        passages->doorways.emplace_back(e.a, e.b);
        if (places.distances_m[young.peak] - e.clearance_m < config.min_room_persistence_m)
          passages->confirmed.emplace_back(e.a, e.b);
      }
    } else {
      old.own.insert(old.own.end(), young.own.begin(), young.own.end());
    }
    comps[sets.unite(ra, rb)] = std::move(old);
  }
  for (; next < order.size(); ++next)
    comps[order[next]] = {order[next], {order[next]}, std::nullopt};
  // Components that never die are the connected components of the places graph.
  const auto min_isolated = static_cast<std::size_t>(config.min_isolated_room_places);
  for (auto& [root, c] : comps)
    if (sets.size(root) >= min_isolated) takeSeed(c, -std::numeric_limits<double>::infinity());
  if (seed_level_m) *seed_level_m = lowest;
  // Ordered by their smallest place index, as componentsAbove orders them.
  std::sort(seeds.begin(), seeds.end(),
            [](const auto& x, const auto& y) { return x.front() < y.front(); });
  return seeds;
}

namespace {

// Fills out.rooms / out.unassigned from the seeds grown over the places (or from `grown`, a
// growth already done).
Segmentation assignSeeds(const PlaceGraph& places,
                         const std::vector<std::vector<std::size_t>>& seeds, Segmentation out,
                         const std::vector<int>* grown = nullptr) {
  const std::vector<int> label = grown ? *grown : growSeeds(places, seeds);
  out.rooms.resize(seeds.size());
  for (std::size_t i = 0; i < places.size(); ++i) {
    if (label[i] < 0)
      out.unassigned.push_back(places.ids[i]);
    else
      out.rooms[static_cast<std::size_t>(label[i])].push_back(places.ids[i]);
  }
  // Each room holds its seed's smallest place, and seeds are ordered by it, but growth can
  // reach a smaller id: order rooms by their smallest place id (ids are sorted per room).
  std::sort(out.rooms.begin(), out.rooms.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return out;
}

}  // namespace

Segmentation segmentPlaces(const PlaceGraph& places, const RoomsConfig& config,
                           const PassageProbe* probe) {
  Segmentation out;
  const auto min_size = static_cast<std::size_t>(config.min_room_places);
  out.sweep = distanceFiltration(places, dilationThresholds(config), min_size);
  if (config.plateau_rule == "persistence") {
    double level = 0.0;
    PassageDecisions passages;
    const auto seeds = persistentSeeds(places, config, &level, probe, &passages);
    auto toIds = [&](const std::vector<PassageDecisions::Edge>& edges,
                     std::vector<std::pair<dsg::NodeId, dsg::NodeId>>& ids) {
      for (const auto& [a, b] : edges) ids.emplace_back(places.ids[a], places.ids[b]);
    };
    toIds(passages.doorways, out.doorways);
    toIds(passages.open, out.open_passages);
    toIds(passages.confirmed, out.confirmed_doorways);
    toIds(passages.unconfirmed, out.unconfirmed_passages);
    if (seeds.empty()) {
      out.unassigned = places.ids;
      return out;
    }
    out.threshold_m = level;
    return assignSeeds(places, seeds, std::move(out));
  }
  const auto chosen = selectPlateau(out.sweep, config);
  if (!chosen) {
    out.unassigned = places.ids;
    return out;
  }
  out.threshold_m = out.sweep[*chosen].threshold_m;
  auto seeds = componentsAbove(places, *out.threshold_m, min_size);
  std::vector<int> label = growSeeds(places, seeds);
  seeds = mergeWeakSeeds(places, seeds, label, config.min_persistence_m);
  return assignSeeds(places, seeds, std::move(out), &label);
}

}  // namespace dsgx::rooms
