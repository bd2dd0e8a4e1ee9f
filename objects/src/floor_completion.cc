#include "dsgx/objects/floor_completion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dsgx/mesh/labels.h"

namespace dsgx::objects {

namespace {

enum class Cell { kHidden, kFree, kFloor, kOther };

// Whether a 6-neighbour of voxel `i` was observed with the other sign of `distance_m` (a zero
// crossing: the projective TSDF of a surface seen at a grazing angle exceeds the band on both
// sides, as surface_voxels.h also counts).
bool besideCrossing(const places::VoxelMap& map, const places::GlobalIndex& i, float distance_m) {
  static const int kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& s : kSteps) {
    const auto* n = map.tsdf().findVoxel(places::GlobalIndex(i.x + s[0], i.y + s[1], i.z + s[2]));
    if (n && n->weight > 0.0f && (n->distance_m > 0.0f) != (distance_m > 0.0f)) return true;
  }
  return false;
}

// What the map holds at `p`: never observed or behind a surface (hidden), observed free space
// (TSDF beyond 1.5 voxels), a floor surface, any other surface (|TSDF| within a voxel or a zero
// crossing when `crossings`, labelled). `distance_m` receives the TSDF distance of a floor
// surface.
Cell classify(const places::VoxelMap& map, const Eigen::Vector3d& p, float& distance_m,
              bool crossings = false) {
  const places::GridGeometry& g = map.geometry();
  const places::GlobalIndex i = g.globalIndexOf(p);
  const auto* t = map.tsdf().findVoxel(i);
  if (!t || !(t->weight > 0.0f)) return Cell::kHidden;
  const double band = g.voxel_size_m;
  if (t->distance_m > 1.5 * band) return Cell::kFree;
  // Off the band and not at a crossing: behind a surface, or near one without evidence.
  if (std::abs(t->distance_m) >= band && !(crossings && besideCrossing(map, i, t->distance_m)))
    return Cell::kHidden;
  const auto* s = map.semantics().findVoxel(i);
  const std::uint16_t c = s ? map.semanticModel().mapClass(*s) : places::SemanticVoxel::kNoClass;
  if (c == places::SemanticVoxel::kNoClass) return Cell::kHidden;
  distance_m = t->distance_m;
  return mesh::className(mesh::ClassId{c}) == "floor" ? Cell::kFloor : Cell::kOther;
}

int upAxis(const mesh::OrientedBox& box) {
  int up = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(box.rotation.col(a).z()) > std::abs(box.rotation.col(up).z())) up = a;
  return up;
}

// Calls f(point) for the centres of a voxel-spaced grid over the box's footprint grown by
// `margin_m` on every side, at height z.
template <typename F>
void forFootprint(const mesh::OrientedBox& box, int up, double margin_m, double step_m, double z, F&& f) {
  const int a = (up + 1) % 3, b = (up + 2) % 3;
  const Eigen::Vector3d ua = box.rotation.col(a), ub = box.rotation.col(b);
  const double ha = box.half_extents_m[a] + margin_m, hb = box.half_extents_m[b] + margin_m;
  // Sample centres half a step inside the outline: the box encloses the voxel cubes.
  for (double s = -ha + step_m / 2; s <= ha - step_m / 2 + 1e-9; s += step_m)
    for (double t = -hb + step_m / 2; t <= hb - step_m / 2 + 1e-9; t += step_m) {
      Eigen::Vector3d p = box.center + ua * s + ub * t;
      p.z() = z;
      f(p);
    }
}

double bottomOf(const mesh::OrientedBox& box, int up) {
  return box.center.z() - box.half_extents_m[up] * std::abs(box.rotation.col(up).z());
}

}  // namespace

std::optional<double> floorHeightBelow(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                       double margin_m, double depth_m) {
  const int up = upAxis(box);
  const double v = map.geometry().voxel_size_m;
  const double bottom = bottomOf(box, up);
  std::vector<double> heights;
  for (double z = bottom + v / 2; z >= bottom - depth_m - v; z -= v)
    forFootprint(box, up, margin_m, v, z, [&](const Eigen::Vector3d& p) {
      float d = 0.0f;
      if (classify(map, p, d) != Cell::kFloor) return;
      // The surface: the voxel centre minus its TSDF distance (positive above the floor).
      heights.push_back(map.geometry().centerOf(map.geometry().globalIndexOf(p)).z() - d);
    });
  if (heights.empty()) return std::nullopt;
  auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  return *mid;
}

FloorProbe probeFloor(const mesh::OrientedBox& box, const places::VoxelMap& map,
                      const FloorCompletion& c) {
  FloorProbe probe;
  const int up = upAxis(box);
  if (std::abs(box.rotation.col(up).z()) < 0.9) return probe;  // not upright
  const double v = map.geometry().voxel_size_m;
  const double bottom = bottomOf(box, up);
  probe.floor_z_m = floorHeightBelow(box, map, c.floor_search_margin_m, c.max_extension_m);
  if (!probe.floor_z_m) return probe;
  const double floor = *probe.floor_z_m;
  probe.drop_m = bottom - floor;
  // Each footprint column from just below the box down to a voxel above the floor: observed
  // free space or another surface opens it.
  forFootprint(box, up, 0.0, v, bottom, [&](const Eigen::Vector3d& top) {
    ++probe.columns;
    for (double z = bottom - v / 2; z > floor + v; z -= v) {
      float d = 0.0f;
      const Cell cell = classify(map, {top.x(), top.y(), z}, d);
      if (cell == Cell::kFree) {
        ++probe.open_free;
        return;
      }
      if (cell == Cell::kOther) {
        ++probe.open_surface;
        return;
      }
    }
  });
  // The ring round the footprint at the bottom: the voxel layer just below the bottom and the
  // one above it (a support's top surface voxels straddle the contact).
  const double ring = c.support_ring_m;
  const int up_axis = up;
  for (const double z : {bottom - v / 2, bottom + v / 2})
    forFootprint(box, up, ring, v, z, [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d local = box.rotation.transpose() * (p - box.center);
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        if (a != up_axis && std::abs(local[a]) > box.half_extents_m[a]) inside = false;
      if (inside) return;
      ++probe.ring;
      float d = 0.0f;
      if (classify(map, p, d, true) == Cell::kOther) ++probe.ring_support;
    });
  return probe;
}

std::optional<double> floorExtension(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                     const FloorCompletion& c) {
  if (c.max_extension_m <= 0.0) return std::nullopt;
  const FloorProbe p = probeFloor(box, map, c);
  const double v = map.geometry().voxel_size_m;
  if (p.columns == 0 || p.drop_m < 1.5 * v || p.drop_m > c.max_extension_m) return std::nullopt;
  if (p.ring > 0 && static_cast<double>(p.ring_support) >= c.max_support_fraction * p.ring)
    return std::nullopt;
  const std::size_t open = p.open_surface + (c.on_legs ? 0 : p.open_free);
  if (static_cast<double>(open) > c.max_open_fraction * p.columns)
    return std::nullopt;
  return p.drop_m;
}

}  // namespace dsgx::objects
