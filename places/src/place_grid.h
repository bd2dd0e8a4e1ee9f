#pragma once
// Internal to the place extractor: a sparse per-voxel value grid stored as dense blocks (one
// per GridGeometry block), with a one-block lookup cache — neighbour queries mostly stay in
// their block, so most skip the hash map. Single-threaded; blocks are never freed (clear()).
#include <memory>
#include <unordered_map>
#include <vector>

#include "dsgx/places/index.h"

namespace dsgx::places::place_detail {

template <typename T>
class VoxelGrid {
 public:
  explicit VoxelGrid(int voxels_per_side = 8, T empty = T{}) { reset(voxels_per_side, empty); }

  void reset(int voxels_per_side, T empty = T{}) {
    n_ = voxels_per_side;
    empty_ = empty;
    blocks_.clear();
    last_ = nullptr;
  }
  // The value at g, or `empty` when g's block was never written.
  T get(const GlobalIndex& g) const {
    const std::vector<T>* b = block(blockOf(g));
    return b ? (*b)[linear(g)] : empty_;
  }
  // The slot of g, allocating its block (filled with `empty`).
  T& at(const GlobalIndex& g) {
    const BlockIndex bi = blockOf(g);
    std::vector<T>* b = const_cast<std::vector<T>*>(block(bi));
    if (!b) {
      auto& slot = blocks_[bi];
      slot = std::make_unique<std::vector<T>>(static_cast<std::size_t>(n_) * n_ * n_, empty_);
      b = slot.get();
      last_ = nullptr;
    }
    return (*b)[linear(g)];
  }

 private:
  BlockIndex blockOf(const GlobalIndex& g) const {
    return {detail::floorDiv(g.x, n_), detail::floorDiv(g.y, n_), detail::floorDiv(g.z, n_)};
  }
  std::size_t linear(const GlobalIndex& g) const {
    const int x = g.x - detail::floorDiv(g.x, n_) * n_;
    const int y = g.y - detail::floorDiv(g.y, n_) * n_;
    const int z = g.z - detail::floorDiv(g.z, n_) * n_;
    return static_cast<std::size_t>(x + n_ * (y + n_ * z));
  }
  const std::vector<T>* block(const BlockIndex& b) const {
    if (last_ && last_index_ == b) return last_;
    const auto it = blocks_.find(b);
    if (it == blocks_.end()) return nullptr;
    last_index_ = b;
    last_ = it->second.get();
    return last_;
  }

  int n_ = 8;
  T empty_{};
  std::unordered_map<BlockIndex, std::unique_ptr<std::vector<T>>, BlockIndexHash> blocks_;
  mutable BlockIndex last_index_;
  mutable const std::vector<T>* last_ = nullptr;
};

}  // namespace dsgx::places::place_detail
