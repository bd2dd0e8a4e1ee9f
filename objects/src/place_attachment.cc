#include "dsgx/objects/place_attachment.h"

#include <limits>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::objects {

std::optional<dsg::NodeId> nearestPlaceForObject(const dsg::SceneGraph& graph,
                                                 const Eigen::Vector3d& p, double max_distance_m) {
  std::optional<dsg::NodeId> best_inside, best_any;
  double d_inside = std::numeric_limits<double>::infinity(), d_any = d_inside;
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    if (!dsg::layout::isPlace(id)) continue;
    const auto* place = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (!place) continue;
    const Eigen::Vector3d delta = p - place->position;
    const double d = delta.norm();
    if (d > max_distance_m) continue;
    // Sorted ids and strict comparisons: ties keep the smaller id.
    if (d < d_any) d_any = d, best_any = id;
    if (delta.head<2>().norm() <= place->distance && d < d_inside) d_inside = d, best_inside = id;
  }
  return best_inside ? best_inside : best_any;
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
