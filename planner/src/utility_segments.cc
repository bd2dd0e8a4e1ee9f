#include "utility_segments.h"

#include <algorithm>
#include <cmath>

namespace dsgx::planner::detail {
namespace {

// The centre line's samples, every quarter voxel from a to b (both ends included), as voxels
// grouped by consecutive block; a voxel sampled several times in a row is listed once.
std::vector<BlockVoxels> sampleVoxels(const Segment& s, const places::GridGeometry& g) {
  std::vector<BlockVoxels> out;
  const double len = (s.b - s.a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.voxel_size_m))));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d x = s.a + (s.b - s.a) * (static_cast<double>(i) / steps);
    const places::GlobalIndex voxel = g.globalIndexOf(x);
    const places::BlockIndex block = g.blockOf(voxel);
    const auto linear = static_cast<std::uint32_t>(g.linear(g.voxelOf(voxel)));
    if (out.empty() || !(out.back().block == block)) out.push_back({block, {}});
    std::vector<std::uint32_t>& l = out.back().linear;
    if (l.empty() || l.back() != linear) l.push_back(linear);
  }
  return out;
}

bool stillHolds(const SharedSegment& s, const BlockInterestCache& blocks) {
  if (s.read.empty()) return false;
  for (const auto& [block, generation] : s.read)
    if (blocks.generationOf(block) != generation) return false;
  return true;
}

}  // namespace

SegmentKey segmentKey(const places::GlobalIndex& p, const places::GlobalIndex& q) {
  return q < p ? SegmentKey{q, p} : SegmentKey{p, q};
}

void SegmentCache::beginUpdate(bool full) {
  ++stamp_;
  if (full) ++updates_;
  checks_ = 0;
}

const SharedSegment& SegmentCache::get(const SegmentKey& key, double radius_m,
                                       const places::GridGeometry& geometry,
                                       BlockInterestCache& blocks) {
  auto [it, inserted] = entries_.try_emplace(key);
  SharedSegment& s = it->second;
  s.used = updates_;
  if (inserted || s.segment.radius_m != radius_m) {
    s = SharedSegment{};
    s.used = updates_;
    s.segment = {geometry.centerOf(key.lo), geometry.centerOf(key.hi), radius_m, false};
    s.samples = sampleVoxels(s.segment, geometry);
  }
  if (s.checked != stamp_) {
    s.checked = stamp_;
    if (!stillHolds(s, blocks)) {
      ++checks_;
      s.read.clear();
      s.blocked = false;
      for (const BlockVoxels& b : s.samples) {
        s.read.emplace_back(b.block, blocks.generationOf(b.block));
        if (blocks.anySettledOccupied(b.block, b.linear)) {
          s.blocked = true;
          break;
        }
      }
    }
    s.segment.blocked = s.blocked;
  }
  if (!s.blocked && !s.voxels)
    s.voxels = std::make_shared<const std::vector<VoxelRef>>(primitiveVoxels(s.segment, geometry));
  return s;
}

void SegmentCache::endUpdate() {
  for (auto it = entries_.begin(); it != entries_.end();)
    it = updates_ - it->second.used < kKeepUpdates ? std::next(it) : entries_.erase(it);
}

}  // namespace dsgx::planner::detail
