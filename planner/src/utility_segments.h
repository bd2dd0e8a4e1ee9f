#pragma once
// The potential-edge segments of the places' regions (utility.h), one per unordered pair of
// voxels holding two places' centres, shared by both places' regions and kept across updates.
// Private to planner/src.
//
// A segment runs between the centres of its two voxels, from the lexicographically smaller
// voxel index `lo` to the larger `hi` (its canonical direction: both places see the same
// samples and the same voxels). Its voxels and its centre line's samples are those of the
// offset hi - lo in voxel units, translated by lo (exactly: a voxel is in the tube when its
// centre's squared distance to the segment, from integer cross/dot products, is at most
// (radius / voxel size)^2); only voxels near the line's samples are tested. A segment is
// built once and shared; regions hold it while they count it. Its blocking check (whether the
// centre line crosses a settled occupied voxel) stands while the blocks it read keep their
// Block::generation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <boost/container/small_vector.hpp>

#include <Eigen/Core>

#include "dsgx/places/index.h"
#include "utility_block_masks.h"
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

// One shared segment, from the centre of `key.lo`'s voxel to the centre of `key.hi`'s. The
// fields every refresh reads come first (a kept segment's re-validation touches little more
// than one cache line of it).
struct SharedSegment {
  std::uint64_t checked = 0;  // update stamp of the last validation
  std::uint64_t used = 0;     // update number of the last use
  double radius_m = 0.0;      // the tube radius it was built for [m]
  bool blocked = false;
  // The blocks the last check read (a prefix of `samples`' blocks: it stops at the first
  // settled occupied voxel): their generation records and the generations then.
  // (Inline up to kInlineReads blocks: a 3 m line reads about 3-6.)
  static constexpr std::size_t kInlineReads = 6;
  using Reads = boost::container::small_vector<std::pair<BlockInterestCache::GenerationRef, std::uint64_t>,
                                               kInlineReads>;
  Reads read;
  // The tube's voxels as block masks, inside the segment (no allocation of their own, next
  // to the fields a region's re-OR reads); built on first use while unblocked. A region
  // counts them by address (tubeOf) while unblocked.
  BlockMasks tube;
  bool has_tube = false;
  // The centre line's samples (every quarter voxel, from lo to hi, a block's voxels
  // consecutive) are not stored: a check computes them from the key (a few hundred bytes a
  // segment less to allocate, write and sweep; checks are as frequent as new segments).
  bool built = false;  // radius_m and the key's samples set
  SegmentKey key;
};

// The segment's tube as a mask list sharing the segment's ownership (null before it is
// built): a region holding the list keeps the segment.
inline MaskList tubeOf(const std::shared_ptr<SharedSegment>& s) {
  return s->has_tube ? MaskList(s, &s->tube) : nullptr;
}

// The voxels of the segment from voxel 0 to voxel `d` (voxel units): the centre line's
// samples (every quarter voxel from 0 to d, in sampling order, each voxel once) and the
// tube's (centre within `radius_v` of the segment, sorted by z, y, x; `samples` are the
// line's).
std::vector<Eigen::Vector3i> segmentSamples(const Eigen::Vector3i& d);
std::vector<Eigen::Vector3i> segmentTube(const Eigen::Vector3i& d, double radius_v,
                                         const std::vector<Eigen::Vector3i>& samples);
// Scratch of tube building: per row (y, z) of a segment's box its run of candidate x (every run
// empty between calls), and the rows a call reached.
struct TubeRows {
  std::vector<std::pair<int, int>> runs;
  std::vector<std::uint32_t> touched;
};
// The same into caller-owned buffers (cleared first; `rows` is scratch), so that a cache
// building many segments allocates only when a segment is longer than any before.
void segmentSamples(const Eigen::Vector3i& d, std::vector<Eigen::Vector3i>& samples);
void segmentTube(const Eigen::Vector3i& d, double radius_v,
                 const std::vector<Eigen::Vector3i>& samples,
                 TubeRows& rows, std::vector<Eigen::Vector3i>& tube);
