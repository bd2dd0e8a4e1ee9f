#pragma once
// Internal to the place extractor: the support test of a place. A place is where the robot can
// be, so it needs observed ground under it: some voxel of its cluster must have an observed
// surface (a site or an inside voxel) straight below it within max_drop_voxels. Unknown voxels
// on the way down are skipped — the camera rides at 1 m and pitches down, so much of the air
// under the GVD is never crossed by a ray while the floor under it is seen — and the test asks
// any voxel of the cluster, because the floor of a doorway the robot only drove through is
// often never seen while the floor either side of it is. Free space seen through a window or
// over a parapet has no observed ground below at all (the rays that would have hit it found
// nothing, or it was never in view), so the GVD that grows out there gives no place.
//
// The floor the robot stood on counts as observed (`footprint`: floor voxels under the robot's
// disk along its trajectory). A ground robot is proof of the floor under it, and that floor is
// exactly what its camera never sees: mounted at camera height and pitched down, the camera
// sees the floor only from a metre or more ahead, so without it the places the robot stands in
// had no support while exploring.
#include <cmath>
#include <unordered_set>
#include <vector>

#include "dsgx/places/index.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"
#include "place_clustering.h"

namespace dsgx::places::place_detail {

// max_support_drop_m in voxels (rounded up).
inline int supportDropVoxels(double max_drop_m, double voxel_size_m) {
  return static_cast<int>(std::ceil(max_drop_m / voxel_size_m - 1e-9));
}

using Footprint = std::unordered_set<GlobalIndex, GlobalIndexHash>;

// True when one of the max_drop_voxels voxels straight below g is an observed site or inside
// voxel, or a footprint voxel. max_drop_voxels <= 0: always true (the test is off).
inline bool hasSupport(const Layer<EsdfVoxel>& esdf, const Footprint& footprint,
                       const GlobalIndex& g, int max_drop_voxels) {
  if (max_drop_voxels <= 0) return true;
  for (int k = 1; k <= max_drop_voxels; ++k) {
    const GlobalIndex below(g.x, g.y, g.z - k);
    const EsdfVoxel* v = esdf.findVoxel(below);
    if (v && v->observed && (v->fixed || v->inside)) return true;
    if (!footprint.empty() && footprint.count(below)) return true;
  }
  return false;
}

// True when some member of the cluster has support (members in cluster order: the seed first).
inline bool clusterHasSupport(const Layer<EsdfVoxel>& esdf, const Footprint& footprint,
                              const std::vector<Candidate>& candidates, const Cluster& cluster,
                              int max_drop_voxels) {
  for (const std::size_t i : cluster.members)
    if (hasSupport(esdf, footprint, candidates[i].index, max_drop_voxels)) return true;
  return false;
}

}  // namespace dsgx::places::place_detail
