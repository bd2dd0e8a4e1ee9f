#include "utility_regions.h"

#include <algorithm>
#include <cmath>
#include <iterator>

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
               std::vector<VoxelRef>& out) {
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

// The same, generated in (block, linear) order: blocks in index order, then each block's part
// of the box z, y, x (increasing linear index). Each voxel is visited once, so the output is
// sorted and unique without a sort.
template <class Inside>
void addVoxelsSorted(const Box& box, const GridGeometry& g, Inside&& inside,
                     std::vector<VoxelRef>& out) {
  const Eigen::Vector3i lo = (box.lo / g.voxel_size_m).array().floor().cast<int>() - 1;
  const Eigen::Vector3i hi = (box.hi / g.voxel_size_m).array().floor().cast<int>() + 1;
  const int n = g.voxels_per_side;
  const BlockIndex blo = g.blockOf({lo.x(), lo.y(), lo.z()});
  const BlockIndex bhi = g.blockOf({hi.x(), hi.y(), hi.z()});
  for (int bx = blo.x; bx <= bhi.x; ++bx)
    for (int by = blo.y; by <= bhi.y; ++by)
      for (int bz = blo.z; bz <= bhi.z; ++bz) {
        const BlockIndex b(bx, by, bz);
        const Eigen::Vector3i b0(bx * n, by * n, bz * n);
        const Eigen::Vector3i v0 = lo.cwiseMax(b0), v1 = hi.cwiseMin(b0 + Eigen::Vector3i::Constant(n - 1));
        for (int z = v0.z(); z <= v1.z(); ++z)
          for (int y = v0.y(); y <= v1.y(); ++y)
            for (int x = v0.x(); x <= v1.x(); ++x) {
              if (!inside(g.centerOf(places::GlobalIndex(x, y, z)))) continue;
              const places::VoxelIndex v(x - b0.x(), y - b0.y(), z - b0.z());
              out.emplace_back(b, static_cast<std::uint32_t>(g.linear(v)));
            }
      }
}

// The voxels whose centre lies within the segment's radius, slab by slab along the segment's
// dominant axis: in the slab of voxel centres at c_k, only the part of the segment with
// |x_k - c_k| <= r can be near, and only voxels within r of that part's bounds are tested.
void addSegmentVoxels(const Segment& s, const GridGeometry& g,
                      std::vector<VoxelRef>& out) {
  const Eigen::Vector3d d = s.b - s.a;
  int k = 0;
  d.cwiseAbs().maxCoeff(&k);
  const auto inside = [&](const Eigen::Vector3d& c) { return contains(s, c); };
  if (d[k] == 0.0) {
    addVoxels(boundsOf(s), g, inside, out);
    return;
  }
  const double vs = g.voxel_size_m;
  const double r = s.radius_m + 1e-6 * vs;  // enumeration margin; contains() decides
  const int i_lo = static_cast<int>(std::floor((std::min(s.a[k], s.b[k]) - r) / vs)) - 1;
  const int i_hi = static_cast<int>(std::floor((std::max(s.a[k], s.b[k]) + r) / vs)) + 1;
  for (int i = i_lo; i <= i_hi; ++i) {
    const double c = (i + 0.5) * vs;
    double t0 = (c - r - s.a[k]) / d[k], t1 = (c + r - s.a[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, 1.0);
    if (t0 > t1) continue;
    const Eigen::Vector3d p0 = s.a + t0 * d, p1 = s.a + t1 * d;
    const Eigen::Vector3d rr = Eigen::Vector3d::Constant(r);
    Eigen::Vector3i lo = ((p0.cwiseMin(p1) - rr) / vs).array().floor().cast<int>() - 1;
    Eigen::Vector3i hi = ((p0.cwiseMax(p1) + rr) / vs).array().floor().cast<int>() + 1;
    lo[k] = hi[k] = i;  // this slab only
    Eigen::Vector3i v;
    for (v.z() = lo.z(); v.z() <= hi.z(); ++v.z())
      for (v.y() = lo.y(); v.y() <= hi.y(); ++v.y())
        for (v.x() = lo.x(); v.x() <= hi.x(); ++v.x()) {
          const places::GlobalIndex gi(v.x(), v.y(), v.z());
          if (!inside(g.centerOf(gi))) continue;
          out.emplace_back(g.blockOf(gi), static_cast<std::uint32_t>(g.linear(g.voxelOf(gi))));
        }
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

namespace {
std::vector<VoxelRef> sortedUnique(std::vector<VoxelRef> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
}  // namespace

std::vector<VoxelRef> primitiveVoxels(const Sphere& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addVoxelsSorted(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return out;
}

std::vector<VoxelRef> primitiveVoxels(const Segment& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addSegmentVoxels(s, geometry, out);
  return sortedUnique(std::move(out));
}

std::vector<VoxelRef> primitiveVoxels(const Shell& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addVoxelsSorted(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return out;
}

std::vector<BlockVoxels> unionByBlock(const std::vector<const std::vector<VoxelRef>*>& lists) {
  // Balanced pairwise merging (each voxel is moved log2(lists) times, not once per list).
  std::vector<std::vector<VoxelRef>> level;
  level.reserve(lists.size());
  for (const auto* l : lists) level.push_back(*l);
  while (level.size() > 1) {
    std::vector<std::vector<VoxelRef>> next;
    next.reserve((level.size() + 1) / 2);
    for (std::size_t i = 0; i + 1 < level.size(); i += 2) {
      std::vector<VoxelRef> merged;
      merged.reserve(level[i].size() + level[i + 1].size());
      std::set_union(level[i].begin(), level[i].end(), level[i + 1].begin(), level[i + 1].end(),
                     std::back_inserter(merged));
      next.push_back(std::move(merged));
    }
    if (level.size() % 2) next.push_back(std::move(level.back()));
    level = std::move(next);
  }
  std::vector<VoxelRef> all = level.empty() ? std::vector<VoxelRef>{} : std::move(level.front());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<BlockVoxels> out;
  for (const auto& [block, linear] : all) {
    if (out.empty() || !(out.back().block == block)) out.push_back({block, {}});
    out.back().linear.push_back(linear);
  }
  return out;
}

}  // namespace dsgx::planner::detail
