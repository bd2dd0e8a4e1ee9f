#pragma once
// Procedural office floors: a rectangular or L-shaped floor plate of about the requested area,
// with corridors (a spine per band of rooms, cross corridors joining the spines), rooms along
// them (offices, meeting rooms, kitchenettes, bathrooms, storage, open-plan offices), doors
// cut into the walls (no leaves, so a robot can pass), windows in the outer walls and
// furniture built from boxes. Every furniture piece is one Instance of its class, named
// "<class>_<n>". The ground truth (rooms, door/opening adjacency, start pose in a corridor,
// objects, navigable footprint) is filled in. The smallest floors (50 to about 130 m2) are one
// spine corridor between two bands of one or two rooms each (2-4 rooms), the programme cut to
// what fits (two bathrooms or a kitchenette, the rest offices): small enough for an end-to-end
// exploration test.
//
// Deterministic: the same config (including the seed) gives byte-identical geometry on every
// platform (std::mt19937_64 with dsgx's own mapping to numbers).
#include <cstdint>
#include <string>

#include "dsgx/core/config.h"
#include "dsgx/mesh/scene.h"

namespace dsgx::mesh {

struct OfficeConfig {
  double area_m2 = 600.0;           // requested floor area (sum of room and corridor areas)
  std::uint64_t seed = 1;           // random seed
  std::string shape = "auto";       // floor plate: auto (L-shaped sometimes when large),
                                    // rectangle, l_shape
  double wall_height_m = 2.7;       // floor to ceiling
  double wall_thickness_m = 0.12;
  double corridor_width_m = 1.8;    // between wall centre lines
  double door_width_m = 0.9;        // opening width (a frame of 4 cm each side is inside it)
  double door_height_m = 2.1;       // opening height; >= 1.8 m makes doors passable
  double room_depth_min_m = 4.5;    // depth of the room bands along the corridors
  double room_depth_max_m = 6.0;
  double office_width_m = 3.6;      // typical office width along the corridor
  double min_room_side_m = 2.4;     // no room is narrower than this
  double cross_corridor_spacing_m = 24.0;  // typical distance between cross corridors
  double furniture_density = 0.8;   // 0 = only essential furniture, 1 = every optional piece
  bool windows = true;              // window openings with glass in the outer walls
  // Robot for the ground-truth navigable footprint.
  double robot_radius_m = 0.20;
  double robot_height_m = 1.20;
  double footprint_resolution_m = 0.05;

  template <class V>
  void declare(V& v) {
    using config::OneOf;
    using config::Range;
    v.field("area_m2", area_m2, "requested floor area, m2", Range{50.0, 20000.0});
    v.field("seed", seed, "random seed");
    v.field("shape", shape, "floor plate shape", OneOf{{"auto", "rectangle", "l_shape"}});
    v.field("wall_height_m", wall_height_m, "floor to ceiling height", Range{2.2, 5.0});
    v.field("wall_thickness_m", wall_thickness_m, "wall thickness", Range{0.05, 0.4});
    v.field("corridor_width_m", corridor_width_m, "corridor width", Range{1.2, 4.0});
    v.field("door_width_m", door_width_m, "door opening width", Range{0.7, 2.0});
    v.field("door_height_m", door_height_m, "door opening height", Range{1.8, 3.0});
    v.field("room_depth_min_m", room_depth_min_m, "minimum room band depth", Range{3.0, 10.0});
    v.field("room_depth_max_m", room_depth_max_m, "maximum room band depth", Range{3.0, 10.0});
    v.field("office_width_m", office_width_m, "typical office width", Range{2.5, 8.0});
    v.field("min_room_side_m", min_room_side_m, "minimum room side", Range{2.0, 5.0});
    v.field("cross_corridor_spacing_m", cross_corridor_spacing_m,
            "typical spacing of cross corridors", Range{10.0, 100.0});
    v.field("furniture_density", furniture_density, "share of optional furniture",
            Range{0.0, 1.0});
    v.field("windows", windows, "windows in the outer walls");
    v.field("robot_radius_m", robot_radius_m, "robot radius for the footprint", Range{0.01, 2.0});
    v.field("robot_height_m", robot_height_m, "robot height for the footprint", Range{0.1, 5.0});
    v.field("footprint_resolution_m", footprint_resolution_m, "footprint grid cell",
            Range{0.01, 0.5});
  }
};

// Generates an office floor. Validates `config` first (prefix "generator"): throws
// InputError naming the key on a bad value, including inconsistent pairs (door higher than
// the walls, room_depth_min_m > room_depth_max_m, office narrower than min_room_side_m).
// scene.name is "office_<area>_s<seed>".
Scene generateOffice(const OfficeConfig& config);

}  // namespace dsgx::mesh
