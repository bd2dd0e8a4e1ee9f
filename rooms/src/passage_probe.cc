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

// The horizontal probe direction k of 2 kProbeDirections (angle pi k / kProbeDirections).
Eigen::Vector3d direction(std::size_t k) {
  const double theta = std::numbers::pi * static_cast<double>(k) / kProbeDirections;
  return {std::cos(theta), std::sin(theta), 0.0};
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

ProbeRay MeshPassageProbe::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double max_range_m) const {
  const double step = 0.5 * resolution_m_;
  for (double s = 0.0; s < max_range_m; s += step)
    if (occupiedAt(origin + s * direction)) return {s, RayStop::kSurface};
  return {max_range_m, RayStop::kRange};
}

VoxelMapPassageProbe::VoxelMapPassageProbe(const places::VoxelMap& map)
    : map_(map), step_m_(0.5 * map.geometry().voxel_size_m) {}

ProbeRay VoxelMapPassageProbe::cast(const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d& direction, double max_range_m) const {
  for (double s = 0.0; s < max_range_m; s += step_m_) {
    const auto p = map_.occupancyProbabilityAt(origin + s * direction);
    if (!p) return {s, RayStop::kUnobserved};
    if (*p > 0.5) return {s, RayStop::kSurface};
  }
  return {max_range_m, RayStop::kRange};
}

namespace {

// Grid points (spacing_m) within radius_m of the segment a-b in the plane, nearest to the segment
// first (ties in grid order: deterministic).
std::vector<Eigen::Vector2d> samplesNear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                         double radius_m, double spacing_m) {
  const Eigen::Vector2d lo = a.cwiseMin(b).array() - radius_m;
  const Eigen::Vector2d hi = a.cwiseMax(b).array() + radius_m;
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  std::vector<std::pair<double, Eigen::Vector2d>> out;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing_m));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / spacing_m));
  for (int iy = 0; iy <= ny; ++iy)
    for (int ix = 0; ix <= nx; ++ix) {
      const Eigen::Vector2d q = lo + spacing_m * Eigen::Vector2d(ix, iy);
      const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (q - (a + t * ab)).norm();
      if (d <= radius_m) out.emplace_back(d, q);
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Eigen::Vector2d> points;
  points.reserve(out.size());
  for (const auto& [d, q] : out) points.push_back(q);
  return points;
}

// Whether the segments p0-p1 and q0-q1 (in the plane) cross or touch; collinear ones do not
// (a chord along the edge does not cross it; on the 5 cm grid that happens exactly).
bool segmentsCross(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
                   const Eigen::Vector2d& q1) {
  auto side = [](const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& p) {
    const double c = u.x() * (p.y() - o.y()) - u.y() * (p.x() - o.x());
    return (c > 0.0) - (c < 0.0);
  };
  const Eigen::Vector2d u = p1 - p0, v = q1 - q0;
  const int s0 = side(p0, u, q0), s1 = side(p0, u, q1);
  if (s0 == 0 && s1 == 0) return false;
  return s0 * s1 <= 0 && side(q0, v, p0) * side(q0, v, p1) <= 0;
}

// Calls visit(origin, rays) at every probed point of the passage a-b (nearest the segment
// first, each height; rays[k] along angle pi k / kProbeDirections, the chord k is rays[k] +
// rays[k + kProbeDirections]) that is at least door_probe_clearance_m from every observed
// surface, until visit returns true; returns whether it did. `visited` counts the points
// visited. Unobserved space within the clearance does not skip a point: it is no evidence of a
// surface the point grazes, and its short rays are what make an unobserved passage narrow.
using Rays = std::array<ProbeRay, 2 * kProbeDirections>;
template <class Visit>
bool anyProbePoint(const PassageProbe& probe, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double floor_z_m, const RoomsConfig& config, std::size_t& visited,
                   Visit&& visit) {
  // Half a wall's thickness: a point inside every doorway's opening is sampled.
  constexpr double kSampleSpacingM = 0.05;
  std::vector<double> heights;
  for (double h = config.door_probe_min_height_m; h <= config.door_probe_max_height_m + 1e-9;
       h += config.door_probe_step_m)
    heights.push_back(floor_z_m + h);
  Rays ray{};
  for (const Eigen::Vector2d& q :
       samplesNear(a.head<2>(), b.head<2>(), config.door_search_radius_m, kSampleSpacingM))
    for (double z : heights) {
      const Eigen::Vector3d origin(q.x(), q.y(), z);
      double nearest_surface = config.max_door_width_m;
      for (std::size_t k = 0; k < ray.size(); ++k) {
        ray[k] = probe.cast(origin, direction(k), config.max_door_width_m);
        if (ray[k].stop == RayStop::kSurface)
          nearest_surface = std::min(nearest_surface, ray[k].distance_m);
      }
      // A point a robot could not pass (beside a wall, on furniture) is no doorway's middle:
      // its chords along the surface it touches are no evidence.
      if (nearest_surface < config.door_probe_clearance_m) continue;
      ++visited;
      if (visit(origin, ray)) return true;
    }
  return false;
}

}  // namespace

bool isOpenPassage(const PassageProbe& probe, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double floor_z_m, const RoomsConfig& config) {
  const double width = config.max_door_width_m;
  std::size_t visited = 0;
  const bool narrow = anyProbePoint(probe, a, b, floor_z_m, config, visited,
                                    [&](const Eigen::Vector3d&, const Rays& ray) {
                                      for (std::size_t k = 0; k < kProbeDirections; ++k)
                                        if (ray[k].distance_m +
                                                ray[k + kProbeDirections].distance_m <
                                            width)
                                          return true;
                                      return false;
                                    });
  // Open only on evidence: a passage with no point clear of its surfaces (one the robot
  // squeezes through) keeps the clearance-only rule, as an unobserved one does.
  return !narrow && visited > 0;
}

bool isConfirmedDoorway(const PassageProbe& probe, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double floor_z_m, const RoomsConfig& config) {
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>();
  const Eigen::Vector2d ab = b2 - a2;
  if (ab.norm() <= 0.0) return false;
  const Eigen::Vector2d reach = config.door_search_radius_m * ab.normalized();
  const Eigen::Vector2d edge0 = a2 - reach, edge1 = b2 + reach;
  const double width = config.max_door_width_m;
  std::size_t visited = 0;
  return anyProbePoint(
      probe, a, b, floor_z_m, config, visited,
      [&](const Eigen::Vector3d& origin, const Rays& ray) {
        bool jambs = false;
        for (std::size_t k = 0; k < kProbeDirections && !jambs; ++k) {
          const ProbeRay& fwd = ray[k];
          const ProbeRay& back = ray[k + kProbeDirections];
          if (fwd.stop != RayStop::kSurface || back.stop != RayStop::kSurface ||
              fwd.distance_m + back.distance_m >= width)
            continue;
          const Eigen::Vector2d d = direction(k).head<2>();
          jambs = segmentsCross(origin.head<2>() + fwd.distance_m * d,
                                origin.head<2>() - back.distance_m * d, edge0, edge1);
        }
        if (!jambs) return false;
        const double rise = floor_z_m + config.max_door_height_m - origin.z();
        return rise > 0.0 &&
               probe.cast(origin, Eigen::Vector3d::UnitZ(), rise).stop == RayStop::kSurface;
      });
}

}  // namespace dsgx::rooms
