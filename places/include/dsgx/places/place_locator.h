#pragma once
// A batch form of place_queries.h's nearest / containing place: the place layer's centres and
// radii copied once into a uniform grid, so that each query looks only at the cells near the
// point instead of scanning (and looking up) every place. Its answers are exactly
// findNearestPlace's and placeContaining's (the same distances, the same tie rule: the smaller
// id). A snapshot: it does not follow the graph, so build it again after places move, appear or
// go (edges do not matter). Query cost: the places whose centres lie within
// max(largest radius, distance to the answer) plus a cell of the point, not the whole layer.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/node_symbol.h"
#include "dsgx/dsg/scene_graph.h"

namespace dsgx::places {

class PlaceLocator {
 public:
  // One place of the snapshot: its node id, centre [m] and free-space radius [m] (the
  // `distance` attribute).
  struct Place {
    dsg::NodeId id = 0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    double radius_m = 0.0;
  };

  // Default grid cell side [m]: about the spacing of places in an indoor scene.
  static constexpr double kDefaultCellM = 1.0;

  // Every node of the place layer with PlaceNodeAttributes, as findNearestPlace sees them. The
  // cell side grows (doubling) when the places' bounding box would need more than about 8 cells
  // a place. Throws InputError when cell_size_m is not positive.
  explicit PlaceLocator(const dsg::SceneGraph& graph, double cell_size_m = kDefaultCellM);

  // findNearestPlace(graph, p): nullptr when there is no place.
  const Place* nearest(const Eigen::Vector3d& p) const;
  // placeContaining(graph, p): nullptr when no sphere contains p.
  const Place* containing(const Eigen::Vector3d& p) const;

  std::size_t size() const { return places_.size(); }
  double cellSizeM() const { return cell_m_; }

 private:
  struct Search;
  void search(const Eigen::Vector3d& p, bool want_nearest, Search& s) const;
  void visitCell(std::size_t cell, const Eigen::Vector3d& p, Search& s) const;
  std::int64_t axisCell(double v, int axis) const;

  double cell_m_ = kDefaultCellM;
  double max_radius_m_ = 0.0;
  Eigen::Vector3d origin_m_ = Eigen::Vector3d::Zero();  // smallest centre coordinates
  std::int64_t dims_[3] = {0, 0, 0};                    // cells per axis
  std::vector<Place> places_;                           // sorted by cell, then by id
  std::vector<std::size_t> cell_start_;                 // places_ of cell i: [start[i], start[i+1])
};

// Nearest-place queries for one loop that leaves the places as they are (it may change edges):
// a loop of one query is findNearestPlace's scan, a longer one builds a PlaceLocator at its
// first query (a build costs about 1.5 scans).
class NearestPlaceBatch {
 public:
  // `queries`: how many the loop will ask (more or fewer only change the cost).
  NearestPlaceBatch(const dsg::SceneGraph& graph, std::size_t queries)
      : graph_(graph), use_locator_(queries > 1) {}
  // findNearestPlace(graph, p) with the place's centre and radius; nullopt when there is none.
  std::optional<PlaceLocator::Place> nearest(const Eigen::Vector3d& p);

 private:
  const dsg::SceneGraph& graph_;
  bool use_locator_;
  std::optional<PlaceLocator> locator_;
};

}  // namespace dsgx::places
