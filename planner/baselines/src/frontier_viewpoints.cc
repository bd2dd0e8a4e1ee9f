#include "dsgx/baselines/frontier_viewpoints.h"

#include <cmath>
#include <random>

namespace dsgx::baselines {

using places::GlobalIndex;

std::optional<ClusterViewpoint> bestViewpoint(const places::FrontierCluster& cluster,
                                              const places::VoxelMap& map,
                                              BaselineNavigation& navigation,
                                              const planner::ViewpointConfig& camera,
                                              const FrontierViewConfig& config, double floor_z_m,
                                              std::uint64_t salt) {
  if (cluster.voxels.empty()) return std::nullopt;
  const GlobalIndex first = cluster.voxels.front();
  std::seed_seq seq{static_cast<std::uint32_t>(config.seed), static_cast<std::uint32_t>(config.seed >> 32),
                    static_cast<std::uint32_t>(salt), static_cast<std::uint32_t>(salt >> 32),
                    static_cast<std::uint32_t>(first.x), static_cast<std::uint32_t>(first.y),
                    static_cast<std::uint32_t>(first.z)};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const std::vector<GlobalIndex> scored = subsample(cluster.voxels, config.max_scored_voxels);
  const Eigen::Vector2d c = cluster.centroid.head<2>();
  std::optional<ClusterViewpoint> best;
  for (const double r : config.ring_radii_m) {
    const double phi = phase(rng);
    for (int k = 0; k < config.samples_per_ring; ++k) {
      const double a = phi + 2.0 * M_PI * k / config.samples_per_ring;
      const Eigen::Vector2d xy = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (!navigation.acceptable(xy, floor_z_m)) continue;
      planner::Pose2 pose{xy, std::atan2(c.y() - xy.y(), c.x() - xy.x())};
      std::vector<GlobalIndex> seen = visibleVoxels(map, camera, pose, floor_z_m, scored);
      if (static_cast<int>(seen.size()) < config.min_visible_voxels) continue;
      if (best && seen.size() <= best->visible) continue;
      ClusterViewpoint v;
      v.pose = pose;
      v.visible = seen.size();
      v.gain = static_cast<double>(seen.size()) * static_cast<double>(cluster.voxels.size()) /
               static_cast<double>(scored.size());
      v.seen = std::move(seen);
      best = std::move(v);
    }
  }
  return best;
}

}  // namespace dsgx::baselines
