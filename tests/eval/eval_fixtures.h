#pragma once
// Hand-made ground truth and DSGs with known metrics.
#include <cmath>
#include <string>
#include <vector>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::eval::testing {

inline mesh::GtRoom boxRoom(int id, const std::string& label, double x0, double y0, double x1,
                            double y1, bool counted = true) {
  mesh::GtRoom r;
  r.id = id;
  r.label = label;
  r.name = label;
  r.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  r.z_min_m = 0.0;
  r.z_max_m = 2.5;
  r.area_m2 = (x1 - x0) * (y1 - y0);
  r.counted = counted;
  return r;
}

inline mesh::GtAdjacency adjacency(int a, int b, bool passable = true) {
  mesh::GtAdjacency j;
  j.room_a = a;
  j.room_b = b;
  j.via = "door";
  j.passable = passable;
  return j;
}

// Every cell of [x0, x1) x [y0, y1) navigable, on a grid of `res` from (0, 0) covering [0, w) x [0, h).
inline void markFootprint(mesh::NavigableFootprint& fp, double x0, double y0, double x1, double y1) {
  for (int y = 0; y < fp.height; ++y)
    for (int x = 0; x < fp.width; ++x) {
      const double cx = fp.origin.x() + (x + 0.5) * fp.resolution_m;
      const double cy = fp.origin.y() + (y + 0.5) * fp.resolution_m;
      if (cx >= x0 && cx < x1 && cy >= y0 && cy < y1) fp.cells[static_cast<std::size_t>(y) * fp.width + x] = 1;
    }
}

inline mesh::NavigableFootprint emptyFootprint(double w, double h, double res = 0.1) {
  mesh::NavigableFootprint fp;
  fp.resolution_m = res;
  fp.width = static_cast<int>(std::lround(w / res));
  fp.height = static_cast<int>(std::lround(h / res));
  fp.cells.assign(static_cast<std::size_t>(fp.width) * fp.height, 0);
  return fp;
}

// Graph builders -------------------------------------------------------------------------
inline dsg::NodeId placeId(std::size_t i) { return dsg::NodeSymbol(dsg::layout::kPlacePrefix, i).id(); }
inline dsg::NodeId roomId(std::size_t i) { return dsg::NodeSymbol(dsg::layout::kRoomPrefix, i).id(); }
inline dsg::NodeId objectId(std::size_t i) { return dsg::NodeSymbol(dsg::layout::kObjectPrefix, i).id(); }

inline dsg::NodeId addPlace(dsg::SceneGraph& g, std::size_t i, const Eigen::Vector3d& p, double radius) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = radius;
  g.addNode(dsg::layout::kPlaceLayer, placeId(i), std::move(a));
  return placeId(i);
}

inline void addPlaceEdge(dsg::SceneGraph& g, std::size_t a, std::size_t b, double clearance = 0.3) {
  dsg::EdgeAttributes e;
  e.weighted = true;
  e.weight = clearance;
  g.addEdge(placeId(a), placeId(b), e);
}

inline dsg::NodeId addRoom(dsg::SceneGraph& g, std::size_t i, const std::string& label,
                           const std::vector<std::size_t>& places) {
  dsg::RoomNodeAttributes a;
  a.name = label;
  a.metadata[dsg::layout::keys::kRoomLabel] = label;
  g.addNode(dsg::layout::kRoomLayer, roomId(i), std::move(a));
  for (auto p : places) g.addEdge(roomId(i), placeId(p));
  return roomId(i);
}

inline dsg::NodeId addObject(dsg::SceneGraph& g, std::size_t i, const std::string& cls,
                             const Eigen::Vector3d& centre) {
  dsg::ObjectNodeAttributes a;
  a.name = cls;
  a.position = centre;
  a.bounding_box.type = dsg::BoundingBox::Type::kAabb;
  a.bounding_box.center = centre;
  a.bounding_box.dimensions = Eigen::Vector3d::Constant(0.4);
  a.metadata[dsg::layout::keys::kClassProbabilities] = {{cls, 1.0}};
  g.addNode(dsg::layout::kObjectLayer, objectId(i), std::move(a));
  return objectId(i);
}

inline mesh::GtObject gtObject(std::uint32_t instance, const std::string& cls,
                               const Eigen::Vector3d& c, int room) {
  mesh::GtObject o;
  o.instance = instance;
  o.class_name = cls;
  o.name = cls;
  o.centroid = c;
  o.box.center = c;
  o.box.half_extents_m = Eigen::Vector3d::Constant(0.2);
  o.room = room;
  return o;
}

}  // namespace dsgx::eval::testing
