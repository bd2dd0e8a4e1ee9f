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
  bool overlaps(const Box& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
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

Box blockBox(const BlockIndex& b, const GridGeometry& g) {
  const double s = g.blockSizeM();
  const Eigen::Vector3d lo(b.x * s, b.y * s, b.z * s);
  return {lo, lo + Eigen::Vector3d::Constant(s)};
}

void addBlocks(const Box& box, const GridGeometry& g, std::vector<BlockIndex>& out) {
  const double s = g.blockSizeM();
  const Eigen::Vector3i lo = (box.lo / s).array().floor().cast<int>();
  const Eigen::Vector3i hi = (box.hi / s).array().floor().cast<int>();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) out.emplace_back(x, y, z);
}

// The primitives (indices) whose bounds overlap one block.
struct Active {
  std::vector<const Sphere*> spheres;
  std::vector<const Segment*> segments;
  std::vector<const Shell*> shells;
  bool empty() const { return spheres.empty() && segments.empty() && shells.empty(); }
  bool contains(const Eigen::Vector3d& x) const {
    for (const Sphere* s : spheres)
      if (detail::contains(*s, x)) return true;
    for (const Segment* s : segments)
      if (detail::contains(*s, x)) return true;
    for (const Shell* s : shells)
      if (detail::contains(*s, x)) return true;
    return false;
  }
};

Active activeIn(const Region& region, const Box& block) {
  Active a;
  for (const Sphere& s : region.spheres)
    if (boundsOf(s).overlaps(block)) a.spheres.push_back(&s);
  for (const Segment& s : region.segments)
    if (!s.blocked && boundsOf(s).overlaps(block)) a.segments.push_back(&s);
  for (const Shell& s : region.shells)
    if (boundsOf(s).overlaps(block)) a.shells.push_back(&s);
  return a;
}

double probability(const places::OccupancyVoxel& v) {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(v.log_odds)));
}

}  // namespace

double VoxelInterest::entropy(const places::OccupancyVoxel* voxel, bool& of_interest) const {
  if (voxel == nullptr || !voxel->observed) {
    of_interest = true;
    return std::log(2.0);
  }
  const double p = probability(*voxel);
  of_interest = p > free_max && p < occupied_min;
  if (!of_interest) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

bool VoxelInterest::nextToObservedFree(const places::Layer<places::OccupancyVoxel>& layer,
                                       const places::GlobalIndex& g) const {
  static constexpr int kOffsets[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                         {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& o : kOffsets) {
    const places::OccupancyVoxel* n = layer.findVoxel({g.x + o[0], g.y + o[1], g.z + o[2]});
    if (n != nullptr && n->observed && probability(*n) <= free_max) return true;
  }
  return false;
}

bool VoxelInterest::settledOccupied(const places::OccupancyVoxel* voxel) const {
  return voxel != nullptr && voxel->observed && probability(*voxel) >= occupied_min;
}

std::vector<BlockIndex> regionBlocks(const Region& region, const GridGeometry& geometry) {
  std::vector<BlockIndex> out;
  for (const Sphere& s : region.spheres) addBlocks(boundsOf(s), geometry, out);
  for (const Segment& s : region.segments) addBlocks(boundsOf(s), geometry, out);
  for (const Shell& s : region.shells) addBlocks(boundsOf(s), geometry, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void markBlockedSegments(Region& region, const places::Layer<places::OccupancyVoxel>& layer,
                         const VoxelInterest& interest) {
  const GridGeometry& g = layer.geometry();
  for (Segment& s : region.segments) {
    const double len = (s.b - s.a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.voxel_size_m))));
    s.blocked = false;
    for (int i = 0; i <= steps && !s.blocked; ++i) {
      const Eigen::Vector3d x = s.a + (s.b - s.a) * (static_cast<double>(i) / steps);
      s.blocked = interest.settledOccupied(layer.findVoxel(g.globalIndexOf(x)));
    }
  }
}

RegionEntropy regionEntropy(const Region& region, const std::vector<BlockIndex>& blocks,
                            const places::Layer<places::OccupancyVoxel>& layer,
                            const VoxelInterest& interest) {
  const GridGeometry& g = layer.geometry();
  const int n = g.voxels_per_side;
  RegionEntropy out;
  for (const BlockIndex& b : blocks) {
    const Active active = activeIn(region, blockBox(b, g));
    if (active.empty()) continue;
    const places::Block<places::OccupancyVoxel>* block = layer.findBlock(b);
    std::size_t linear = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x, ++linear) {
          ++out.visited;
          const Eigen::Vector3d c = g.centerOf(g.globalOf(b, places::VoxelIndex(x, y, z)));
          if (!active.contains(c)) continue;
          ++out.region_voxels;
          bool of_interest = false;
          const places::OccupancyVoxel* voxel = block ? &block->voxel(linear) : nullptr;
          const double h = interest.entropy(voxel, of_interest);
          if (!of_interest) continue;
          if (interest.frontier_only && (voxel == nullptr || !voxel->observed) &&
              !interest.nextToObservedFree(layer, g.globalOf(b, places::VoxelIndex(x, y, z))))
            continue;
          ++out.num_voxels;
          out.entropy += h;
        }
  }
  return out;
}

}  // namespace dsgx::planner::detail
