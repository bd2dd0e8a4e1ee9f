#pragma once
// Parameters of the DSG evaluation (thesis Section 7.5.1, made exact in eval/README.md).
#include <cstdint>
#include <string>

#include "dsgx/core/config.h"

namespace dsgx::eval {

struct EvalConfig {
  // A DSG room matches a GT room when at least this fraction of its child places lie in it.
  double room_match_min_fraction = 0.5;
  // A place lies in a GT room when its centre is inside the room's polygon and within its
  // z-range widened by this margin on both sides, m.
  double room_z_tolerance_m = 0.3;
  // A GT room is in the explored region when at least this fraction of its floor was observed.
  double explored_min_floor_fraction = 0.5;
  // Observed floor: the room polygon is cut into square cells of this side, m; a cell is
  // observed when the top-down projection of an observed mesh triangle covers its centre.
  double floor_cell_m = 0.10;
  // Only triangles whose centroid lies between the room's floor (minus the z tolerance) and
  // this height above it count: the floor and what stands on it hides the floor, m.
  double observed_max_height_m = 1.0;
  // "any": every triangle in that band; "floor": only floor-class triangles (needs labels).
  std::string observed_classes = "any";
  // Objects match (same class) when their centroids are at most this far apart, m.
  double object_match_max_distance_m = 0.5;
  // Point pairs sampled on the navigable footprint for paths_found.
  int path_pairs = 500;
  std::uint64_t seed = 0;

  template <class V>
  void declare(V& v) {
    v.field("room_match_min_fraction", room_match_min_fraction,
            "fraction of a DSG room's places inside a GT room for a match", config::Range{0.5, 1.0});
    v.field("room_z_tolerance_m", room_z_tolerance_m, "z-range margin of GT rooms",
            config::Range{0.0, 5.0});
    v.field("explored_min_floor_fraction", explored_min_floor_fraction,
            "observed floor fraction for a GT room to be in the explored region",
            config::Range{0.0, 1.0});
    v.field("floor_cell_m", floor_cell_m, "observed-floor raster cell side",
            config::Range{0.01, 1.0});
    v.field("observed_max_height_m", observed_max_height_m,
            "height above a room's floor up to which mesh triangles observe it",
            config::Range{0.0, 10.0});
    v.field("observed_classes", observed_classes, "which mesh triangles observe the floor",
            config::OneOf{{"any", "floor"}});
    v.field("object_match_max_distance_m", object_match_max_distance_m,
            "maximum centroid distance of matched objects", config::Range{0.0, 10.0});
    v.field("path_pairs", path_pairs, "point pairs sampled for paths_found",
            config::Range{0, 1e6});
    v.field("seed", seed, "seed of the point-pair sampler");
  }
};

}  // namespace dsgx::eval
