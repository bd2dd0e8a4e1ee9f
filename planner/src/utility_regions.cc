#include "utility_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
Box boundsOf(const Shell& s) {
  const Eigen::Vector3d t = Eigen::Vector3d::Constant(s.thickness_m);
  return {s.lo - t, s.hi + t};
}

bool contains(const Sphere& s, const Eigen::Vector3d& x) {
  return (x - s.centre).squaredNorm() <= s.radius_m * s.radius_m;
}
bool contains(const Shell& s, const Eigen::Vector3d& x) {
  const Eigen::Vector3d t = Eigen::Vector3d::Constant(s.thickness_m);
  const bool in_outer = (x.array() >= (s.lo - t).array()).all() &&
                        (x.array() <= (s.hi + t).array()).all();
  const bool in_box = (x.array() >= s.lo.array()).all() && (x.array() <= s.hi.array()).all();
  return in_outer && !in_box;
}

// Appends the voxels of `box` (centres possibly outside; a superset) whose centre `inside`
// accepts, as (block, linear) pairs in (block, linear) order: blocks in index order, then each
// block's part of the box z, y, x (increasing linear index). Each voxel is visited once, so
// the output is sorted and unique without a sort.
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


std::vector<VoxelRef> primitiveVoxels(const Sphere& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addVoxelsSorted(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return out;
}

std::vector<VoxelRef> primitiveVoxels(const Sphere& s, const GridGeometry& geometry, double* lo2,
                                      double* hi2) {
  const double r2 = s.radius_m * s.radius_m;
  // A voxel outside the scanned box is more than radius + voxel / 2 away along an axis.
  const double outside = s.radius_m + 0.49 * geometry.voxel_size_m;
  *lo2 = -std::numeric_limits<double>::infinity();
  *hi2 = outside * outside;
  // Gathered in a buffer kept by the thread, then copied once at its size (a sphere holds
  // thousands of voxels: growing the result would re-allocate it a dozen times).
  thread_local std::vector<VoxelRef> scratch;
  scratch.clear();
  addVoxelsSorted(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) {
    const double d2 = (c - s.centre).squaredNorm();
    if (d2 <= r2) {
      *lo2 = std::max(*lo2, d2);
      return true;
    }
    *hi2 = std::min(*hi2, d2);
    return false;
  }, scratch);
  return std::vector<VoxelRef>(scratch.begin(), scratch.end());
}

std::vector<VoxelRef> primitiveVoxels(const Shell& s, const GridGeometry& geometry) {
  std::vector<VoxelRef> out;
  addVoxelsSorted(boundsOf(s), geometry, [&](const Eigen::Vector3d& c) { return contains(s, c); }, out);
  return out;
}

}  // namespace dsgx::planner::detail
