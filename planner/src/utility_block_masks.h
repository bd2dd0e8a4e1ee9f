#pragma once
// Voxel sets of the utility (utility.h) as one bit mask per occupancy block: bit i of a
// block's mask is the voxel of linear index i (GridGeometry::linear), in words of 64 bits,
// lowest index in the lowest bit of the first word. A block of 8^3 voxels is 8 words (64
// bytes) where a list of its voxels took 16 bytes per voxel; a union is an OR, a count a
// popcount. Private to planner/src.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <boost/container/small_vector.hpp>

#include "dsgx/places/index.h"
#include "utility_regions.h"

namespace dsgx::planner::detail {

// Words of one block's mask: ceil(voxels_per_block / 64).
constexpr std::size_t maskWords(std::size_t voxels_per_block) { return (voxels_per_block + 63) / 64; }

// Voxels set in `mask`.
std::size_t popcount(std::span<const std::uint64_t> mask);

// One primitive's voxels (a sphere's, a shell's, a segment's tube): its blocks, increasing,
// each with a non-empty mask. The first kInlineBlocks blocks' masks at 8^3 voxels a block
// (a potential-edge segment's tube spans about 3-6) are held inline: a tube, built inside its
// segment, needs no allocation of its own and is read from the segment's own cache lines.
struct BlockMasks {
  static constexpr std::size_t kInlineBlocks = 6;
  static constexpr std::size_t kInlineWords = kInlineBlocks * 8;
  std::size_t words = 0;  // per block (maskWords)
  boost::container::small_vector<places::BlockIndex, kInlineBlocks> blocks;  // increasing, distinct
  boost::container::small_vector<std::uint64_t, kInlineWords> bits;  // `words` per block, in `blocks`' order

  std::span<const std::uint64_t> mask(std::size_t k) const {
    return {bits.data() + k * words, words};
  }
  std::size_t voxels() const { return popcount({bits.data(), bits.size()}); }
  bool operator==(const BlockMasks& o) const = default;
};

// A primitive's masks shared by the regions that count them: identified by address.
using MaskList = std::shared_ptr<const BlockMasks>;

// The masks of `voxels` (sorted by block, then index; repeats allowed).
BlockMasks masksOf(std::span<const VoxelRef> voxels, std::size_t voxels_per_block);

// The voxels of `masks`, sorted by block then index (for tests and checks).
std::vector<VoxelRef> voxelsOf(const BlockMasks& masks);

// Builds masks from voxels given in any block order (a tube's, row by row): a voxel's block
// is looked up among the few seen so far, starting with the last one's.
class MaskBuilder {
 public:
  void begin(std::size_t voxels_per_block);
  void add(const places::BlockIndex& block, std::uint32_t linear);
  // The masks, blocks sorted; the builder is empty after.
  BlockMasks finish();

 private:
  std::size_t words_ = 0;
  std::vector<places::BlockIndex> blocks_;  // in order of first voxel
  std::vector<std::uint64_t> bits_;
  std::size_t last_ = 0;
  std::vector<std::size_t> order_;  // scratch of finish()
};

}  // namespace dsgx::planner::detail
