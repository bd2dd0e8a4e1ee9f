#include "utility_block_masks.h"

#include <algorithm>
#include <bit>

namespace dsgx::planner::detail {

std::size_t popcount(std::span<const std::uint64_t> mask) {
  std::size_t n = 0;
  for (const std::uint64_t w : mask) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

BlockMasks masksOf(std::span<const VoxelRef> voxels, std::size_t voxels_per_block) {
  BlockMasks m;
  m.words = maskWords(voxels_per_block);
  for (const auto& [block, linear] : voxels) {
    if (m.blocks.empty() || !(m.blocks.back() == block)) {
      m.blocks.push_back(block);
      m.bits.resize(m.bits.size() + m.words, 0);
    }
    m.bits[m.bits.size() - m.words + linear / 64] |= std::uint64_t{1} << (linear % 64);
  }
  return m;
}

std::vector<VoxelRef> voxelsOf(const BlockMasks& masks) {
  std::vector<VoxelRef> out;
  for (std::size_t k = 0; k < masks.blocks.size(); ++k) {
    const auto mask = masks.mask(k);
    for (std::size_t w = 0; w < mask.size(); ++w)
      for (std::uint64_t bits = mask[w]; bits != 0; bits &= bits - 1)
        out.emplace_back(masks.blocks[k],
                         static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(std::countr_zero(bits))));
  }
  return out;
}

void MaskBuilder::begin(std::size_t voxels_per_block) {
  words_ = maskWords(voxels_per_block);
  blocks_.clear();
  bits_.clear();
  last_ = 0;
}

void MaskBuilder::add(const places::BlockIndex& block, std::uint32_t linear) {
  if (last_ >= blocks_.size() || !(blocks_[last_] == block)) {
    auto it = std::find(blocks_.begin(), blocks_.end(), block);
    last_ = static_cast<std::size_t>(it - blocks_.begin());
    if (it == blocks_.end()) {
      blocks_.push_back(block);
      bits_.resize(bits_.size() + words_, 0);
    }
  }
  bits_[last_ * words_ + linear / 64] |= std::uint64_t{1} << (linear % 64);
}

BlockMasks MaskBuilder::finish() {
  order_.resize(blocks_.size());
  for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(),
            [this](std::size_t a, std::size_t b) { return blocks_[a] < blocks_[b]; });
  BlockMasks m;
  m.words = words_;
  m.blocks.reserve(order_.size());
  m.bits.reserve(bits_.size());
  for (const std::size_t k : order_) {
    m.blocks.push_back(blocks_[k]);
    m.bits.insert(m.bits.end(), bits_.begin() + static_cast<std::ptrdiff_t>(k * words_),
                  bits_.begin() + static_cast<std::ptrdiff_t>((k + 1) * words_));
  }
  blocks_.clear();
  bits_.clear();
  last_ = 0;
  return m;
}

}  // namespace dsgx::planner::detail
