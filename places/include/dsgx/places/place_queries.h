#pragma once
// Queries on the places layer (objects, agents and the planner attach to places) and on the
// free space between two points of the ESDF.
#include <optional>

#include <Eigen/Core>

#include "dsgx/dsg/node_symbol.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"

namespace dsgx::places {

// The place whose free-space sphere (centre = position, radius = distance attribute) contains
// p, the nearest centre among several; nullopt when no sphere contains p. O(places).
std::optional<dsg::NodeId> placeContaining(const dsg::SceneGraph& graph, const Eigen::Vector3d& p);

// placeContaining(p) when some sphere contains p, else the place with the nearest centre;
// nullopt when the graph has no place. Ties go to the smaller id. O(places).
std::optional<dsg::NodeId> findNearestPlace(const dsg::SceneGraph& graph, const Eigen::Vector3d& p);

// Minimum ESDF distance [m] over points every half voxel along the segment [a, b] (both ends
// included); nullopt when one of them falls in an unknown voxel (or an unallocated block), on a
// site (the TSDF band: a surface) or inside an obstacle — the segment is not observed free.
std::optional<double> segmentClearance(const Layer<EsdfVoxel>& esdf, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b);

}  // namespace dsgx::places
