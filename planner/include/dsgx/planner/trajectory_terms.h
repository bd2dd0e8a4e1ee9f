#pragma once
// The map-dependent inputs of graph hallucination (thesis §5.1.1.3 / eq. 5.13): the novelty σ
// near a predicted keyframe and the probability P(lc) of a predicted loop closure, both read
// from the occupancy map in a disc of radius neighbourhood_radius_m (thesis: 1.5 m) around the
// node, on the floor columns of that disc (one per voxel).
//
//   σ(p)      = share of the disc's columns with no observed voxel at the heights the camera
//               sees from the robot (floor_z + [0.2 m, max_height_m], above the floor
//               surface): "the percentage of unseen
//               area expected to be observed in the OG map in the node's vicinity";
//   P(lc)     = min(1, s / structure_share_for_certain), s = share of the columns around the
//               midpoint of the two keyframes (the overlapped region) holding an observed
//               occupied voxel in the same height band: "dependent on the amount of structured
//               space around the overlapped region (occupied cells in the OG in the same
//               neighbourhood in which σ was evaluated)". An empty room gives no features to
//               register, a furnished one does.
#include "dsgx/places/voxel_map.h"
#include "dsgx/spectral/hallucination.h"

namespace dsgx::planner {

struct NeighbourhoodStats {
  double unobserved_share = 0.0;  // columns with no observed voxel in the band
  double occupied_share = 0.0;    // columns with an observed occupied voxel in the band
  std::size_t columns = 0;
};

// Columns of the disc (centre xy, radius) over the height band [z_lo_m, z_hi_m].
NeighbourhoodStats neighbourhoodStats(const places::VoxelMap& map, const Eigen::Vector2d& xy,
                                      double radius_m, double z_lo_m, double z_hi_m);

// The callbacks for spectral::hallucinate. `map` must outlive them.
spectral::NoveltyFunction noveltyFromMap(const places::VoxelMap& map,
                                         const spectral::HallucinationConfig& config,
                                         double floor_z_m, double max_height_m);
spectral::LoopProbabilityFunction loopProbabilityFromMap(
    const places::VoxelMap& map, const spectral::HallucinationConfig& config, double floor_z_m,
    double max_height_m);

}  // namespace dsgx::planner
