#pragma once
// One region's voxels kept across updates (utility.h): the union of its primitives' voxel lists
// (spheres, shells, shared segments), held per occupancy block as the number of counted lists
// covering each voxel. A change of the region's lists counts in or out only the lists that were
// added or removed and re-lists only the blocks they touch, so a place whose neighbour moved
// costs that neighbour's segment, not the whole region. Each block's partial entropy sum is
// kept with the block entry's version it was summed from and re-summed only when the block's
// voxel list or its codes changed. Private to planner/src.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "dsgx/places/index.h"
#include "utility_blocks.h"
#include "utility_regions.h"

namespace dsgx::planner::detail {

// A primitive's voxels (sorted by block, then index), shared by the regions that count them:
// a list is identified by its address.
using VoxelList = std::shared_ptr<const std::vector<VoxelRef>>;

// Zeroed per-voxel count arrays of block parts that emptied, handed to new parts (of any
// region sharing the pool): a new part then costs neither an allocation nor the page faults
// of fresh heap (a part's array is 2 bytes per voxel of a block: 1 KB at 8^3). At most
// kMaxArrays are kept (the rest are freed).
class CountPool {
 public:
  static constexpr std::size_t kMaxArrays = 2048;
  // An array of `size` zeros (a pooled one when its size matches).
  std::vector<std::uint16_t> take(std::size_t size);
  // Keeps `zeroed` (every count 0) for a later take().
  void give(std::vector<std::uint16_t>&& zeroed);
  std::size_t size() const { return free_.size(); }

 private:
  std::vector<std::vector<std::uint16_t>> free_;
};

class RegionVoxels {
 public:
  // The region's voxels in one block, and their partial sum.
  struct Part {
    places::BlockIndex block;
    std::vector<std::uint16_t> count;   // per linear index: counted lists holding the voxel
    std::vector<std::uint32_t> linear;  // the voxels with count > 0, increasing
    bool dirty = false;                 // counts changed since `linear` was listed
    // The block's entry when last summed (valid while the region is evaluated every update:
    // BlockInterestCache keeps the entries asked for).
    const BlockInterestCache::Entry* entry = nullptr;
    std::uint64_t version = 0;          // block entry version of the sum; 0: not summed
    double entropy = 0.0;               // [nats]
    std::size_t num_voxels = 0;         // voxels of interest
  };

  // Makes the region the union of `lists` (null entries are skipped; a list given twice
  // counts twice, as a union it is once): the lists not counted yet are counted in, those no
  // longer given counted out, by address. Returns whether any voxel entered or left.
  // `voxels_per_block` is the blocks' voxel count (every list's indices are below it). New
  // parts take their count arrays from `pool` and emptied parts give theirs back (when set).
  bool assign(std::vector<VoxelList> lists, std::size_t voxels_per_block,
              CountPool* pool = nullptr);

  // Re-sums the parts whose block entry changed, then the region, in block order (equal
  // voxel sets and codes give bit-identical sums however the region got there).
  RegionEntropy evaluate(BlockInterestCache& blocks, const VoxelInterest& interest);

  // Empties the region, giving its parts' count arrays (zeroed) to `pool`: for a region that
  // leaves (a place or object gone), so that the regions replacing it reuse them.
  void release(CountPool& pool);

  const std::vector<Part>& parts() const { return parts_; }

 private:
  // Adds `delta` (+1 or -1) to the count of each voxel of `list`.
  void count(const std::vector<VoxelRef>& list, int delta, std::size_t voxels_per_block);
  Part& partOf(const places::BlockIndex& block, std::size_t voxels_per_block);
  // Re-lists the dirty parts (dropping empty ones); returns whether a voxel list changed.
  bool relist();

  std::vector<VoxelList> counted_;  // sorted by address (a multiset)
  std::vector<Part> parts_;         // sorted by block
  CountPool* pool_ = nullptr;       // during assign()
};

}  // namespace dsgx::planner::detail
