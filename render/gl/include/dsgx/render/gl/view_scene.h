#pragma once
// What the layered 3D view draws, as plain geometry in the world frame with each layer already
// lifted: the class-coloured mesh, spheres for nodes, lines for edges and boxes, and text
// labels anchored at 3D points. buildViewScene turns a scene graph (and its mesh) into it,
// following the layout of dsg/dsgx_layout.h:
//   mesh       triangles coloured by mesh::classColor of each vertex's class
//   objects    wireframe oriented box (bounding_box, else metadata `aabb`) + centroid sphere,
//              both in the object's class colour (its name, else semantic_label)
//   agents     keyframe spheres and the trajectory through them in time order
//   places     spheres coloured by their parent room (render::roomColor), place edges
//   rooms      spheres in their room colour with the room label, room edges
//   building   one sphere with its name
//   and the inter-layer (child -> parent) edges between drawn layers as thin lines.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/render/gl/view_config.h"
#include "dsgx/render/palette.h"

namespace dsgx::render::gl {

// A triangle mesh with an optional mesh::ClassId value per vertex [m, world frame].
struct ViewMesh {
  static constexpr std::uint16_t kUnlabelled = 0xFFFF;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint16_t> classes;  // parallel to vertices, or empty
};

// Which layers to draw.
struct LayerSet {
  bool mesh = true;
  bool objects = true;
  bool places = true;
  bool rooms = true;
  bool building = true;
  bool agents = true;

  // Comma-separated names from {mesh, objects, places, rooms, building, agents}, or "all";
  // throws InputError naming an unknown one.
  static LayerSet parse(const std::string& list);
};

struct ViewTriangles {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // unit, per vertex
  std::vector<Rgb8> colors;
  std::vector<std::uint32_t> indices;   // three per triangle
};

struct ViewSphere {
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  float radius_m = 0.1f;
  Rgb8 color{0, 0, 0};
};

struct ViewLine {
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::Zero();
  Rgb8 color{0, 0, 0};
  float width_px = 1.0f;  // at 1080 rows
};

struct ViewLabel {
  Eigen::Vector3f anchor = Eigen::Vector3f::Zero();  // drawn centred just above it
  std::string text;                                  // UTF-8
  Rgb8 color{0, 0, 0};                               // accent (the node's colour)
  float lift_px = 0.0f;                              // extra offset upwards [px at 1080 rows]
};

struct ViewScene {
  ViewTriangles mesh;
  std::vector<ViewSphere> spheres;
  std::vector<ViewLine> lines;
  std::vector<ViewLabel> labels;

  // Bounds of everything drawn (spheres with their radius); empty when nothing is.
  Eigen::AlignedBox3d bounds() const;
  // Points whose projection frames the picture: sphere extremes, line ends, label anchors and
  // (at most `max_mesh_points`, evenly strided) mesh vertices.
  std::vector<Eigen::Vector3d> framingPoints(std::size_t max_mesh_points = 20000) const;
};

// Throws InputError for a node in a layer the view does not know (not objects/agents, places,
// rooms or building) or a mesh face indexing a missing vertex; `mesh` may be null.
ViewScene buildViewScene(const dsg::SceneGraph& graph, const ViewMesh* mesh,
                         const ViewConfig& config, const LayerSet& layers = {});

}  // namespace dsgx::render::gl
