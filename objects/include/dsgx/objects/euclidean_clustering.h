#pragma once
// Euclidean clustering of voxels (PCL's EuclideanClusterExtraction, on a voxel grid): two
// voxels are linked when their centres are at most `tolerance_m` apart, and a cluster is a
// connected component of that relation. On a grid the neighbours within the tolerance are a
// fixed set of index offsets, so each voxel is linked through a hash lookup per offset rather
// than a radius search: O(n * offsets).
#include <vector>

#include "dsgx/places/index.h"

namespace dsgx::objects {

// Non-zero offsets d with |d| * voxel_size_m <= tolerance_m, sorted (lexicographic).
std::vector<places::GlobalIndex> neighbourOffsets(double tolerance_m, double voxel_size_m);

// Connected components of `voxels` (duplicates ignored). Each cluster is sorted; clusters are
// ordered by their smallest voxel, so the result does not depend on the input order.
std::vector<std::vector<places::GlobalIndex>> euclideanClusters(
    std::vector<places::GlobalIndex> voxels, double tolerance_m, double voxel_size_m);

}  // namespace dsgx::objects
