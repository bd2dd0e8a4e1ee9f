#pragma once
// An analytic room for the navigation tests: a 6 x 4 x 2.5 m box room (floor, ceiling, 0.2 m
// walls) with an optional partition [2.5, 3.5] x [0, 2.8] x [0, 1.5] that leaves a 1.2 m gap
// along the far wall. The ESDF comes from the exact TSDF of the boxes (places' distance
// oracle) and a batch recompute; places are hand-placed on a 0.5 m grid with their exact
// horizontal clearance as radius, joined to their 8 neighbours with weight = the smallest
// clearance sampled along the edge, as the places extractor would.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/distance_oracle.h"
#include "dsgx/places/esdf_integrator.h"

namespace dsgx::planner::testing {

inline constexpr double kRoomX = 6.0;
inline constexpr double kRoomY = 4.0;
inline constexpr double kRoomZ = 2.5;

struct Rect {
  Eigen::Vector2d lo, hi;
};

// The partition's footprint.
inline Rect partitionRect() { return {{2.5, 0.0}, {3.5, 2.8}}; }

// Exact horizontal distance from a point of the interior to the walls and (if present) the
// partition [m]; negative inside the partition.
inline double horizontalClearance(const Eigen::Vector2d& p, bool partition) {
  double d = std::min({p.x(), kRoomX - p.x(), p.y(), kRoomY - p.y()});
  if (partition) {
    const Rect r = partitionRect();
    const Eigen::Vector2d outside = (r.lo - p).cwiseMax(p - r.hi).cwiseMax(0.0);
    const bool inside = (p.array() > r.lo.array()).all() && (p.array() < r.hi.array()).all();
    const double in_d = std::min({p.x() - r.lo.x(), r.hi.x() - p.x(), p.y() - r.lo.y(), r.hi.y() - p.y()});
    d = std::min(d, inside ? -in_d : outside.norm());
  }
  return d;
}

struct AnalyticRoom {
  places::GridGeometry geometry{0.10, 8};
  places::oracle::BoxScene scene;
  places::Layer<places::TsdfVoxel> tsdf{geometry};
  std::unique_ptr<places::EsdfIntegrator> esdf;
  bool partition = false;

  explicit AnalyticRoom(bool with_partition) : partition(with_partition) {
    scene = places::oracle::roomScene({kRoomX, kRoomY, kRoomZ}, 0.2, true);
    if (partition) scene.solids.push_back({{2.5, 0.0, 0.0}, {3.5, 2.8, 1.5}});
    places::oracle::writeTsdf(scene, 0.3,
                              places::oracle::blocksOverlapping(geometry, scene.region), tsdf);
    esdf = std::make_unique<places::EsdfIntegrator>(geometry, places::EsdfConfig{});
    esdf->recompute(tsdf);
  }
};

inline dsg::NodeId placeId(std::size_t i) { return dsg::NodeSymbol(dsg::layout::kPlacePrefix, i); }

inline void addPlace(dsg::SceneGraph& g, dsg::NodeId id, const Eigen::Vector3d& p, double radius) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = radius;
  g.addNode(dsg::layout::kPlaceLayer, id, a);
}

inline void addPlaceEdge(dsg::SceneGraph& g, dsg::NodeId a, dsg::NodeId b, double clearance) {
  dsg::EdgeAttributes e;
  e.weighted = true;
  e.weight = clearance;
  g.addEdge(a, b, e);
}

// Grid places at z = 1 m with clearance >= min_radius; x limited to [x_lo, x_hi]; radii
// capped at max_radius (small spheres make a sharp edge of the observed free space).
inline dsg::SceneGraph gridPlaces(bool partition, double min_radius = 0.15, double x_lo = 0.0,
                                  double x_hi = kRoomX, double max_radius = 1e9) {
  dsg::SceneGraph g;
  const double step = 0.5;
  std::map<std::pair<int, int>, dsg::NodeId> ids;
  std::size_t next = 0;
  for (int i = 1; i * step < kRoomX; ++i)
    for (int j = 1; j * step < kRoomY; ++j) {
      const Eigen::Vector2d p(i * step, j * step);
      if (p.x() < x_lo || p.x() > x_hi) continue;
      const double r = std::min(max_radius, horizontalClearance(p, partition));
      if (r < min_radius) continue;
      const dsg::NodeId id = placeId(next++);
      addPlace(g, id, {p.x(), p.y(), 1.0}, r);
      ids[{i, j}] = id;
    }
  for (const auto& [ij, id] : ids)
    for (const auto& [di, dj] : std::vector<std::pair<int, int>>{{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
      auto it = ids.find({ij.first + di, ij.second + dj});
      if (it == ids.end()) continue;
      const Eigen::Vector2d a = g.getNode(id).attributes().position.head<2>();
      const Eigen::Vector2d b = g.getNode(it->second).attributes().position.head<2>();
      double clearance = 1e9;
      for (int k = 0; k <= 20; ++k)
        clearance = std::min(clearance, horizontalClearance(a + (b - a) * (k / 20.0), partition));
      if (clearance > 0.0) addPlaceEdge(g, id, it->second, clearance);
    }
  return g;
}

}  // namespace dsgx::planner::testing
