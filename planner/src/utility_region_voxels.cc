#include "utility_region_voxels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace dsgx::planner::detail {
namespace {

bool byAddress(const MaskList& a, const MaskList& b) {
  return std::less<const BlockMasks*>()(a.get(), b.get());
}

// The lists of `next` not in `counted` and those of `counted` not in `next` (both sorted by
// address, multisets).
std::vector<const BlockMasks*> difference(const std::vector<MaskList>& counted,
                                          const std::vector<MaskList>& next) {
  std::vector<const BlockMasks*> changed;
  auto o = counted.begin();
  auto n = next.begin();
  while (o != counted.end() || n != next.end()) {
    if (n == next.end() || (o != counted.end() && byAddress(*o, *n))) {
      changed.push_back((o++)->get());
    } else if (o == counted.end() || byAddress(*n, *o)) {
      changed.push_back((n++)->get());
    } else {
      ++o;
      ++n;
    }
  }
  return changed;
}

}  // namespace

PartSum sumPart(std::span<const std::uint64_t> mask, const BlockInterestCache::Entry& e,
                const VoxelInterest& interest) {
  static const double kLog2 = std::log(2.0);
  if (e.unobserved.size() != mask.size() || e.uncertain.size() != mask.size())
    throw std::logic_error("utility: a region's block mask and the block entry differ in size");
  PartSum s;
  for (std::size_t w = 0; w < mask.size(); ++w) {
    const std::uint64_t unobserved = mask[w] & e.unobserved[w];
    for (std::uint64_t bits = unobserved | (mask[w] & e.uncertain[w]); bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      if ((unobserved >> b) & 1) {
        s.entropy += kLog2;
      } else {
        bool of_interest = false;
        s.entropy += interest.entropy(&e.block->voxel(64 * w + static_cast<std::size_t>(b)), of_interest);
      }
      ++s.num_voxels;
    }
  }
  return s;
}

bool RegionVoxels::assign(std::vector<MaskList> lists, std::size_t words) {
  std::vector<MaskList> next = std::move(lists);
  std::erase(next, nullptr);
  std::sort(next.begin(), next.end(), byAddress);
  for (const MaskList& l : next)
    if (l->words != words) throw std::logic_error("utility: a voxel mask of another block size");
  if (words != words_) {  // another grid: nothing kept
    counted_.clear();
    parts_.clear();
    bits_.clear();
    words_ = words;
  }
  if (next == counted_) return false;
  const std::vector<const BlockMasks*> changed = difference(counted_, next);
  // Most lists changed: every block is re-ORed (parts whose mask comes out the same keep
  // their sums).
  touchedBlocks(changed, changed.size() >= next.size(), next);
  orTouched(next);
  counted_ = std::move(next);
  return mergeTouched();
}

void RegionVoxels::touchedBlocks(const std::vector<const BlockMasks*>& changed, bool all,
                                 const std::vector<MaskList>& next) {
  touched_.clear();
  if (all) {
    for (const MaskList& l : next) touched_.insert(touched_.end(), l->blocks.begin(), l->blocks.end());
    for (const Part& p : parts_) touched_.push_back(p.block);
  } else {
    for (const BlockMasks* l : changed)
      touched_.insert(touched_.end(), l->blocks.begin(), l->blocks.end());
  }
  sortTouched();
}

