#include "utility_segments.h"

#include <algorithm>
#include <cmath>

namespace dsgx::planner::detail {
namespace {

// The squared distance from integer point o to the segment [0, d], in voxel units: exact
// (integers) up to the final division.
double squaredDistance(const Eigen::Vector3i& o, const Eigen::Vector3i& d) {
  const auto dot = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return static_cast<std::int64_t>(a.x()) * b.x() + static_cast<std::int64_t>(a.y()) * b.y() +
           static_cast<std::int64_t>(a.z()) * b.z();
  };
  const std::int64_t od = dot(o, d), dd = dot(d, d);
  if (dd == 0 || od <= 0) return static_cast<double>(dot(o, o));
  if (od >= dd) return static_cast<double>(dot(o - d, o - d));
  // |o x d|^2 / |d|^2: the distance to the line, the foot lying inside the segment.
  const Eigen::Vector3i c(o.y() * d.z() - o.z() * d.y(), o.z() * d.x() - o.x() * d.z(),
                          o.x() * d.y() - o.y() * d.x());
  return static_cast<double>(dot(c, c)) / static_cast<double>(dd);
}

// The voxels of `t` translated by `lo`, as (block, linear), sorted.
std::vector<VoxelRef> translate(const std::vector<Eigen::Vector3i>& t, const places::GlobalIndex& lo,
                                const places::GridGeometry& g, bool sort) {
  std::vector<VoxelRef> out;
  out.reserve(t.size());
  for (const Eigen::Vector3i& o : t) {
    const places::GlobalIndex v(lo.x + o.x(), lo.y + o.y(), lo.z + o.z());
    out.emplace_back(g.blockOf(v), static_cast<std::uint32_t>(g.linear(g.voxelOf(v))));
  }
  if (sort) std::sort(out.begin(), out.end());
  return out;
}

bool stillHolds(const SharedSegment& s, const BlockInterestCache& blocks) {
  if (s.read.empty()) return false;
  for (const auto& [block, generation] : s.read)
    if (blocks.generationOf(block) != generation) return false;
  return true;
}

}  // namespace

SegmentTemplate segmentTemplate(const Eigen::Vector3i& d, double radius_v) {
  SegmentTemplate t;
  // Tube: the voxel centres within radius_v of the segment (a superset: its bounding box).
  const int r = static_cast<int>(std::ceil(radius_v));
  const Eigen::Vector3i lo = d.cwiseMin(Eigen::Vector3i::Zero()) - Eigen::Vector3i::Constant(r);
  const Eigen::Vector3i hi = d.cwiseMax(Eigen::Vector3i::Zero()) + Eigen::Vector3i::Constant(r);
  const double r2 = radius_v * radius_v;
  Eigen::Vector3i o;
  for (o.z() = lo.z(); o.z() <= hi.z(); ++o.z())
    for (o.y() = lo.y(); o.y() <= hi.y(); ++o.y())
      for (o.x() = lo.x(); o.x() <= hi.x(); ++o.x())
        if (squaredDistance(o, d) <= r2) t.tube.push_back(o);
  // Samples: the voxel holding 0.5 + d * i / steps (the first voxel's centre is 0.5).
  const Eigen::Vector3d dv = d.cast<double>();
  const int steps = std::max(1, static_cast<int>(std::ceil(dv.norm() / 0.25)));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d x =
        (Eigen::Vector3d::Constant(0.5) + dv * (static_cast<double>(i) / steps)).array().floor();
    const Eigen::Vector3i v = x.cast<int>();
    if (t.samples.empty() || t.samples.back() != v) t.samples.push_back(v);
  }
  return t;
}

SegmentKey segmentKey(const places::GlobalIndex& p, const places::GlobalIndex& q) {
  return q < p ? SegmentKey{q, p} : SegmentKey{p, q};
}

void SegmentCache::beginUpdate(bool full) {
  ++stamp_;
  if (full) ++updates_;
  checks_ = 0;
  built_ = 0;
}

const SharedSegment& SegmentCache::get(const SegmentKey& key, double radius_m,
                                       const places::GridGeometry& geometry,
                                       BlockInterestCache& blocks) {
  auto [it, inserted] = entries_.try_emplace(key);
  SharedSegment& s = it->second;
  s.used = updates_;
  const double radius_v = radius_m / geometry.voxel_size_m;
  if (radius_v != template_radius_v_) {
    templates_.clear();
    template_radius_v_ = radius_v;
  }
  if (inserted || s.segment.radius_m != radius_m) {
    s = SharedSegment{};
    s.used = updates_;
    s.segment = {geometry.centerOf(key.lo), geometry.centerOf(key.hi), radius_m, false};
    s.samples = translate(templateOf(key, radius_v).samples, key.lo, geometry, false);
    ++built_;
  }
  if (s.checked != stamp_) {
    s.checked = stamp_;
    if (!stillHolds(s, blocks)) {
      ++checks_;
      s.read.clear();
      s.blocked = false;
      for (auto first = s.samples.begin(); first != s.samples.end() && !s.blocked;) {
        const places::BlockIndex block = first->first;
        auto last = first;
        while (last != s.samples.end() && last->first == block) ++last;
        s.read.emplace_back(block, blocks.generationOf(block));
        s.blocked = blocks.anySettledOccupied(std::span<const VoxelRef>(first, last));
        first = last;
      }
    }
    s.segment.blocked = s.blocked;
  }
  if (!s.blocked && !s.voxels)
    s.voxels = std::make_shared<const std::vector<VoxelRef>>(
        translate(templateOf(key, radius_v).tube, key.lo, geometry, true));
  return s;
}

const SegmentTemplate& SegmentCache::templateOf(const SegmentKey& key, double radius_v) {
  const places::GlobalIndex d = key.hi - key.lo;
  auto [it, inserted] = templates_.try_emplace(d);
  if (inserted) it->second = segmentTemplate(d.vec(), radius_v);
  return it->second;
}

void SegmentCache::endUpdate() {
  // A sweep every kKeepUpdates updates: an entry lives kKeepUpdates to 2 kKeepUpdates - 1
  // updates after its last use.
  if (updates_ % kKeepUpdates != 0) return;
  for (auto it = entries_.begin(); it != entries_.end();)
    it = updates_ - it->second.used < kKeepUpdates ? std::next(it) : entries_.erase(it);
}

}  // namespace dsgx::planner::detail
