#include "utility_blocks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "utility_block_masks.h"

namespace dsgx::planner::detail {
namespace {

using places::BlockIndex;

constexpr std::uint64_t kAbsent = std::numeric_limits<std::uint64_t>::max();

constexpr std::uint8_t kObserved = 1;
constexpr std::uint8_t kFree = 2;       // observed, p <= free_max
constexpr std::uint8_t kUncertain = 4;  // observed, free_max < p < occupied_min
constexpr std::uint8_t kOccupied = 8;   // observed, p >= occupied_min

// The six face neighbours, in the order of Entry::generations[1..6].
const std::array<BlockIndex, 6> kFaces = {BlockIndex(1, 0, 0),  BlockIndex(-1, 0, 0),
                                          BlockIndex(0, 1, 0),  BlockIndex(0, -1, 0),
                                          BlockIndex(0, 0, 1),  BlockIndex(0, 0, -1)};

std::uint8_t flagsOf(const places::OccupancyVoxel& v, const VoxelInterest& interest) {
  if (!v.observed) return 0;
  const double p = occupancyProbability(v);
  if (p <= interest.free_max) return kObserved | kFree;
  if (p >= interest.occupied_min) return kObserved | kOccupied;
  return kObserved | kUncertain;
}

}  // namespace

void BlockInterestCache::beginUpdate(const OccupancyLayer& layer) {
  layer_ = &layer;
  ++stamp_;
  recomputed_ = 0;
}

std::uint64_t BlockInterestCache::generationOf(const BlockIndex& b) const {
  const auto* block = layer_->findBlock(b);
  return block ? block->generation : kAbsent;
}

BlockInterestCache::Local& BlockInterestCache::local(const BlockIndex& b) {
  const auto* block = layer_->findBlock(b);
  const std::uint64_t generation = block ? block->generation : kAbsent;
  auto [it, inserted] = locals_.try_emplace(b);
  Local& l = it->second;
  l.used = stamp_;
  if (!inserted && l.generation == generation) return l;
  l.generation = generation;
  l.flags.clear();
  if (block) {
    l.flags.resize(block->voxels().size());
    for (std::size_t i = 0; i < l.flags.size(); ++i) l.flags[i] = flagsOf(block->voxel(i), interest_);
  }
  return l;
}

const BlockInterestCache::Entry& BlockInterestCache::entry(const BlockIndex& b,
                                                           const Entry* hint) {
  if (hint != nullptr && hint->checked == stamp_) return *hint;
  auto [it, inserted] = entries_.try_emplace(b);
  Entry& e = it->second;
  if (!inserted && e.checked == stamp_) return e;
  e.checked = stamp_;
  std::array<std::uint64_t, 7> generations{};
  generations.fill(0);
  e.block = layer_->findBlock(b);
  generations[0] = e.block ? e.block->generation : kAbsent;
  if (interest_.frontier_only)
    for (std::size_t f = 0; f < kFaces.size(); ++f) generations[f + 1] = generationOf(b + kFaces[f]);
  const bool stale = inserted || generations != e.generations;
  if (!stale) {
    // The locals this entry was computed from stay in use (endUpdate keeps them); they are at
    // the same generations, so nothing in them needs reading.
    for (Local* l : e.locals)
      if (l != nullptr) l->used = stamp_;
    return e;
  }
  Local& own = local(b);
  std::array<const Local*, 6> faces{};
  e.locals.fill(nullptr);
  e.locals[0] = &own;
  if (interest_.frontier_only)
    for (std::size_t f = 0; f < kFaces.size(); ++f) {
      Local& l = local(b + kFaces[f]);
      faces[f] = &l;
      e.locals[f + 1] = &l;
    }

  ++recomputed_;
  e.generations = generations;
  e.version = next_version_++;
  const int n = layer_->geometry().voxels_per_side;
  const std::size_t count = static_cast<std::size_t>(n) * n * n;
  const std::size_t words = maskWords(count);
  e.unobserved.assign(words, 0);
  e.uncertain.assign(words, 0);
  const auto flagAt = [&](const Local& l, std::size_t i) -> std::uint8_t {
    return l.flags.empty() ? 0 : l.flags[i];
  };
  // Whether the face neighbour (x + dx, ...) is observed free; crosses into the neighbour
  // block at the faces.
  const auto freeNeighbour = [&](int x, int y, int z) {
    const int c[3] = {x, y, z};
    for (std::size_t f = 0; f < kFaces.size(); ++f) {
      const int d[3] = {kFaces[f].x, kFaces[f].y, kFaces[f].z};
      int q[3] = {c[0] + d[0], c[1] + d[1], c[2] + d[2]};
      const Local* l = &own;
      for (int a = 0; a < 3; ++a) {
        if (q[a] < 0 || q[a] >= n) {
          l = faces[f];  // across the face: the neighbour block's opposite face
          q[a] -= d[a] * n;
        }
      }
      const std::size_t i = static_cast<std::size_t>(q[0]) +
                            static_cast<std::size_t>(n) *
                                (static_cast<std::size_t>(q[1]) + static_cast<std::size_t>(n) * q[2]);
      if (flagAt(*l, i) & kFree) return true;
    }
    return false;
  };
  std::size_t linear = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++linear) {
        const std::uint8_t f = flagAt(own, linear);
        const std::uint64_t bit = std::uint64_t{1} << (linear % 64);
        if (f & kUncertain) {
          e.uncertain[linear / 64] |= bit;
        } else if (!(f & kObserved) && (!interest_.frontier_only || freeNeighbour(x, y, z))) {
          e.unobserved[linear / 64] |= bit;
        }
      }
  return e;
}

