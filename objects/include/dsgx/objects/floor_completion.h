#pragma once
// Completing the box of an object whose lower part the tour never saw down to the floor.
//
// A chair behind a table shows its backrest only, a cabinet behind a counter or a bed its top,
// a toilet behind a washbasin its lid: the box of the seen voxels floats above the floor and
// its centre lies too high. When every column under the box's footprint, from the box's bottom
// down to the floor, is unobserved or behind a surface (no voxel of observed free space, no
// surface of anything but the floor), the object most likely reaches the floor there: the box's
// bottom face moves down to the floor. Observed free space under a part of the footprint (a
// pendant lamp, a wall cabinet, the legs of a stool seen from the side) or another surface
// under it (a TV on its unit, a lamp on a nightstand, an upper cabinet over the lower one) ends
// the completion: the box stays as seen. The floor height is the observed floor surface near
// the object (floor-class surface voxels around its footprint); without one nothing is done.
#include <optional>

#include "dsgx/mesh/ground_truth.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::objects {

struct FloorCompletion {
  double max_extension_m = 1.0;        // farthest floor below the box's bottom [m]; <= 0: off
  double floor_search_margin_m = 1.0;  // the floor is sought this far around the footprint [m]
  // Share of the footprint's columns whose way down may be observed free or end on another
  // surface (voxel noise at the box's rim); beyond it the box stays as seen.
  double max_open_fraction = 0.1;
  // Classes on legs thinner than a voxel (chairs, stools, tables): the space under the seen
  // part is observed free between the unseen legs, so only another surface under the
  // footprint (what the object stands on) ends the completion.
  bool on_legs = false;
  // A lamp on a nightstand hides the nightstand's top under it, and the nightstand's inside
  // is never seen: its columns look hidden down to the floor. What it stands on shows around
  // it: when at least this share of a ring `support_ring_m` wide around the footprint, at the
  // box's bottom, is the surface of something other than the floor, the object stands on it.
  double support_ring_m = 0.2;
  double max_support_fraction = 0.5;
};

// The height [m] of the observed floor surface around an upright box's footprint (median of
// the floor-class surface voxels within `margin_m` of it, up to `depth_m` below its bottom);
// nullopt when none was observed.
std::optional<double> floorHeightBelow(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                       double margin_m, double depth_m);

// What lies under an upright box: the floor height, the drop from the box's bottom to it, and
// the footprint's columns, how many of them meet observed free space or another surface on
// their way down (`open_*`). columns = 0 when not upright or no floor was found.
struct FloorProbe {
  std::optional<double> floor_z_m;
  double drop_m = 0.0;
  std::size_t columns = 0, open_free = 0, open_surface = 0;
  std::size_t ring = 0, ring_support = 0;  // ring cells round the bottom, of them surfaces
};
FloorProbe probeFloor(const mesh::OrientedBox& box, const places::VoxelMap& map,
                      const FloorCompletion& config);

// How far [m] the bottom face of an upright box moves down to the floor (> 1.5 voxels), or
// nullopt: not upright, no floor, already on it, too far above it, more than
// max_open_fraction of the footprint's columns with observed free space (unless on_legs) or
// another surface on their way down, or a support surface round its bottom.
std::optional<double> floorExtension(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                     const FloorCompletion& config);

}  // namespace dsgx::objects
