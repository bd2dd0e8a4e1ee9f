#pragma once
// A sparse layer of voxels: a hash map from BlockIndex to blocks of N^3 voxels of type V.
// Every layer of one map (TSDF, occupancy, semantics, ESDF) shares one GridGeometry, so the
// same GlobalIndex addresses the same cube of space in each.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "dsgx/places/index.h"

namespace dsgx::places {

template <typename V>
class Block {
 public:
  explicit Block(const GridGeometry& g, BlockIndex index)
      : index_(index), voxels_(static_cast<std::size_t>(g.voxels_per_side) * g.voxels_per_side *
                               g.voxels_per_side) {}
  BlockIndex index() const { return index_; }
  V& voxel(std::size_t linear) { return voxels_[linear]; }
  const V& voxel(std::size_t linear) const { return voxels_[linear]; }
  std::vector<V>& voxels() { return voxels_; }
  const std::vector<V>& voxels() const { return voxels_; }
  // Set by integration when a voxel changed; cleared by consumers (mesher, ESDF).
  bool updated = false;
  // Blocks outside the active window are frozen: kept, not updated while outside.
  bool frozen = false;
  // Incremented by integration each time any voxel of the block changes, so several
  // consumers (mesher, ESDF) can each tell what changed since they last looked without
  // sharing the single `updated` flag.
  std::uint64_t generation = 0;

 private:
  BlockIndex index_;
  std::vector<V> voxels_;
};

template <typename V>
class Layer {
 public:
  explicit Layer(GridGeometry g) : geometry_(g) {}
  const GridGeometry& geometry() const { return geometry_; }

  // nullptr when the block was never allocated.
  Block<V>* findBlock(const BlockIndex& b) {
    auto it = blocks_.find(b);
    return it == blocks_.end() ? nullptr : it->second.get();
  }
  const Block<V>* findBlock(const BlockIndex& b) const {
    auto it = blocks_.find(b);
    return it == blocks_.end() ? nullptr : it->second.get();
  }
  Block<V>& allocateBlock(const BlockIndex& b) {
    auto& slot = blocks_[b];
    if (!slot) slot = std::make_unique<Block<V>>(geometry_, b);
    return *slot;
  }
  // nullptr when the voxel's block is not allocated.
  V* findVoxel(const GlobalIndex& g) {
    Block<V>* b = findBlock(geometry_.blockOf(g));
    return b ? &b->voxel(geometry_.linear(geometry_.voxelOf(g))) : nullptr;
  }
  const V* findVoxel(const GlobalIndex& g) const {
    const Block<V>* b = findBlock(geometry_.blockOf(g));
    return b ? &b->voxel(geometry_.linear(geometry_.voxelOf(g))) : nullptr;
  }
  V& allocateVoxel(const GlobalIndex& g) {
    return allocateBlock(geometry_.blockOf(g)).voxel(geometry_.linear(geometry_.voxelOf(g)));
  }
  void removeBlock(const BlockIndex& b) { blocks_.erase(b); }
  std::size_t blockCount() const { return blocks_.size(); }
  // Block indices in a deterministic (sorted) order, for reproducible iteration.
  std::vector<BlockIndex> sortedBlockIndices() const {
    std::vector<BlockIndex> out;
    out.reserve(blocks_.size());
    for (const auto& [k, v] : blocks_) out.push_back(k);
    std::sort(out.begin(), out.end());
    return out;
  }
  const std::unordered_map<BlockIndex, std::unique_ptr<Block<V>>, BlockIndexHash>& blocks() const {
    return blocks_;
  }

 private:
  GridGeometry geometry_;
  std::unordered_map<BlockIndex, std::unique_ptr<Block<V>>, BlockIndexHash> blocks_;
};

}  // namespace dsgx::places
