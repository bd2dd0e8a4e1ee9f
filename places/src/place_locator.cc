// The place layer in a uniform grid, searched ring by ring (see place_locator.h).
#include "dsgx/places/place_locator.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_queries.h"

namespace dsgx::places {

namespace {

// Margin [m] on the ring bounds against rounding in the cell arithmetic (positions of a few
// hundred metres round at ~1e-13 m).
constexpr double kBoundSlackM = 1e-6;
// Cell coordinates of far-away points are clamped to this (any ring beyond the grid is empty).
constexpr double kMaxCellCoord = 1099511627776.0;  // 2^40

// The best (distance, id) pair seen: smaller distance, ties to the smaller id — the order in
// which findNearestPlace's scan keeps its first strict minimum.
struct Best {
  const PlaceLocator::Place* place = nullptr;
  double distance_m = std::numeric_limits<double>::infinity();
  void offer(const PlaceLocator::Place& candidate, double d) {
    // As the scan: an infinite or NaN distance never wins (d < inf fails).
    if (d < distance_m || (place && d == distance_m && candidate.id < place->id)) {
      place = &candidate;
      distance_m = d;
    }
  }
};

}  // namespace

struct PlaceLocator::Search {
  Best containing;
  Best nearest;
};

PlaceLocator::PlaceLocator(const dsg::SceneGraph& graph, double cell_size_m) : cell_m_(cell_size_m) {
  if (!(cell_size_m > 0.0)) throw InputError("PlaceLocator: cell_size_m must be positive");
  // The layer's ids and the graph's nodes are both sorted by id: walk them side by side (the
  // places' ids are mostly consecutive nodes) instead of looking each id up.
  const auto& nodes = graph.nodes();
  auto node = nodes.begin();
  const std::vector<dsg::NodeId> ids = graph.nodeIds(dsg::layout::kPlaceLayer);
  places_.reserve(ids.size());
  for (const dsg::NodeId id : ids) {
    if (node != nodes.end() && node->first != id && std::next(node) != nodes.end() && std::next(node)->first == id)
      ++node;
    else if (node == nodes.end() || node->first != id)
      node = nodes.find(id);
    const auto* attrs = node->second.as<dsg::PlaceNodeAttributes>();
    if (!attrs || !attrs->position.allFinite()) continue;  // a NaN centre is never an answer
    places_.push_back({id, attrs->position, attrs->distance});
    if (attrs->distance > max_radius_m_) max_radius_m_ = attrs->distance;
  }
  if (places_.empty()) return;
  Eigen::Vector3d hi = places_.front().position_m;
  origin_m_ = hi;
  for (const Place& q : places_) {
    origin_m_ = origin_m_.cwiseMin(q.position_m);
    hi = hi.cwiseMax(q.position_m);
  }
  const double budget = 8.0 * static_cast<double>(places_.size()) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = axisCell(hi[a], a) + 1;
      cells *= static_cast<double>(dims_[a]);
    }
    if (cells <= budget) break;
    cell_m_ *= 2.0;
  }
  // Counting sort by cell; stable, so each cell keeps increasing ids.
  auto cellOf = [this](const Place& q) {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::clamp<std::int64_t>(axisCell(q.position_m[a], a), 0, dims_[a] - 1);
    return static_cast<std::size_t>(c[0] + dims_[0] * (c[1] + dims_[1] * c[2]));
  };
  cell_start_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]) + 1, 0);
  for (const Place& q : places_) ++cell_start_[cellOf(q) + 1];
  for (std::size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
  std::vector<std::size_t> next(cell_start_.begin(), cell_start_.end() - 1);
  std::vector<Place> sorted(places_.size());
  for (const Place& q : places_) sorted[next[cellOf(q)]++] = q;
  places_ = std::move(sorted);
}

std::int64_t PlaceLocator::axisCell(double v, int axis) const {
  const double c = std::floor((v - origin_m_[axis]) / cell_m_);
  return static_cast<std::int64_t>(std::clamp(c, -kMaxCellCoord, kMaxCellCoord));
}

const PlaceLocator::Place* PlaceLocator::nearest(const Eigen::Vector3d& p) const {
  Search s;
  search(p, true, s);
  return s.containing.place ? s.containing.place : s.nearest.place;
}

const PlaceLocator::Place* PlaceLocator::containing(const Eigen::Vector3d& p) const {
  Search s;
  search(p, false, s);
  return s.containing.place;
}

void PlaceLocator::visitCell(std::size_t cell, const Eigen::Vector3d& p, Search& s) const {
  for (std::size_t i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i) {
    const Place& q = places_[i];
    const double d = (q.position_m - p).norm();  // the scan's own expression: equal distances
    s.nearest.offer(q, d);
    if (d <= q.radius_m) s.containing.offer(q, d);
  }
}

// Rings of cells at Chebyshev distance k from p's cell, k increasing. Every centre in ring k
// lies at least (k - 1) cells from p, so the search ends once that bound passes what could
// still improve the answer: the best containing distance, else the largest radius (a
// containing sphere) and, for nearest, the best centre distance.
void PlaceLocator::search(const Eigen::Vector3d& p, bool want_nearest, Search& s) const {
  if (places_.empty() || !p.allFinite()) return;  // the scan finds nothing for such p either
  std::int64_t ip[3], k0 = 0, kmax = 0;
  for (int a = 0; a < 3; ++a) {
    ip[a] = axisCell(p[a], a);
    k0 = std::max({k0, -ip[a], ip[a] - (dims_[a] - 1)});
    kmax = std::max({kmax, ip[a], dims_[a] - 1 - ip[a]});
  }
  for (std::int64_t k = k0; k <= kmax; ++k) {
    const double bound = static_cast<double>(k - 1) * cell_m_ - kBoundSlackM;
    if (s.containing.place) {
      if (bound > s.containing.distance_m) return;
    } else if (bound > max_radius_m_ && (!want_nearest || (s.nearest.place && bound > s.nearest.distance_m))) {
      return;
    }
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(0, ip[a] - k);
      hi[a] = std::min<std::int64_t>(dims_[a] - 1, ip[a] + k);
    }
    auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      visitCell(static_cast<std::size_t>(x + dims_[0] * (y + dims_[1] * z)), p, s);
    };
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        if (std::abs(x - ip[0]) == k || std::abs(y - ip[1]) == k) {
          for (std::int64_t z = lo[2]; z <= hi[2]; ++z) visit(x, y, z);
          continue;
        }
        if (ip[2] - k >= 0 && ip[2] - k < dims_[2]) visit(x, y, ip[2] - k);
        if (k > 0 && ip[2] + k >= 0 && ip[2] + k < dims_[2]) visit(x, y, ip[2] + k);
      }
  }
}

std::optional<PlaceLocator::Place> NearestPlaceBatch::nearest(const Eigen::Vector3d& p) {
  if (!use_locator_) {
    const auto id = findNearestPlace(graph_, p);
    if (!id) return std::nullopt;
    const auto& attrs = *graph_.getNode(*id).as<dsg::PlaceNodeAttributes>();
    return PlaceLocator::Place{*id, attrs.position, attrs.distance};
  }
  if (!locator_) locator_.emplace(graph_);
  const PlaceLocator::Place* place = locator_->nearest(p);
  return place ? std::optional<PlaceLocator::Place>(*place) : std::nullopt;
}

}  // namespace dsgx::places
