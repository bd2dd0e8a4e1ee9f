#pragma once
// Configuration of the layered 3D view of a scene graph (`dsgx view`, section `view`): how high
// each layer floats above its true position, the sizes of the drawn nodes, line widths, the
// label font and the camera presets. Pixel sizes are given for a 1080-row image and scale with
// the image height, so a picture looks the same at any resolution.
#include <string>
#include <vector>

#include "dsgx/core/config.h"

namespace dsgx::render::gl {

// Vertical lift of each layer [m], added to the z of everything drawn in it. The defaults
// stack the layers as the thesis's Figures 2.7 / 7.1 do: mesh, objects and the agent at
// their true height, places above the walls, rooms and the building above the places.
struct LayerHeights {
  double mesh_m = 0.0;
  double objects_m = 0.0;
  double agents_m = 0.0;
  double places_m = 3.0;
  double rooms_m = 5.0;
  double building_m = 6.5;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("mesh", mesh_m, "lift of the mesh [m]", Range{-100.0, 100.0});
    v.field("objects", objects_m, "lift of object boxes and centroids [m]", Range{-100.0, 100.0});
    v.field("agents", agents_m, "lift of the agent's trajectory and keyframes [m]", Range{-100.0, 100.0});
    v.field("places", places_m, "lift of the places layer [m]", Range{-100.0, 100.0});
    v.field("rooms", rooms_m, "lift of the rooms layer [m]", Range{-100.0, 100.0});
    v.field("building", building_m, "lift of the building node [m]", Range{-100.0, 100.0});
  }
};

struct ViewConfig {
  LayerHeights layer_height_m;
  // Node sphere radii [m].
  double place_radius_m = 0.10;
  double object_radius_m = 0.08;
  double keyframe_radius_m = 0.035;
  double room_radius_m = 0.28;
  double building_radius_m = 0.40;
  // Line widths [px at 1080 rows].
  double place_edge_px = 2.0;
  double room_edge_px = 4.0;
  double box_edge_px = 2.5;
  double trajectory_px = 3.0;
  double interlayer_edge_px = 1.2;
  // Mesh: classes not drawn (the ceiling would hide the inside from above) and a cut height
  // above which triangles are dropped [m, before the lift].
  std::vector<std::string> mesh_hidden_classes = {"ceiling"};
  double mesh_cut_height_m = 100.0;
  double ambient = 0.35;  // ambient share of the Lambert shading, in [0, 1]
  // Labels (FreeType): room and building names; object class names when `label_objects`.
  std::string label_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  double label_px = 30.0;
  bool label_objects = false;
  // Antialiasing: samples per pixel of the multisampled framebuffer (capped by the driver).
  int msaa_samples = 8;
  // Camera presets. Orbit: a perspective 3/4 view from above, fit to the graph's bounds.
  double fov_y_deg = 35.0;
  double orbit_azimuth_deg = -70.0;   // direction the eye sits at, about world z from +x
  double orbit_elevation_deg = 45.0;  // above the horizon
  double fit_margin = 1.12;           // framing slack around the bounds (1 = tight; labels)

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.section("layer_height_m", layer_height_m);
    v.field("place_radius_m", place_radius_m, "place sphere radius [m]", Range{0.001, 10.0});
    v.field("object_radius_m", object_radius_m, "object centroid sphere radius [m]", Range{0.001, 10.0});
    v.field("keyframe_radius_m", keyframe_radius_m, "agent keyframe sphere radius [m]", Range{0.001, 10.0});
    v.field("room_radius_m", room_radius_m, "room node sphere radius [m]", Range{0.001, 10.0});
    v.field("building_radius_m", building_radius_m, "building node sphere radius [m]", Range{0.001, 10.0});
    v.field("place_edge_px", place_edge_px, "place edge width [px at 1080 rows]", Range{0.1, 50.0});
    v.field("room_edge_px", room_edge_px, "room edge width [px at 1080 rows]", Range{0.1, 50.0});
    v.field("box_edge_px", box_edge_px, "object box edge width [px at 1080 rows]", Range{0.1, 50.0});
    v.field("trajectory_px", trajectory_px, "trajectory width [px at 1080 rows]", Range{0.1, 50.0});
    v.field("interlayer_edge_px", interlayer_edge_px, "child-parent edge width [px at 1080 rows]", Range{0.1, 50.0});
    v.field("mesh_hidden_classes", mesh_hidden_classes, "mesh classes not drawn");
    v.field("mesh_cut_height_m", mesh_cut_height_m, "mesh triangles above this z are not drawn [m]",
            Range{-1000.0, 1000.0});
    v.field("ambient", ambient, "ambient share of the shading", Range{0.0, 1.0});
    v.field("label_font", label_font, "TrueType font of the labels");
    v.field("label_px", label_px, "label text height [px at 1080 rows]", Range{4.0, 400.0});
    v.field("label_objects", label_objects, "also label objects with their class");
    v.field("msaa_samples", msaa_samples, "antialiasing samples per pixel", Range{1, 32});
    v.field("fov_y_deg", fov_y_deg, "vertical field of view of perspective cameras [deg]", Range{5.0, 120.0});
    v.field("orbit_azimuth_deg", orbit_azimuth_deg, "orbit camera azimuth [deg]", Range{-360.0, 360.0});
    v.field("orbit_elevation_deg", orbit_elevation_deg, "orbit camera elevation [deg]", Range{1.0, 89.0});
    v.field("fit_margin", fit_margin, "framing slack around the bounds", Range{1.0, 3.0});
  }
};

}  // namespace dsgx::render::gl
