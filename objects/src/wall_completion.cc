#include "dsgx/objects/wall_completion.h"

#include <cmath>

#include "dsgx/mesh/labels.h"

namespace dsgx::objects {

namespace {

enum class Cell { kUnknown, kFree, kWall, kOther };

// What the map holds at `p`: observed free space (TSDF beyond the surface band), a wall's
// surface (structure other than floor and ceiling), anything else.
// `distance_m` receives the voxel's TSDF distance.
Cell classify(const places::VoxelMap& map, const Eigen::Vector3d& p, float& distance_m) {
  const places::GridGeometry& g = map.geometry();
  const places::GlobalIndex i = g.globalIndexOf(p);
  const auto* t = map.tsdf().findVoxel(i);
  if (!t || !(t->weight > 0.0f)) return Cell::kUnknown;
  distance_m = t->distance_m;
  const double band = g.voxel_size_m;
  if (t->distance_m > 1.5 * band) return Cell::kFree;
  if (std::abs(t->distance_m) >= band) return Cell::kOther;
  const auto* s = map.semantics().findVoxel(i);
  if (!s) return Cell::kOther;
  const std::uint16_t c = map.semanticModel().mapClass(*s);
  if (c == places::SemanticVoxel::kNoClass || !mesh::isStructure(mesh::ClassId{c})) return Cell::kOther;
  const std::string_view name = mesh::className(mesh::ClassId{c});
  return name == "floor" || name == "ceiling" ? Cell::kOther : Cell::kWall;
}

// The distance [m] from the face of `box` with outward normal `n` (axis a) to the wall
// behind it, or nullopt (free space first, or no wall within range).
std::optional<double> wallBehind(const mesh::OrientedBox& box, int a, int b, int up, double side,
                                 const places::VoxelMap& map, const WallCompletion& c) {
  const double v = map.geometry().voxel_size_m;
  const Eigen::Vector3d n = side * box.rotation.col(a);
  const Eigen::Vector3d lateral = box.rotation.col(b), vertical = box.rotation.col(up);
  const double hb = box.half_extents_m[b], hz = box.half_extents_m[up];
  // Samples clear of the floor, the top and the sides: the box encloses the voxel cubes, the
  // surface lies within its outer voxel layer.
  const double z_lo = -hz + 1.5 * v, z_hi = hz - 1.5 * v;
  const Eigen::Vector3d face = box.center + n * box.half_extents_m[a];
  const int steps = static_cast<int>(std::floor(c.max_extension_m / v + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d slice = face + n * ((k - 0.5) * v);
    int free = 0, behind = 0, walls = 0;
    double wall_offset_sum = 0.0;
    for (double z = std::min(z_lo, 0.0); z <= std::max(z_hi, 0.0) + 1e-9; z += v)
      for (double l = -hb - c.lateral_margin_m; l <= hb + c.lateral_margin_m + 1e-9; l += v) {
        const Eigen::Vector3d p = slice + lateral * l + vertical * z;
        float distance_m = 0.0f;
        const Cell cell = classify(map, p, distance_m);
        const bool behind_face = std::abs(l) <= hb - 1.5 * v;
        if (behind_face) ++behind;
        if (behind_face && cell == Cell::kFree) ++free;
        if (cell != Cell::kWall) continue;
        // The wall's surface: the voxel centre's offset from the face plus its TSDF distance
        // (positive on the near side of the surface).
        const Eigen::Vector3d centre = map.geometry().centerOf(map.geometry().globalIndexOf(p));
        wall_offset_sum += n.dot(centre - face) + distance_m;
        ++walls;
      }
    if (free > c.max_free_fraction * behind) return std::nullopt;
    if (walls >= c.min_wall_voxels) return std::max(0.0, wall_offset_sum / walls);
  }
  return std::nullopt;
}

}  // namespace

std::optional<Eigen::Vector3d> wallExtension(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                             const WallCompletion& c) {
  if (c.max_extension_m <= 0.0) return std::nullopt;
  int up = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(box.rotation.col(a).z()) > std::abs(box.rotation.col(up).z())) up = a;
  if (std::abs(box.rotation.col(up).z()) < 0.9) return std::nullopt;  // not upright
  std::optional<Eigen::Vector3d> best;
  for (int a = 0; a < 3; ++a) {
    if (a == up) continue;
    const int b = 3 - a - up;
    for (const double side : {-1.0, 1.0}) {
      const auto d = wallBehind(box, a, b, up, side, map, c);
      if (!d || *d < map.geometry().voxel_size_m / 2) continue;
      const Eigen::Vector3d e = side * box.rotation.col(a) * *d;
      if (!best || e.norm() < best->norm()) best = e;
    }
  }
  return best;
}

mesh::OrientedBox extendBox(const mesh::OrientedBox& box, const Eigen::Vector3d& extension) {
  const double length = extension.norm();
  if (length == 0.0) return box;
  int a = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(box.rotation.col(i).dot(extension)) > std::abs(box.rotation.col(a).dot(extension))) a = i;
  mesh::OrientedBox out = box;
  out.half_extents_m[a] += length / 2;
  out.center += extension / 2;
  return out;
}

}  // namespace dsgx::objects
