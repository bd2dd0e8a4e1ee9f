#include "utility_regions.h"

#include <algorithm>
#include <cmath>

namespace dsgx::planner::detail {
namespace {

using places::BlockIndex;
using places::GridGeometry;

struct Box {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

Box boundsOf(const Sphere& s) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius_m);
  return {s.centre - r, s.centre + r};
}
Box boundsOf(const Segment& s) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius_m);
  return {s.a.cwiseMin(s.b) - r, s.a.cwiseMax(s.b) + r};
}
Box boundsOf(const Shell& s) {
  const Eigen::Vector3d t = Eigen::Vector3d::Constant(s.thickness_m);
  return {s.lo - t, s.hi + t};
}

bool contains(const Sphere& s, const Eigen::Vector3d& x) {
  return (x - s.centre).squaredNorm() <= s.radius_m * s.radius_m;
}
bool contains(const Segment& s, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (x - (s.a + t * d)).squaredNorm() <= s.radius_m * s.radius_m;
}
bool contains(const Shell& s, const Eigen::Vector3d& x) {
  const Eigen::Vector3d t = Eigen::Vector3d::Constant(s.thickness_m);
  const bool in_outer = (x.array() >= (s.lo - t).array()).all() &&
                        (x.array() <= (s.hi + t).array()).all();
  const bool in_box = (x.array() >= s.lo.array()).all() && (x.array() <= s.hi.array()).all();
  return in_outer && !in_box;
}

// Appends the voxels of `box` (centres possibly outside; a superset) whose centre `inside`
// accepts, as (block, linear) pairs.
template <class Inside>
void addVoxels(const Box& box, const GridGeometry& g, Inside&& inside,
               std::vector<std::pair<BlockIndex, std::uint32_t>>& out) {
  const Eigen::Vector3i lo = (box.lo / g.voxel_size_m).array().floor().cast<int>() - 1;
  const Eigen::Vector3i hi = (box.hi / g.voxel_size_m).array().floor().cast<int>() + 1;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const places::GlobalIndex v(x, y, z);
        if (!inside(g.centerOf(v))) continue;
        out.emplace_back(g.blockOf(v), static_cast<std::uint32_t>(g.linear(g.voxelOf(v))));
      }
}

}  // namespace

double occupancyProbability(const places::OccupancyVoxel& v) {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(v.log_odds)));
}

double VoxelInterest::entropy(const places::OccupancyVoxel* voxel, bool& of_interest) const {
  if (voxel == nullptr || !voxel->observed) {
    of_interest = true;
    return std::log(2.0);
  }
  const double p = occupancyProbability(*voxel);
  of_interest = p > free_max && p < occupied_min;
  if (!of_interest) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

std::vector<BlockVoxels> regionVoxels(const Region& region, const GridGeometry& geometry) {
  std::vector<std::pair<BlockIndex, std::uint32_t>> voxels;
  for (const Sphere& s : region.spheres)
    addVoxels(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); },
              voxels);
  for (const Segment& s : region.segments)
    if (!s.blocked)
      addVoxels(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); },
                voxels);
  for (const Shell& s : region.shells)
    addVoxels(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); },
              voxels);
  std::sort(voxels.begin(), voxels.end());
  voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());
  std::vector<BlockVoxels> out;
  for (const auto& [block, linear] : voxels) {
    if (out.empty() || !(out.back().block == block)) out.push_back({block, {}});
    out.back().linear.push_back(linear);
  }
  return out;
}

}  // namespace dsgx::planner::detail
