#pragma once
// Place-graph fixtures for the rooms tests, built by hand (independent of places/):
//  - lattices of places in axis-aligned box rooms with analytic clearance;
//  - places sampled from a ground-truth navigable footprint: clearance from OpenCV's exact
//    Euclidean distance transform of the footprint (+ the robot radius, since the footprint is
//    where the robot's centre may be), edges between lattice neighbours whose straight segment
//    stays in the footprint, weighted by the smallest clearance along it.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::rooms::test {

// An axis-aligned rectangle of free space [x0, x1] x [y0, y1] (walls on its sides).
struct Box {
  double x0, y0, x1, y1;
  double clearance(const Eigen::Vector2d& p) const {
    return std::min({p.x() - x0, x1 - p.x(), p.y() - y0, y1 - p.y()});
  }
};

// Adds a place 'p<index>' at (x, y, z) with the given clearance.
dsg::NodeId addPlace(dsg::SceneGraph& graph, std::uint64_t index, const Eigen::Vector3d& position,
                     double distance_m);
// Adds a weighted place-place edge (weight = the smaller clearance of the two ends).
void connectPlaces(dsg::SceneGraph& graph, dsg::NodeId a, dsg::NodeId b);

// Places on a lattice of `spacing_m` inside `box` (first node at x0 + margin, y0 + margin),
// 8-connected, indices from `first_index`; returns the ids row by row.
std::vector<dsg::NodeId> addBoxPlaces(dsg::SceneGraph& graph, const Box& box, double spacing_m,
                                      double margin_m, std::uint64_t first_index);

struct FootprintPlaces {
  dsg::SceneGraph graph;
  std::size_t num_places = 0;
  std::size_t num_edges = 0;
};
// Places every `spacing_m` on the navigable cells of `footprint`, at height z_m.
FootprintPlaces placesFromFootprint(const mesh::NavigableFootprint& footprint,
                                    double robot_radius_m, double spacing_m, double z_m);

}  // namespace dsgx::rooms::test
