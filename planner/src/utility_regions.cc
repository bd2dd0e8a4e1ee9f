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
  addVoxels(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return sortedUnique(std::move(out));
}

std::vector<VoxelRef> primitiveVoxels(const Segment& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addSegmentVoxels(s, geometry, out);
  return sortedUnique(std::move(out));
}

std::vector<VoxelRef> primitiveVoxels(const Shell& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addVoxels(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return sortedUnique(std::move(out));
}

std::vector<BlockVoxels> unionByBlock(const std::vector<const std::vector<VoxelRef>*>& lists) {
  std::vector<VoxelRef> all;
  std::size_t total = 0;
  for (const auto* l : lists) total += l->size();
  all.reserve(total);
  for (const auto* l : lists) {
    const auto middle = static_cast<std::ptrdiff_t>(all.size());
    all.insert(all.end(), l->begin(), l->end());
    std::inplace_merge(all.begin(), all.begin() + middle, all.end());
  }
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<BlockVoxels> out;
  for (const auto& [block, linear] : all) {
    if (out.empty() || !(out.back().block == block)) out.push_back({block, {}});
    out.back().linear.push_back(linear);
  }
  return out;
}

}  // namespace dsgx::planner::detail
