#pragma once
// Attaching objects to the places layer: each object's parent is its nearest place
// (dsgx_layout.h: place -> object parent edge). Brute force over the place nodes, which is
// fast for the hundreds of places of an indoor scene.
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"

namespace dsgx::objects {

// The place (PlaceNodeAttributes node of the places layer, prefix 'p') for a point: among the
// places whose sphere (radius = `distance`, the clearance) the point projects into from above
// (horizontal distance <= radius), the one with the nearest centre; when there is none, the
// nearest centre overall. Only places within `max_distance_m` of `p` (centre distance) count;
// nullopt when there is none. Ties go to the smaller id.
std::optional<dsg::NodeId> nearestPlaceForObject(const dsg::SceneGraph& graph,
                                                 const Eigen::Vector3d& p, double max_distance_m);

// Makes the nearest place (as above, from the object's position) the object's parent
// (ParentPolicy::kReplace). When no place qualifies the object keeps no parent: a stale parent
// edge is removed. Returns whether the object has a parent afterwards. Throws NotFoundError
// when `object` is not in the graph.
bool attachToNearestPlace(dsg::SceneGraph& graph, dsg::NodeId object, double max_distance_m);

}  // namespace dsgx::objects
