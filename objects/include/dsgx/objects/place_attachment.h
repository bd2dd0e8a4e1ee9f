#pragma once
// Attaching objects to the places layer: each object's parent is its nearest place
// (dsgx_layout.h: place -> object parent edge), by the places module's own rule
// (places::findNearestPlace: the place whose free-space sphere contains the point, else the
// nearest centre; ties to the smaller id), so objects and agents attach alike. Each query
// has a brute-force form (a scan of the place layer: the reference) and a NearestPlaceBatch
// form (the same answer, from a grid snapshot after the first query: for loops that attach
// many objects at once).
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/place_locator.h"

namespace dsgx::objects {

// places::findNearestPlace(graph, p) when that place's centre lies within max_distance_m of p;
// nullopt otherwise (also when the graph has no place).
std::optional<dsg::NodeId> nearestPlaceForObject(const dsg::SceneGraph& graph,
                                                 const Eigen::Vector3d& p, double max_distance_m);
// The same through `places`, a batch over this graph (equal answers while its places are unchanged).
std::optional<dsg::NodeId> nearestPlaceForObject(places::NearestPlaceBatch& places,
                                                 const Eigen::Vector3d& p, double max_distance_m);

// Makes the nearest place (as above, from the object's position) the object's parent
// (ParentPolicy::kReplace). When no place qualifies the object keeps no parent: a stale parent
// edge is removed. Returns whether the object has a parent afterwards. Throws NotFoundError
// when `object` is not in the graph.
bool attachToNearestPlace(dsg::SceneGraph& graph, dsg::NodeId object, double max_distance_m);
// The same with the place from `places`, a batch over this graph made since its places last
// changed (attaching changes edges only, so one batch serves a whole loop).
bool attachToNearestPlace(dsg::SceneGraph& graph, places::NearestPlaceBatch& places,
                          dsg::NodeId object, double max_distance_m);

}  // namespace dsgx::objects
