#pragma once
// The potential-edge segments of the places' regions (utility.h), one per unordered pair of
// voxels holding two places' centres, shared by both places' regions and kept across updates.
// Private to planner/src.
//
// A segment runs between the centres of its two voxels, from the lexicographically smaller
// voxel index to the larger (its canonical direction: both places see the same samples and the
// same voxels). Its voxel list depends only on its ends and is computed once; its blocking
// check (whether the centre line crosses a settled occupied voxel) reads precomputed voxels and
// stands while the blocks it read keep their Block::generation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dsgx/places/index.h"
#include "utility_blocks.h"
#include "utility_regions.h"

namespace dsgx::planner::detail {

// Two voxel indices, `lo` <= `hi` lexicographically (x, then y, then z).
struct SegmentKey {
  places::GlobalIndex lo;
  places::GlobalIndex hi;
  bool operator==(const SegmentKey& o) const { return lo == o.lo && hi == o.hi; }
};

struct SegmentKeyHash {
  std::size_t operator()(const SegmentKey& k) const {
    const places::GlobalIndexHash h;
    return h(k.lo) * 0x9E3779B97F4A7C15ULL ^ h(k.hi);
  }
};

// The canonical key of the segment between voxels p and q.
SegmentKey segmentKey(const places::GlobalIndex& p, const places::GlobalIndex& q);

// One shared segment.
struct SharedSegment {
  Segment segment;  // centre of `lo`'s voxel to centre of `hi`'s
  bool blocked = false;
  std::shared_ptr<const std::vector<VoxelRef>> voxels;  // sorted; built on first use
  // The centre line's samples (every quarter voxel, from lo to hi) as voxels: per block, the
  // linear indices in sampling order. Built once.
  std::vector<BlockVoxels> samples;
  // The blocks the last check read (a prefix of `samples`' blocks: it stops at the first
  // settled occupied voxel) with their generations then.
  std::vector<std::pair<places::BlockIndex, std::uint64_t>> read;
  std::uint64_t checked = 0;  // update stamp of the last validation
  std::uint64_t used = 0;     // update number of the last use
};

class SegmentCache {
 public:
  // Entries unused for this many updates are forgotten (a place that leaves and comes back
  // within it finds its segments).
  static constexpr std::uint64_t kKeepUpdates = 4;

  // Starts an update (or a poll: `full` false, nothing is forgotten at its end).
  void beginUpdate(bool full);
  // The segment `key`, its blocking checked against `blocks`' layer (after
  // BlockInterestCache::beginUpdate) and, when unblocked, its voxel list. The reference stays
  // valid until endUpdate.
  const SharedSegment& get(const SegmentKey& key, double radius_m,
                           const places::GridGeometry& geometry, BlockInterestCache& blocks);
  // Forgets the entries of a full update not used for kKeepUpdates full updates.
  void endUpdate();
  void clear() { entries_.clear(); }

  std::size_t size() const { return entries_.size(); }
  std::size_t checksThisUpdate() const { return checks_; }

 private:
  std::unordered_map<SegmentKey, SharedSegment, SegmentKeyHash> entries_;
  std::uint64_t stamp_ = 0;    // every beginUpdate
  std::uint64_t updates_ = 0;  // full updates
  std::size_t checks_ = 0;     // blocking checks re-sampled this update
};

}  // namespace dsgx::planner::detail
