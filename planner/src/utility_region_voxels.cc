#include "utility_region_voxels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>

namespace dsgx::planner::detail {
namespace {

bool byAddress(const VoxelList& a, const VoxelList& b) {
  return std::less<const std::vector<VoxelRef>*>()(a.get(), b.get());
}

}  // namespace

std::vector<std::uint16_t> CountPool::take(std::size_t size) {
  if (free_.empty() || free_.back().size() != size) return std::vector<std::uint16_t>(size, 0);
  std::vector<std::uint16_t> a = std::move(free_.back());
  free_.pop_back();
  return a;
}

void CountPool::give(std::vector<std::uint16_t>&& zeroed) {
  if (free_.size() < kMaxArrays) free_.push_back(std::move(zeroed));
}

bool RegionVoxels::assign(std::vector<VoxelList> lists, std::size_t voxels_per_block,
                          CountPool* pool) {
  pool_ = pool;
  std::vector<VoxelList> next = std::move(lists);
  std::erase(next, nullptr);
  std::sort(next.begin(), next.end(), byAddress);
  if (next == counted_) return false;
  // Multiset differences of the two sorted lists.
  std::vector<const std::vector<VoxelRef>*> added, removed;
  auto o = counted_.begin();
  auto n = next.begin();
  while (o != counted_.end() || n != next.end()) {
    if (n == next.end() || (o != counted_.end() && byAddress(*o, *n))) {
      removed.push_back((o++)->get());
    } else if (o == counted_.end() || byAddress(*n, *o)) {
      added.push_back((n++)->get());
    } else {
      ++o;
      ++n;
    }
  }
  if (added.size() + removed.size() < next.size()) {
    for (const auto* l : removed) count(*l, -1, voxels_per_block);
    for (const auto* l : added) count(*l, +1, voxels_per_block);
  } else {
    // Most lists changed: count the new ones afresh (the parts and their sums stay, to be
    // kept where a block's voxels come out the same).
    for (Part& part : parts_) {
      std::fill(part.count.begin(), part.count.end(), std::uint16_t{0});
      part.dirty = true;
    }
    for (const VoxelList& l : next) count(*l, +1, voxels_per_block);
  }
  counted_ = std::move(next);
  return relist();
}

void RegionVoxels::count(const std::vector<VoxelRef>& list, int delta,
                         std::size_t voxels_per_block) {
  for (auto first = list.begin(); first != list.end();) {
    Part& part = partOf(first->first, voxels_per_block);
    part.dirty = true;
    auto last = first;
    for (; last != list.end() && last->first == part.block; ++last) {
      std::uint16_t& c = part.count[last->second];
      if (delta > 0 && c == UINT16_MAX)
        throw std::logic_error("utility: more than 65535 primitives cover one voxel of a region");
      c = static_cast<std::uint16_t>(c + delta);
    }
    first = last;
  }
}

RegionVoxels::Part& RegionVoxels::partOf(const places::BlockIndex& block,
                                         std::size_t voxels_per_block) {
  auto it = std::lower_bound(parts_.begin(), parts_.end(), block,
                             [](const Part& p, const places::BlockIndex& b) { return p.block < b; });
  if (it != parts_.end() && it->block == block) return *it;
  Part part;
  part.block = block;
  if (pool_ != nullptr)
    part.count = pool_->take(voxels_per_block);
  else
    part.count.assign(voxels_per_block, 0);
  return *parts_.insert(it, std::move(part));
}

bool RegionVoxels::relist() {
  bool changed = false;
  std::vector<std::uint32_t> linear;
  for (Part& part : parts_) {
    if (!part.dirty) continue;
    part.dirty = false;
    linear.clear();
    // Sixteen counts at a time (four words ORed): most of a block is outside the region. In a
    // word the count of the lowest index is the lowest 16 bits (little endian).
    static_assert(std::endian::native == std::endian::little);
    const std::size_t size = part.count.size();
    std::size_t i = 0;
    for (; i + 16 <= size; i += 16) {
      std::uint64_t words[4];
      std::memcpy(words, part.count.data() + i, sizeof words);
      if ((words[0] | words[1] | words[2] | words[3]) == 0) continue;
      for (std::size_t k = 0; k < 4; ++k)
        for (std::uint64_t w = words[k]; w != 0;) {  // the word's non-zero counts, in order
          const int lane = std::countr_zero(w) / 16;
          linear.push_back(static_cast<std::uint32_t>(i + 4 * k + static_cast<std::size_t>(lane)));
          w &= ~(std::uint64_t{0xFFFF} << (16 * lane));
        }
    }
    for (; i < size; ++i)
      if (part.count[i] != 0) linear.push_back(static_cast<std::uint32_t>(i));
    if (linear == part.linear) continue;
    part.linear.swap(linear);
    part.version = 0;
    changed = true;
  }
  // An empty part's counts are all 0 (its list holds every voxel with a count).
  std::erase_if(parts_, [this](Part& p) {
    if (!p.linear.empty()) return false;
    if (pool_ != nullptr) pool_->give(std::move(p.count));
    return true;
  });
  return changed;
}

void RegionVoxels::release(CountPool& pool) {
  for (Part& part : parts_) {
    if (part.dirty)
      std::fill(part.count.begin(), part.count.end(), std::uint16_t{0});
    else
      for (const std::uint32_t i : part.linear) part.count[i] = 0;  // the only non-zero counts
    pool.give(std::move(part.count));
  }
  parts_.clear();
  counted_.clear();
}

RegionEntropy RegionVoxels::evaluate(BlockInterestCache& blocks, const VoxelInterest& interest) {
  const double log2 = std::log(2.0);
  RegionEntropy r;
  for (Part& part : parts_) {
    const BlockInterestCache::Entry& e = blocks.entry(part.block, part.entry);
    part.entry = &e;
    if (part.version != e.version) {
      part.version = e.version;
      part.entropy = 0.0;
      part.num_voxels = 0;
      for (const std::uint32_t i : part.linear) {
        const VoxelCode code = e.codes[i];
        if (code == VoxelCode::kNone) continue;
        bool of_interest = false;
        part.entropy += code == VoxelCode::kUnobserved
                            ? log2
                            : interest.entropy(&e.block->voxel(i), of_interest);
        ++part.num_voxels;
      }
      r.visited += part.linear.size();
    }
    r.entropy += part.entropy;
    r.num_voxels += part.num_voxels;
    r.region_voxels += part.linear.size();
  }
  return r;
}

}  // namespace dsgx::planner::detail
