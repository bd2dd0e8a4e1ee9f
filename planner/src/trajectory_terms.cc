#include "dsgx/planner/trajectory_terms.h"

#include <algorithm>
#include <cmath>

namespace dsgx::planner {
namespace {

// The band starts above the floor surface so that the floor itself is neither "structure" nor
// needed to call a column seen [m].
constexpr double kAboveFloorM = 0.2;

}  // namespace

NeighbourhoodStats neighbourhoodStats(const places::VoxelMap& map, const Eigen::Vector2d& xy,
                                      double radius_m, double z_lo_m, double z_hi_m) {
  const places::GridGeometry& g = map.geometry();
  const double v = g.voxel_size_m;
  const auto& layer = map.occupancy();
  const int r = static_cast<int>(std::ceil(radius_m / v));
  const places::GlobalIndex c = g.globalIndexOf({xy.x(), xy.y(), z_lo_m});
  const int z0 = static_cast<int>(std::floor(z_lo_m / v));
  const int z1 = static_cast<int>(std::floor(z_hi_m / v));
  std::size_t columns = 0, unobserved = 0, occupied = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const Eigen::Vector3d centre = g.centerOf({c.x + dx, c.y + dy, z0});
      if ((centre.head<2>() - xy).norm() > radius_m) continue;
      ++columns;
      bool seen = false, hit = false;
      for (int z = z0; z <= z1 && !hit; ++z) {
        const places::OccupancyVoxel* vox = layer.findVoxel({c.x + dx, c.y + dy, z});
        if (vox == nullptr || !vox->observed) continue;
        seen = true;
        hit = vox->log_odds > 0.0f;
      }
      unobserved += seen ? 0 : 1;
      occupied += hit ? 1 : 0;
    }
  NeighbourhoodStats s;
  s.columns = columns;
  if (columns > 0) {
    s.unobserved_share = static_cast<double>(unobserved) / static_cast<double>(columns);
    s.occupied_share = static_cast<double>(occupied) / static_cast<double>(columns);
  }
  return s;
}

spectral::NoveltyFunction noveltyFromMap(const places::VoxelMap& map,
                                         const spectral::HallucinationConfig& config,
                                         double floor_z_m, double max_height_m) {
  return [&map, radius = config.neighbourhood_radius_m, floor_z_m,
          max_height_m](const spectral::Pose2& p) {
    return neighbourhoodStats(map, p.xy, radius, floor_z_m + kAboveFloorM, floor_z_m + max_height_m)
        .unobserved_share;
  };
}

spectral::LoopProbabilityFunction loopProbabilityFromMap(
    const places::VoxelMap& map, const spectral::HallucinationConfig& config, double floor_z_m,
    double max_height_m) {
  return [&map, config, floor_z_m, max_height_m](const spectral::Pose2& predicted,
                                                 const spectral::Pose2& earlier) {
    const Eigen::Vector2d mid = 0.5 * (predicted.xy + earlier.xy);
    const NeighbourhoodStats s = neighbourhoodStats(
        map, mid, config.neighbourhood_radius_m, floor_z_m + kAboveFloorM, floor_z_m + max_height_m);
    return std::clamp(s.occupied_share / config.structure_share_for_certain, 0.0, 1.0);
  };
}

}  // namespace dsgx::planner