bool BlockInterestCache::anySettledOccupied(std::span<const VoxelRef> voxels) {
  if (voxels.empty()) return false;
  const Local& l = local(voxels.front().first);
  if (l.flags.empty()) return false;
  for (const VoxelRef& v : voxels)
    if (l.flags[v.second] & kOccupied) return true;
  return false;
}

bool BlockInterestCache::anySettledOccupied(const BlockIndex& b, std::span<const VoxelRef> voxels,
                                            GenerationRef& generation) {
  GenerationRef& record = generations_[b];
  if (!record) {
    record = std::make_shared<Generation>();
    record->block = b;
    record->value = record->full_value = generationOf(b);
    record->stamp = stamp_;
  }
  generation = record;
  return anySettledOccupied(*record, voxels);
}

bool BlockInterestCache::anySettledOccupied(Generation& record, std::span<const VoxelRef> voxels) {
  generationNow(record);
  refreshOccupied(record);
  if (record.occupied.empty()) return false;
  for (const VoxelRef& v : voxels)
    if ((record.occupied[v.second / 64] >> (v.second % 64)) & 1) return true;
  return false;
}

void BlockInterestCache::refreshOccupied(Generation& g) const {
  if (g.has_occupied && g.occupied_for == g.value) return;
  g.has_occupied = true;
  g.occupied_for = g.value;
  g.occupied.clear();
  const auto* block = layer_->findBlock(g.block);
  if (!block) return;
  const std::size_t count = block->voxels().size();
  g.occupied.assign(maskWords(count), 0);
  for (std::size_t i = 0; i < count; ++i)
    if (flagsOf(block->voxel(i), interest_) & kOccupied) g.occupied[i / 64] |= std::uint64_t{1} << (i % 64);
}

std::uint64_t BlockInterestCache::generationNow(Generation& g) const {
  if (g.stamp != stamp_) {
    g.value = generationOf(g.block);
    g.stamp = stamp_;
  }
  return g.value;
}

void BlockInterestCache::listChanged() {
  changed_.clear();
  for (auto& [block, record] : generations_) {
    record->value = generationOf(block);
    record->stamp = stamp_;
    if (record->value != record->full_value) changed_.push_back(block);
    record->full_value = record->value;
  }
}

void BlockInterestCache::endUpdate() {
  for (auto it = entries_.begin(); it != entries_.end();)
    it = it->second.checked == stamp_ ? std::next(it) : entries_.erase(it);
  for (auto it = locals_.begin(); it != locals_.end();)
    it = it->second.used == stamp_ ? std::next(it) : locals_.erase(it);
  if (stamp_ % kRecordSweep == 0)
    for (auto it = generations_.begin(); it != generations_.end();)
      it = it->second.use_count() > 1 ? std::next(it) : generations_.erase(it);
}

void BlockInterestCache::clear() {
  entries_.clear();
  locals_.clear();
  generations_.clear();
  changed_.clear();
}

}  // namespace dsgx::planner::detail
