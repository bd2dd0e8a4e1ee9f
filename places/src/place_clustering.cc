// Greedy GVD clustering behind the places layer (see place_extractor.h).
#include "place_clustering.h"

#include <algorithm>
#include <deque>
#include <unordered_map>

namespace dsgx::places::place_detail {

namespace {

bool seedsFirst(const Candidate& a, const Candidate& b) {
  if (a.num_basis_points != b.num_basis_points) return a.num_basis_points > b.num_basis_points;
  if (a.distance_m != b.distance_m) return a.distance_m > b.distance_m;
  return a.index < b.index;
}

}  // namespace

std::vector<Cluster> clusterCandidates(std::vector<Candidate>& candidates, double compression_m) {
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.index < b.index; });
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [](const Candidate& a, const Candidate& b) { return a.index == b.index; }),
                   candidates.end());
  std::sort(candidates.begin(), candidates.end(), seedsFirst);

  std::unordered_map<GlobalIndex, std::size_t, GlobalIndexHash> at;
  at.reserve(candidates.size() * 2);
  for (std::size_t i = 0; i < candidates.size(); ++i) at.emplace(candidates[i].index, i);

  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> owner(candidates.size(), kNone);
  std::vector<Cluster> clusters;
  const double limit2 = compression_m * compression_m;
  std::deque<std::size_t> frontier;
  for (std::size_t s = 0; s < candidates.size(); ++s) {
    if (owner[s] != kNone) continue;
    const std::size_t id = clusters.size();
    Cluster c;
    c.seed = s;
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
            const auto it = at.find(GlobalIndex(g.x + dx, g.y + dy, g.z + dz));
            if (it == at.end() || owner[it->second] != kNone) continue;
            if ((candidates[it->second].position_m - seed_p).squaredNorm() > limit2) continue;
            owner[it->second] = id;
            frontier.push_back(it->second);
          }
    }
    clusters.push_back(std::move(c));
  }
  return clusters;
}

}  // namespace dsgx::places::place_detail
