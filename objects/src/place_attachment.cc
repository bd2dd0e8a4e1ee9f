#include "dsgx/objects/place_attachment.h"

#include "dsgx/places/place_queries.h"

namespace dsgx::objects {

namespace {

// Makes `place` the object's parent, or removes its parent edge when there is no place.
bool setParent(dsg::SceneGraph& graph, dsg::NodeId object, const std::optional<dsg::NodeId>& place) {
  const auto parent = graph.getNode(object).parent();
  if (!place) {
    if (parent) graph.removeEdge(*parent, object);
    return false;
  }
  if (parent != place) graph.addEdge(*place, object, {}, dsg::ParentPolicy::kReplace);
  return true;
}

}  // namespace

std::optional<dsg::NodeId> nearestPlaceForObject(const dsg::SceneGraph& graph,
                                                 const Eigen::Vector3d& p, double max_distance_m) {
  const auto place = places::findNearestPlace(graph, p);
  if (!place || (graph.getNode(*place).attributes().position - p).norm() > max_distance_m)
    return std::nullopt;
  return place;
}

std::optional<dsg::NodeId> nearestPlaceForObject(places::NearestPlaceBatch& places,
                                                 const Eigen::Vector3d& p, double max_distance_m) {
  const auto place = places.nearest(p);
  if (!place || (place->position_m - p).norm() > max_distance_m) return std::nullopt;
  return place->id;
}

bool attachToNearestPlace(dsg::SceneGraph& graph, dsg::NodeId object, double max_distance_m) {
  const Eigen::Vector3d& p = graph.getNode(object).attributes().position;
  return setParent(graph, object, nearestPlaceForObject(graph, p, max_distance_m));
}

bool attachToNearestPlace(dsg::SceneGraph& graph, places::NearestPlaceBatch& places,
                          dsg::NodeId object, double max_distance_m) {
  const Eigen::Vector3d& p = graph.getNode(object).attributes().position;
  return setParent(graph, object, nearestPlaceForObject(places, p, max_distance_m));
}

}  // namespace dsgx::objects
