#include "dsgx/objects/euclidean_clustering.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace dsgx::objects {
namespace {

// Union-find with path halving; the root of a set is its smallest element index.
struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[b] = a;
  }
};

}  // namespace

std::vector<places::GlobalIndex> neighbourOffsets(double tolerance_m, double voxel_size_m) {
  const double r = tolerance_m / voxel_size_m;
  const int n = static_cast<int>(std::floor(r + 1e-9));
  const double r2 = r * r + 1e-9;
  std::vector<places::GlobalIndex> out;
  for (int x = -n; x <= n; ++x)
    for (int y = -n; y <= n; ++y)
      for (int z = -n; z <= n; ++z)
        if ((x || y || z) && x * x + y * y + z * z <= r2) out.emplace_back(x, y, z);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::vector<places::GlobalIndex>> euclideanClusters(
    std::vector<places::GlobalIndex> voxels, double tolerance_m, double voxel_size_m) {
  std::sort(voxels.begin(), voxels.end());
  voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());
  std::unordered_map<places::GlobalIndex, std::size_t, places::GlobalIndexHash> position;
  position.reserve(voxels.size() * 2);
  for (std::size_t i = 0; i < voxels.size(); ++i) position.emplace(voxels[i], i);

  // Half of the symmetric offsets suffice: each link is found from its smaller end.
  std::vector<places::GlobalIndex> forward;
  for (const auto& d : neighbourOffsets(tolerance_m, voxel_size_m))
    if (places::GlobalIndex(0, 0, 0) < d) forward.push_back(d);

  DisjointSets sets(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i)
    for (const auto& d : forward) {
      const auto it = position.find(voxels[i] + d);
      if (it != position.end()) sets.unite(i, it->second);
    }

  // Roots are the smallest members and voxels are sorted: clusters come out in order.
  std::vector<std::vector<places::GlobalIndex>> clusters;
  std::unordered_map<std::size_t, std::size_t> cluster_of_root;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const std::size_t root = sets.find(i);
    auto [it, inserted] = cluster_of_root.emplace(root, clusters.size());
    if (inserted) clusters.emplace_back();
    clusters[it->second].push_back(voxels[i]);
  }
  return clusters;
}

}  // namespace dsgx::objects