void RegionVoxels::sortTouched() {
  box_valid_ = false;
  if (touched_.empty()) return;
  places::BlockIndex lo = touched_.front(), hi = touched_.front();
  for (const places::BlockIndex& b : touched_) {
    lo = {std::min(lo.x, b.x), std::min(lo.y, b.y), std::min(lo.z, b.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }
  // Extents as 64-bit (far blocks would overflow int), the box at most 4 cells per block.
  const std::int64_t nx = std::int64_t{hi.x} - lo.x + 1, ny = std::int64_t{hi.y} - lo.y + 1,
                     nz = std::int64_t{hi.z} - lo.z + 1;
  const std::int64_t limit = std::max<std::int64_t>(64, 4 * static_cast<std::int64_t>(touched_.size()));
  if (nx > limit || ny > limit || nz > limit || nx * ny > limit || nx * ny * nz > limit) {
    std::sort(touched_.begin(), touched_.end());
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
    return;
  }
  box_lo_ = lo;
  box_ny_ = static_cast<int>(ny);
  box_nz_ = static_cast<int>(nz);
  box_cells_ = static_cast<std::size_t>(nx * ny * nz);
  box_valid_ = true;
  box_.assign(box_cells_, kNone);
  for (const places::BlockIndex& b : touched_) box_[boxCell(b)] = 0;  // marked
  touched_.clear();
  for (std::size_t c = 0; c < box_cells_; ++c) {
    if (box_[c] == kNone) continue;
    box_[c] = static_cast<std::uint32_t>(touched_.size());
    const auto z = static_cast<int>(c % static_cast<std::size_t>(box_nz_));
    const auto y = static_cast<int>(c / static_cast<std::size_t>(box_nz_) % static_cast<std::size_t>(box_ny_));
    const auto x = static_cast<int>(c / (static_cast<std::size_t>(box_nz_) * static_cast<std::size_t>(box_ny_)));
    touched_.emplace_back(box_lo_.x + x, box_lo_.y + y, box_lo_.z + z);
  }
}

std::size_t RegionVoxels::boxCell(const places::BlockIndex& b) const {
  const std::int64_t x = std::int64_t{b.x} - box_lo_.x, y = std::int64_t{b.y} - box_lo_.y,
                     z = std::int64_t{b.z} - box_lo_.z;
  if (x < 0 || y < 0 || z < 0 || y >= box_ny_ || z >= box_nz_) return box_cells_;
  const auto c = static_cast<std::size_t>((x * box_ny_ + y) * box_nz_ + z);
  return c < box_cells_ ? c : box_cells_;
}

std::uint32_t RegionVoxels::touchedSlot(const places::BlockIndex& b) const {
  const std::size_t c = boxCell(b);
  return c < box_cells_ ? box_[c] : kNone;
}

void RegionVoxels::orTouched(const std::vector<MaskList>& next) {
  acc_.assign(touched_.size() * words_, 0);
  const auto orInto = [this](std::size_t j, std::span<const std::uint64_t> mask) {
    std::uint64_t* acc = acc_.data() + j * words_;
    for (std::size_t w = 0; w < words_; ++w) acc[w] |= mask[w];
  };
  for (std::size_t i = 0; i < next.size(); ++i) {
    // The lists lie all over the heap: the next ones' masks are fetched while this one is ORed.
    if (i + 2 < next.size()) __builtin_prefetch(next[i + 2].get());
    if (i + 1 < next.size()) {
      __builtin_prefetch(next[i + 1]->blocks.data());
      __builtin_prefetch(next[i + 1]->bits.data());
    }
    const MaskList& l = next[i];
    if (box_valid_) {
      for (std::size_t k = 0; k < l->blocks.size(); ++k)
        if (const std::uint32_t j = touchedSlot(l->blocks[k]); j != kNone) orInto(j, l->mask(k));
      continue;
    }
    // The blocks both increasing: the shorter sequence is walked, each of its blocks searched
    // in the other from the last hit on.
    const auto& blocks = l->blocks;
    if (blocks.size() <= touched_.size()) {
      auto from = touched_.begin();
      for (std::size_t k = 0; k < blocks.size() && from != touched_.end(); ++k) {
        from = std::lower_bound(from, touched_.end(), blocks[k]);
        if (from != touched_.end() && *from == blocks[k])
          orInto(static_cast<std::size_t>(from - touched_.begin()), l->mask(k));
      }
    } else {
      auto from = blocks.begin();
      for (std::size_t j = 0; j < touched_.size() && from != blocks.end(); ++j) {
        from = std::lower_bound(from, blocks.end(), touched_[j]);
        if (from != blocks.end() && *from == touched_[j])
          orInto(j, l->mask(static_cast<std::size_t>(from - blocks.begin())));
      }
    }
  }
}

bool RegionVoxels::mergeTouched() {
  next_parts_.clear();
  next_bits_.clear();
  bool changed = false;
  const auto keep = [&](std::size_t i) {
    next_parts_.push_back(parts_[i]);
    const auto m = mask(i);
    next_bits_.insert(next_bits_.end(), m.begin(), m.end());
  };
  std::size_t i = 0, j = 0;
  while (i < parts_.size() || j < touched_.size()) {
    if (j == touched_.size() || (i < parts_.size() && parts_[i].block < touched_[j])) {
      keep(i++);
      continue;
    }
    const bool existed = i < parts_.size() && parts_[i].block == touched_[j];
    const std::span<const std::uint64_t> acc(acc_.data() + j * words_, words_);
    const std::size_t voxels = popcount(acc);
    if (existed && voxels == parts_[i].voxels && std::equal(acc.begin(), acc.end(), mask(i).begin())) {
      keep(i);
    } else if (voxels > 0) {
      Part part;
      part.block = touched_[j];
      part.voxels = voxels;
      next_parts_.push_back(part);
      next_bits_.insert(next_bits_.end(), acc.begin(), acc.end());
      changed = true;
    } else {
      changed = changed || existed;
    }
    if (existed) ++i;
    ++j;
  }
  parts_.swap(next_parts_);
  bits_.swap(next_bits_);
  return changed;
}

RegionEntropy RegionVoxels::evaluate(BlockInterestCache& blocks, const VoxelInterest& interest) {
  RegionEntropy r;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    Part& part = parts_[k];
    const BlockInterestCache::Entry& e = blocks.entry(part.block, part.entry);
    part.entry = &e;
    if (part.version != e.version) {
      part.version = e.version;
      const PartSum s = sumPart(mask(k), e, interest);
      part.entropy = s.entropy;
      part.num_voxels = s.num_voxels;
      r.visited += part.voxels;
    }
    r.entropy += part.entropy;
    r.num_voxels += part.num_voxels;
    r.region_voxels += part.voxels;
  }
  return r;
}

}  // namespace dsgx::planner::detail
