#pragma once
// Splitting a same-class cluster that is a row of several instances.
//
// Labels cannot tell two touching objects of one class apart, and at 0.10 m voxels a row of
// kitchen cabinets (modules 0.6 m wide, their boxes touching) or of chairs pushed against a
// table is one connected cluster: its centre matches one member at best. For the classes whose
// instances have a typical width (ObjectsConfig::instance_width_per_class_m: modular cabinets,
// chairs, stools) a cluster whose footprint is at least `min_instances` widths long is cut
// across its long footprint axis (the upright box's) into n = round(length / width) pieces.
// Each nominal cut (equal spacing) moves to the slice of the occupancy profile along the axis
// with the fewest voxels within a quarter width of it (a gap or concavity between instances,
// when there is one; the nearest such slice on ties). A slice that falls apart into several
// connected parts of at least `min_points` voxels (chairs on both sides of a table, touching
// round its ends: a cut across the ring takes one chair of each side) gives one piece per part,
// its smaller parts joining the largest. Pieces with fewer than `min_points` voxels join their
// neighbour. Objects without a width prior (sofas, tables, beds) and
// clusters shorter than min_instances widths (a chest two cabinet modules long, an armchair)
// are never cut.
#include <vector>

#include "dsgx/places/index.h"

namespace dsgx::objects {

struct RowSplit {
  double width_m = 0.0;        // typical instance width along the row [m]; <= 0: never split
  double min_instances = 3.0;  // cut only clusters at least this many widths long
  std::size_t min_points = 1;  // smallest piece; smaller ones join a neighbour
  double cluster_tolerance_m = 0.18;  // connectivity of a piece (euclidean_clustering.h)
};

// The pieces of `cluster` (sorted voxel lists, ordered along the row); the cluster itself
// when it is not cut.
std::vector<std::vector<places::GlobalIndex>> splitRow(const std::vector<places::GlobalIndex>& cluster,
                                                       const places::GridGeometry& grid,
                                                       const RowSplit& split);

}  // namespace dsgx::objects
