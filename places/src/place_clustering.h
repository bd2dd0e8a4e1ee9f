#pragma once
// Internal to the place extractor: greedy clustering of GVD voxels along the GVD, recording
// which clusters touch each other and which touch voxels of places outside the region.
#include <cstddef>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/node_symbol.h"
#include "dsgx/places/index.h"
#include "place_grid.h"

namespace dsgx::places::place_detail {

// A GVD voxel that may become part of a place.
struct Candidate {
  GlobalIndex index;
  Eigen::Vector3d position_m;  // voxel centre [m]
  double distance_m = 0.0;     // ESDF distance [m]
  int num_basis_points = 0;
};

// One cluster: indices into the (sorted) candidate vector; `seed` is members.front(). `node` is
// the member the place node stands at: the seed, unless the position hysteresis keeps the
// place at its previous voxel (place_extractor.cc).
struct Cluster {
  std::size_t seed = 0;
  std::size_t node = 0;
  std::vector<std::size_t> members;
};

struct Clustering {
  std::vector<Cluster> clusters;  // in seed order
  // Clusters with 26-adjacent voxels: (smaller, larger), sorted, unique.
  std::vector<std::pair<std::size_t, std::size_t>> adjacent;
  // (cluster, place) where a cluster voxel is 26-adjacent to a voxel `labels` gives to a place
  // not in `excluded`; sorted, unique.
  std::vector<std::pair<std::size_t, dsg::NodeId>> touching;
};

// Sorts `candidates` in seed order — basis points desc, distance desc, index asc — (and drops
// duplicate indices), then clusters them: the first unassigned candidate seeds a cluster that
// grows through 26-connected unassigned candidates lying within compression_m of the seed.
// Every candidate ends in exactly one cluster.
Clustering clusterCandidates(std::vector<Candidate>& candidates, double compression_m,
                             int voxels_per_side, const VoxelGrid<dsg::NodeId>& labels,
                             const std::unordered_set<dsg::NodeId>& excluded);

}  // namespace dsgx::places::place_detail
