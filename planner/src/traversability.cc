#include "dsgx/planner/traversability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dsgx::planner {

EsdfClearance::EsdfClearance(const places::Layer<places::EsdfVoxel>& esdf, ClearanceConfig config)
    : esdf_(esdf), config_(config) {
  config::validateConfig(config_, "clearance");
  if (config_.min_height_m > config_.max_height_m)
    throw InputError("config key 'clearance.min_height_m': value " +
                     std::to_string(config_.min_height_m) + " is above clearance.max_height_m");
}

std::pair<int, int> EsdfClearance::columnRange(double voxel_m, double floor_z_m) const {
  // Voxel k spans [k, k + 1) * voxel_m; its centre must lie within the checked heights. (Not
  // floor(height / voxel): 0.3 / 0.1 is 2.999..., which put the voxel 0.2-0.3 m above the floor
  // in the column, and with it the floor itself, seen at grazing angles as closer than it is.)
  const double lo = (floor_z_m + config_.min_height_m) / voxel_m - 0.5;
  const double hi = (floor_z_m + config_.max_height_m) / voxel_m - 0.5;
  constexpr double kEps = 1e-6;
  return {static_cast<int>(std::ceil(lo - kEps)), static_cast<int>(std::floor(hi + kEps))};
}

double EsdfClearance::clearance(const Eigen::Vector2d& xy, double floor_z_m) const {
  const places::GridGeometry& g = esdf_.geometry();
  const auto [k0, k1] = columnRange(g.voxel_size_m, floor_z_m);
  const places::GlobalIndex base = g.globalIndexOf({xy.x(), xy.y(), 0.0});
  double out = std::numeric_limits<double>::infinity();
  for (int k = k0; k <= k1; ++k) {
    const places::EsdfVoxel* v = esdf_.findVoxel({base.x, base.y, k});
    if (!v || !v->observed || v->inside || v->fixed) return -std::numeric_limits<double>::infinity();
    out = std::min(out, static_cast<double>(v->distance_m));
  }
  return out;
}

bool EsdfClearance::isFree(const Eigen::Vector2d& xy, double floor_z_m) const {
  return clearance(xy, floor_z_m) >= config_.robot_radius_m + config_.margin_m;
}

bool EsdfClearance::isFreeOrUnknown(const Eigen::Vector2d& xy, double floor_z_m) const {
  return observedClearance(xy, floor_z_m) >= config_.robot_radius_m + config_.margin_m;
}

double EsdfClearance::observedClearance(const Eigen::Vector2d& xy, double floor_z_m) const {
  const places::GridGeometry& g = esdf_.geometry();
  const auto [k0, k1] = columnRange(g.voxel_size_m, floor_z_m);
  const places::GlobalIndex base = g.globalIndexOf({xy.x(), xy.y(), 0.0});
  double out = std::numeric_limits<double>::infinity();
  for (int k = k0; k <= k1; ++k) {
    const places::EsdfVoxel* v = esdf_.findVoxel({base.x, base.y, k});
    if (!v || !v->observed) continue;
    if (v->inside) return -std::numeric_limits<double>::infinity();
    out = std::min(out, v->fixed ? 0.0 : static_cast<double>(v->distance_m));
  }
  return out;
}

bool EsdfClearance::isSegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  double floor_z_m) const {
  const double step = 0.5 * voxelSizeM();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = 0; i <= n; ++i)
    if (!isFree(a + (b - a) * (static_cast<double>(i) / n), floor_z_m)) return false;
  return true;
}

}  // namespace dsgx::planner
