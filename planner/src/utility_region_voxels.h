#pragma once
// One region's voxels kept across updates (utility.h): the union of its primitives' voxel
// masks (spheres, shells, shared segments; utility_block_masks.h), held per occupancy block as
// one mask, the OR of the primitives' masks there. A change of the region's primitives
// re-ORs only the blocks that the primitives added or removed touch (from every primitive
// still counted: a removal needs no per-voxel counts), so a place whose neighbour moved costs
// that neighbour's segment's blocks, not the whole region. Each block's partial entropy sum is
// kept with the block entry's version it was summed from and re-summed only when the block's
// mask or the entry changed. Parts and masks live in flat vectors (no allocation per part).
// Private to planner/src.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dsgx/places/index.h"
#include "utility_block_masks.h"
#include "utility_blocks.h"
#include "utility_regions.h"

namespace dsgx::planner::detail {

// The entropy [nats] and the count of the voxels of interest of `mask` in block entry `e`:
// log 2 for each voxel of mask & unobserved, the binary entropy of p for each of
// mask & uncertain, summed in increasing index order (the order of a sum voxel by voxel: the
// same value to the last bit).
struct PartSum {
  double entropy = 0.0;
  std::size_t num_voxels = 0;
};
PartSum sumPart(std::span<const std::uint64_t> mask, const BlockInterestCache::Entry& e,
                const VoxelInterest& interest);

class RegionVoxels {
 public:
  // The region's voxels in one block (its mask: mask(k)), and their partial sum.
  struct Part {
    places::BlockIndex block;
    std::size_t voxels = 0;  // set in the mask
    // The block's entry when last summed (valid while the region is evaluated every update:
    // BlockInterestCache keeps the entries asked for).
    const BlockInterestCache::Entry* entry = nullptr;
    std::uint64_t version = 0;   // block entry version of the sum; 0: not summed
    double entropy = 0.0;        // [nats]
    std::size_t num_voxels = 0;  // voxels of interest
  };

  // Makes the region the union of `lists` (null entries are skipped; a list given twice is
  // in the union once): the blocks of the lists not counted yet and of those no longer given
  // (by address) are re-ORed from every list given. Returns whether any voxel entered or left.
  // Every list's `words` must be `words`.
  bool assign(std::vector<MaskList> lists, std::size_t words);

  // Re-sums the parts whose block entry changed, then the region, in block order (equal
  // voxel sets and masks give bit-identical sums however the region got there).
  RegionEntropy evaluate(BlockInterestCache& blocks, const VoxelInterest& interest);

  const std::vector<Part>& parts() const { return parts_; }
  std::span<const std::uint64_t> mask(std::size_t k) const {
    return {bits_.data() + k * words_, words_};
  }

 private:
  // The blocks to re-OR: those of `changed` lists (or, with `all`, of every list and part).
  void touchedBlocks(const std::vector<const BlockMasks*>& changed, bool all,
                     const std::vector<MaskList>& next);
  // Sorts touched_ and drops repeats: through box_ when the blocks' bounding box is small
  // (a region's blocks are close together), else by sorting.
  void sortTouched();
  // The cell of block `b` in box_ (box_cells_ outside it).
  std::size_t boxCell(const places::BlockIndex& b) const;
  // The touched_ index of block `b` through box_, or kNone.
  std::uint32_t touchedSlot(const places::BlockIndex& b) const;
  // ORs every list of `next` into acc_, per block of touched_.
  void orTouched(const std::vector<MaskList>& next);
  // Replaces the parts of touched_ by acc_'s masks (keeping a part whose mask is the same);
  // returns whether a mask changed.
  bool mergeTouched();

  std::size_t words_ = 0;
  std::vector<MaskList> counted_;  // sorted by address (a multiset)
  std::vector<Part> parts_;        // sorted by block
  std::vector<std::uint64_t> bits_;  // words_ per part, in parts_' order
  // Scratch of assign() (kept: no allocation once grown).
  std::vector<places::BlockIndex> touched_;
  // The bounding box of touched_ as a dense grid, x slowest, z fastest (so that increasing
  // cells are increasing blocks): each cell the touched_ index of its block or kNone. Valid
  // while box_valid_.
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  places::BlockIndex box_lo_;
  int box_ny_ = 0, box_nz_ = 0;
  std::size_t box_cells_ = 0;
  bool box_valid_ = false;
  std::vector<std::uint32_t> box_;
  std::vector<std::uint64_t> acc_;
  std::vector<Part> next_parts_;
  std::vector<std::uint64_t> next_bits_;
};

}  // namespace dsgx::planner::detail
