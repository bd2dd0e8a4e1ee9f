#include "dsgx/rooms/passage_probe.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dsgx/places/voxel_map.h"

namespace dsgx::rooms {
namespace {

// 21 bits per axis (offset so that small negative indices pack), enough for +-50 km at 5 cm.
std::uint64_t packKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return (static_cast<std::uint64_t>(i + kOffset) & kMask) |
         ((static_cast<std::uint64_t>(j + kOffset) & kMask) << 21) |
         ((static_cast<std::uint64_t>(k + kOffset) & kMask) << 42);
}

std::int64_t cell(double x, double resolution) {
  return static_cast<std::int64_t>(std::floor(x / resolution));
}

}  // namespace

MeshPassageProbe::MeshPassageProbe(const std::vector<Eigen::Vector3d>& vertices,
                                   const std::vector<std::array<std::uint32_t, 3>>& faces,
                                   double resolution_m, double z_min_m, double z_max_m)
    : resolution_m_(resolution_m) {
  for (const auto& f : faces) {
    if (f[0] >= vertices.size() || f[1] >= vertices.size() || f[2] >= vertices.size()) continue;
    const Eigen::Vector3d& a = vertices[f[0]];
    const Eigen::Vector3d& b = vertices[f[1]];
    const Eigen::Vector3d& c = vertices[f[2]];
    if (std::max({a.z(), b.z(), c.z()}) < z_min_m - resolution_m ||
        std::min({a.z(), b.z(), c.z()}) > z_max_m + resolution_m)
      continue;
    // Barycentric samples at most half a cell apart along every edge: no cell the triangle
    // crosses is skipped.
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = static_cast<int>(std::ceil(2.0 * longest / resolution_m)) + 1;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / n) +
                                  (c - a) * (static_cast<double>(j) / n);
        occupied_.insert(packKey(cell(p.x(), resolution_m), cell(p.y(), resolution_m),
                                 cell(p.z(), resolution_m)));
      }
  }
}

bool MeshPassageProbe::occupiedAt(const Eigen::Vector3d& p) const {
  return occupied_.count(packKey(cell(p.x(), resolution_m_), cell(p.y(), resolution_m_),
                                 cell(p.z(), resolution_m_))) > 0;
}

double MeshPassageProbe::castHorizontal(const Eigen::Vector3d& origin,
                                        const Eigen::Vector2d& direction,
                                        double max_range_m) const {
  const Eigen::Vector3d d(direction.x(), direction.y(), 0.0);
  const double step = 0.5 * resolution_m_;
  for (double s = 0.0; s < max_range_m; s += step)
    if (occupiedAt(origin + s * d)) return s;
  return max_range_m;
}

VoxelMapPassageProbe::VoxelMapPassageProbe(const places::VoxelMap& map)
    : map_(map), step_m_(0.5 * map.geometry().voxel_size_m) {}

double VoxelMapPassageProbe::castHorizontal(const Eigen::Vector3d& origin,
                                            const Eigen::Vector2d& direction,
                                            double max_range_m) const {
  const Eigen::Vector3d d(direction.x(), direction.y(), 0.0);
  for (double s = 0.0; s < max_range_m; s += step_m_) {
    const auto p = map_.occupancyProbabilityAt(origin + s * d);
    if (!p || *p > 0.5) return s;
  }
  return max_range_m;
}

bool isOpenPassage(const PassageProbe& probe, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double floor_z_m, const RoomsConfig& config) {
  constexpr double kSampleSpacingM = 0.1;
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>();
  const int samples =
      std::max(1, static_cast<int>(std::ceil((b2 - a2).norm() / kSampleSpacingM)));
  const double width = config.max_door_width_m;
  for (double h = config.door_probe_min_height_m; h <= config.door_probe_max_height_m + 1e-9;
       h += config.door_probe_step_m) {
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector2d q = a2 + (b2 - a2) * (static_cast<double>(s) / samples);
      const Eigen::Vector3d origin(q.x(), q.y(), floor_z_m + h);
      for (int k = 0; k < kProbeDirections; ++k) {
        const double theta = std::numbers::pi * k / kProbeDirections;
        const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
        const double forward = probe.castHorizontal(origin, u, width);
        if (forward >= width) continue;
        if (forward + probe.castHorizontal(origin, -u, width - forward) < width) return false;
      }
    }
    if (config.door_probe_step_m <= 0.0) break;
  }
  return true;
}

}  // namespace dsgx::rooms
