#pragma once
// A top-down picture of a scene and its ground truth: the navigable footprint, room outlines
// and labels, object boxes by class colour, doors and the start pose. Written as PNG.
// An overlay adds what a run produced on top: the reconstructed mesh, the scene graph (places
// as light discs coloured by room with their edges, room nodes with labels, object boxes, the
// frontier nodes as orange rings), the trajectory, and the planner's viewpoints and tour.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/mesh/scene.h"

namespace dsgx::app {

struct PlanPlace {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;                               // distance to the nearest obstacle
  int room = -1;                                       // index into PlanOverlay::rooms, -1 none
};

struct PlanRoom {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  std::string label;
};

// An oriented box drawn by its footprint (its two most horizontal axes).
struct PlanObject {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // m
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // box axes as columns
  std::string class_name;                                  // colour by mesh::classColor
};

struct PlanViewpoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  double yaw_rad = 0.0;
};

// What a run adds on top of the ground truth. Every part may be empty.
struct PlanOverlay {
  std::vector<Eigen::Vector3f> mesh_vertices;  // drawn as dots in their class colour
  std::vector<std::uint16_t> mesh_classes;     // parallel to mesh_vertices
  std::vector<Eigen::Vector2d> trajectory;
  std::vector<PlanPlace> places;
  std::vector<std::pair<std::size_t, std::size_t>> place_edges;  // indices into places
  std::vector<PlanPlace> frontiers;  // the DSG's frontier nodes (radius: their sphere)
  std::vector<PlanRoom> rooms;
  std::vector<std::pair<std::size_t, std::size_t>> room_edges;   // indices into rooms
  std::vector<PlanObject> objects;
  std::vector<PlanViewpoint> viewpoints;
  std::vector<Eigen::Vector2d> tour;  // the planned order of viewpoints
};

// The overlay of a DSG: its mesh (labels as mesh::ClassId values), places (coloured by their
// parent room), frontier nodes, place and room edges, rooms (label = name), objects (bounding box, else the
// `aabb` metadata, else a 0.2 m box at the position) and the agent keyframes as trajectory.
PlanOverlay overlayFromDsg(const dsg::SceneGraph& graph);

// `pixels_per_m` sets the scale, within the bounds that keep the image's longer side between
// kPlanMinSidePx (small scenes would come out a few hundred pixels wide, their labels on top of
// each other) and kPlanMaxSidePx; the image is cropped to the scene's bounds plus a margin.
inline constexpr double kPlanMinSidePx = 1200.0;
inline constexpr double kPlanMaxSidePx = 4000.0;
// The scale writePlanImage uses for a plan `width_m` × `height_m` (margin included) [px / m].
double planScale(double pixels_per_m, double width_m, double height_m);
void writePlanImage(const mesh::Scene& scene, const std::filesystem::path& png,
                    double pixels_per_m = 40.0, const PlanOverlay* overlay = nullptr);

}  // namespace dsgx::app
