#include "dsgx/objects/place_attachment.h"

#include "dsgx/places/place_queries.h"

namespace dsgx::objects {

std::optional<dsg::NodeId> nearestPlaceForObject(const dsg::SceneGraph& graph,
                                                 const Eigen::Vector3d& p, double max_distance_m) {
  const auto place = places::findNearestPlace(graph, p);
  if (!place || (graph.getNode(*place).attributes().position - p).norm() > max_distance_m)
    return std::nullopt;
  return place;
}

bool attachToNearestPlace(dsg::SceneGraph& graph, dsg::NodeId object, double max_distance_m) {
  const dsg::Node& node = graph.getNode(object);
  const auto place = nearestPlaceForObject(graph, node.attributes().position, max_distance_m);
  const auto parent = node.parent();
  if (!place) {
    if (parent) graph.removeEdge(*parent, object);
    return false;
  }
  if (parent != place) graph.addEdge(*place, object, {}, dsg::ParentPolicy::kReplace);
  return true;
}

}  // namespace dsgx::objects
