#pragma once
// Per-block cache of what each occupancy voxel contributes to the utility's regions of
// interest (utility.h), shared by every region that overlaps the block. Private to planner/src.
//
// A block's entry is valid while its own Block::generation and, with frontier_only, its six
// face neighbours' generations are unchanged (an unobserved voxel on a block face is of
// interest when the voxel across the face is observed free). Each recomputation gives the
// entry a new `version`, so that a region's cached partial sum over the block can tell whether
// it is stale without looking at voxels. An entry holds its voxels of interest as two bit masks
// (utility_block_masks.h): a region's part of the block is ANDed with them.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"
#include "utility_regions.h"

namespace dsgx::planner::detail {

class BlockInterestCache {
  struct Local;  // below: one block's per-voxel flags

 public:
  using OccupancyLayer = places::Layer<places::OccupancyVoxel>;

  struct Entry {
    std::uint64_t version = 0;  // > 0; changes whenever the masks may have changed
    const places::Block<places::OccupancyVoxel>* block = nullptr;  // null: not allocated
    // Masks by linear voxel index (maskWords words each). Unobserved and of interest (at the
    // frontier when frontier_only): log 2 each. Observed with free_max < p < occupied_min: the
    // binary entropy of p. Settled voxels are in neither.
    std::vector<std::uint64_t> unobserved;
    std::vector<std::uint64_t> uncertain;
    std::array<std::uint64_t, 7> generations{};  // own, then the 6 face neighbours
    std::uint64_t checked = 0;  // the update stamp of the last validation
    // The per-voxel flags it was computed from, in the order of `generations` (null: not
    // read). Kept in use through these while the entry is (no look-up); a Local outlives
    // every entry pointing at it (endUpdate drops unused entries with the unused Locals).
    std::array<Local*, 7> locals{};
  };

  explicit BlockInterestCache(const VoxelInterest& interest) : interest_(interest) {}

  // Starts an update over `layer`: entries are validated at most once per update.
  void beginUpdate(const OccupancyLayer& layer);
  // The up-to-date entry of block `b` (computed when missing or stale). `hint`, when not
  // null, is the entry an earlier call returned for `b` (entries live until endUpdate drops
  // those not asked for during the update): once validated this update, it is returned
  // without a look-up.
  const Entry& entry(const places::BlockIndex& b, const Entry* hint = nullptr);
  // Whether any of the voxels (all in one block) is observed with p >= occupied_min.
  bool anySettledOccupied(std::span<const VoxelRef> voxels);
  // A block's Block::generation read from the layer at most once per update, however many
  // segments' blocking checks ask (they hold the record: no look-up to re-validate them).
  struct Generation {
    places::BlockIndex block;
    std::uint64_t value = 0;  // generationOf(block) at update `stamp`
    std::uint64_t stamp = 0;
    std::uint64_t full_value = 0;  // the generation at the last listChanged() (or at creation)
    // The block's settled occupied voxels (p >= occupied_min) as a mask (maskWords words;
    // empty: the block is not allocated), for generation `occupied_for` (the blocking checks
    // read it: one look-up per block, no per-voxel flags).
    std::vector<std::uint64_t> occupied;
    std::uint64_t occupied_for = 0;
    bool has_occupied = false;
  };
  using GenerationRef = std::shared_ptr<Generation>;
  // The same for voxels of block `b`, also giving b's generation record (its value current).
  bool anySettledOccupied(const places::BlockIndex& b, std::span<const VoxelRef> voxels,
                          GenerationRef& generation);
  // The same through the block's record (a segment's re-check holds it: no look-up).
  bool anySettledOccupied(Generation& record, std::span<const VoxelRef> voxels);
  // The record's block's generation in the layer of this update.
  std::uint64_t generationNow(Generation& g) const;
  // The block's Block::generation in the layer of this update (a constant when absent).
  std::uint64_t generationOf(const places::BlockIndex& b) const;
  // At a full update's start (after beginUpdate): re-reads every record's generation and lists
  // the blocks whose generation differs from the last call's (records created since: from
  // their creation's). A segment's blocking depends only on blocks it holds records of, so a
  // segment none of whose blocks is listed is unchanged since the last full update.
  void listChanged();
  const std::vector<places::BlockIndex>& changed() const { return changed_; }
  // Forgets the entries not used since beginUpdate (bounds memory to the regions' blocks).
  void endUpdate();
  void clear();

  std::size_t blocksRecomputed() const { return recomputed_; }

 private:
  // Per-voxel flags of one block, valid for one generation of it.
  struct Local {
    std::uint64_t generation = 0;
    std::vector<std::uint8_t> flags;  // empty: block not allocated (every voxel unobserved)
    std::uint64_t used = 0;
  };
  Local& local(const places::BlockIndex& b);
  // Brings the record's occupied mask to its current generation.
  void refreshOccupied(Generation& g) const;

  VoxelInterest interest_;
  const OccupancyLayer* layer_ = nullptr;
  std::uint64_t stamp_ = 0;
  std::uint64_t next_version_ = 1;
  std::size_t recomputed_ = 0;  // this update
  std::unordered_map<places::BlockIndex, Entry, places::BlockIndexHash> entries_;
  std::unordered_map<places::BlockIndex, Local, places::BlockIndexHash> locals_;
  // Records handed out; those no segment holds any more are dropped every kRecordSweep updates.
  static constexpr std::uint64_t kRecordSweep = 16;
  std::unordered_map<places::BlockIndex, GenerationRef, places::BlockIndexHash> generations_;
  std::vector<places::BlockIndex> changed_;  // listChanged()'s
};

}  // namespace dsgx::planner::detail