struct SegmentTemplate {
  std::vector<Eigen::Vector3i> tube;
  std::vector<Eigen::Vector3i> samples;
};
SegmentTemplate segmentTemplate(const Eigen::Vector3i& d, double radius_v);

class SegmentCache {
 public:
  // Entries unused for this many updates are forgotten at the next sweep (one every this many
  // updates): a place that leaves and comes back within it finds its segments.
  static constexpr std::uint64_t kKeepUpdates = 4;

  // Starts an update (or a poll: `full` false, nothing is forgotten at its end).
  void beginUpdate(bool full);
  // The segment `key`, refreshed (below). Regions keep the pointer while their key holds
  // (no look-up); a segment forgotten by the cache stays valid for them.
  std::shared_ptr<SharedSegment> get(const SegmentKey& key, double radius_m,
                                     const places::GridGeometry& geometry,
                                     BlockInterestCache& blocks);
  // Marks the segment used and, once per update, checks its blocking against `blocks`' layer
  // (after BlockInterestCache::beginUpdate); builds its voxel list when unblocked. A segment
  // is built for one radius (regions tell tubes apart by address): another one is a logic
  // error.
  void refresh(SharedSegment& s, double radius_m, const places::GridGeometry& geometry,
               BlockInterestCache& blocks);
  // Marks a segment used this update without refreshing it (a region let it go).
  void keep(SharedSegment& s) const { s.used = updates_; }
  // Forgets, every kKeepUpdates full updates, the entries no region holds that were not used
  // for kKeepUpdates of them (a region of unchanged key holds its segments without visiting
  // them every update).
  void endUpdate();
  void clear();

  std::size_t size() const { return entries_.size(); }
  std::size_t checksThisUpdate() const { return checks_; }
  std::size_t builtThisUpdate() const { return built_; }

 private:
  // The entries, dense, and an open-addressing index of them by key (linear probing, a
  // power-of-two size at most half full; kEmpty: a free slot): a look-up reads one array, an
  // insertion allocates nothing but the segment, the sweep walks the dense array and rebuilds
  // the index.
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  // A slot holds the key's hash's high 32 bits and its entry (8 bytes: the index of ~150 k
  // entries stays a few MB, not 32 B a slot); a tag match is confirmed on the entry's key.
  struct Slot {
    std::uint32_t tag = 0;
    std::uint32_t entry = kEmpty;
  };
  static std::uint64_t hashOf(const SegmentKey& key);
  // The slot of `key`: its entry's, or the free one where it would go.
  std::size_t slotOf(const SegmentKey& key) const;
  // raw_samples_ for `key` (kept when it is the key sampled last).
  void sampleOffsets(const SegmentKey& key);
  // samples_ (and raw_samples_) for `key`.
  void sample(const SegmentKey& key, const places::GridGeometry& geometry);
  // Re-indexes the entries into `capacity` slots (a power of two).
  void reindex(std::size_t capacity);
  // An entry's key beside its segment: re-indexing reads the dense array alone.
  struct Entry {
    SegmentKey key;
    std::shared_ptr<SharedSegment> segment;
  };
  std::vector<Entry> entries_;
  std::vector<Slot> index_;
  std::uint64_t stamp_ = 0;    // every beginUpdate
  std::uint64_t updates_ = 0;  // full updates
  std::size_t checks_ = 0;     // blocking checks re-sampled this update
  std::size_t built_ = 0;      // segments new this update
  // Scratch of segment building and checking (reused: no allocation per segment).
  // `raw_samples_` holds the offsets of the segment sampled last (`raw_key_`), `samples_`
  // its voxels.
  std::vector<Eigen::Vector3i> raw_samples_;
  std::vector<VoxelRef> samples_;  // raw_samples_ translated by the key's lo
  TubeRows rows_;
  MaskBuilder tube_masks_;
  // The records a re-check takes over from the segment's last check (scratch).
  SharedSegment::Reads held_;
  SegmentKey raw_key_{};
  bool raw_valid_ = false;
};

}  // namespace dsgx::planner::detail
