// Greedy GVD clustering behind the places layer (see place_extractor.h).
#include "place_clustering.h"

#include <algorithm>
#include <cstdint>
#include <deque>

namespace dsgx::places::place_detail {

namespace {

bool seedsFirst(const Candidate& a, const Candidate& b) {
  if (a.num_basis_points != b.num_basis_points) return a.num_basis_points > b.num_basis_points;
  if (a.distance_m != b.distance_m) return a.distance_m > b.distance_m;
  return a.index < b.index;
}

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

Clustering clusterCandidates(std::vector<Candidate>& candidates, double compression_m,
                             int voxels_per_side, const VoxelGrid<dsg::NodeId>& labels,
                             const std::unordered_set<dsg::NodeId>& excluded) {
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.index < b.index; });
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [](const Candidate& a, const Candidate& b) { return a.index == b.index; }),
                   candidates.end());
  std::sort(candidates.begin(), candidates.end(), seedsFirst);

  VoxelGrid<std::int32_t> at(voxels_per_side, -1);  // candidate index per voxel
  for (std::size_t i = 0; i < candidates.size(); ++i)
    at.at(candidates[i].index) = static_cast<std::int32_t>(i);

  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> owner(candidates.size(), kNone);
  Clustering out;
  const double limit2 = compression_m * compression_m;
  std::deque<std::size_t> frontier;
  for (std::size_t s = 0; s < candidates.size(); ++s) {
    if (owner[s] != kNone) continue;
    const std::size_t id = out.clusters.size();
    Cluster c;
    c.seed = s;
    c.node = s;
    owner[s] = id;
    frontier.assign(1, s);
    const Eigen::Vector3d& seed_p = candidates[s].position_m;
    while (!frontier.empty()) {
      const std::size_t i = frontier.front();
      frontier.pop_front();
      c.members.push_back(i);
      const GlobalIndex g = candidates[i].index;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const GlobalIndex n(g.x + dx, g.y + dy, g.z + dz);
            const std::int32_t j = at.get(n);
            if (j < 0) {
              const dsg::NodeId place = labels.get(n);
              if (place != 0 && !excluded.count(place)) out.touching.emplace_back(id, place);
              continue;
            }
            const auto k = static_cast<std::size_t>(j);
            if (owner[k] != kNone) {  // an earlier cluster: they touch (later ones see us)
              if (owner[k] != id) out.adjacent.emplace_back(owner[k], id);
              continue;
            }
            if ((candidates[k].position_m - seed_p).squaredNorm() > limit2) continue;
            owner[k] = id;
            frontier.push_back(k);
          }
    }
    out.clusters.push_back(std::move(c));
  }
  sortUnique(out.adjacent);
  sortUnique(out.touching);
  return out;
}

}  // namespace dsgx::places::place_detail
