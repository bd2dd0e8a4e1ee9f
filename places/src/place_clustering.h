#pragma once
// Internal to the place extractor: greedy clustering of GVD voxels along the GVD.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "dsgx/places/index.h"

namespace dsgx::places::place_detail {

// A GVD voxel that may become part of a place.
struct Candidate {
  GlobalIndex index;
  Eigen::Vector3d position_m;  // voxel centre [m]
  double distance_m = 0.0;     // ESDF distance [m]
  int num_basis_points = 0;
};

// One cluster: indices into the (sorted) candidate vector; `seed` is members.front().
struct Cluster {
  std::size_t seed = 0;
  std::vector<std::size_t> members;
};

// Sorts `candidates` in seed order — basis points desc, distance desc, index asc — (and drops
// duplicate indices), then clusters them: the first unassigned candidate seeds a cluster that
// grows through 26-connected unassigned candidates lying within compression_m of the seed.
// Clusters come in seed order; every candidate is in exactly one.
std::vector<Cluster> clusterCandidates(std::vector<Candidate>& candidates, double compression_m);

}  // namespace dsgx::places::place_detail
