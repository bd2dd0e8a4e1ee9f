#pragma once
// Integer indices of the sparse voxel grid. Distinct types for distinct concepts:
//   BlockIndex  — which block (block = N^3 voxels), in block units;
//   VoxelIndex  — a voxel's position inside its block, each coordinate in [0, N);
//   GlobalIndex — a voxel's position in the whole grid, in voxel units.
// Voxel (i, j, k) of the global grid covers [i, i+1) x [j, j+1) x [k, k+1) * voxel_size_m,
// with its centre at (i + 0.5) * voxel_size_m.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

#include <Eigen/Core>

namespace dsgx::places {

namespace detail {
// Floor division for negative coordinates (b > 0). A power-of-two b (block sides are, by
// default) is an arithmetic shift — floor division by definition in C++20 — instead of a
// division: voxel look-ups do three of these each.
inline int floorDiv(int a, int b) {
  const auto ub = static_cast<unsigned>(b);
  if ((ub & (ub - 1)) == 0) return a >> std::countr_zero(ub);
  return (a >= 0) ? a / b : -((-a + b - 1) / b);
}

template <typename Tag>
struct Index3 {
  int x = 0, y = 0, z = 0;
  Index3() = default;
  Index3(int x_, int y_, int z_) : x(x_), y(y_), z(z_) {}
  friend bool operator==(const Index3&, const Index3&) = default;
  friend auto operator<=>(const Index3&, const Index3&) = default;
  Index3 operator+(const Index3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Index3 operator-(const Index3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Eigen::Vector3i vec() const { return {x, y, z}; }
};

template <typename Tag>
struct Index3Hash {
  std::size_t operator()(const Index3<Tag>& i) const {
    // Large primes (Teschner et al.'s spatial hash); unsigned arithmetic wraps.
    return (static_cast<std::size_t>(static_cast<std::uint32_t>(i.x)) * 73856093u) ^
           (static_cast<std::size_t>(static_cast<std::uint32_t>(i.y)) * 19349669u) ^
           (static_cast<std::size_t>(static_cast<std::uint32_t>(i.z)) * 83492791u);
  }
};

struct BlockTag {};
struct VoxelTag {};
struct GlobalTag {};
}  // namespace detail

using BlockIndex = detail::Index3<detail::BlockTag>;
using VoxelIndex = detail::Index3<detail::VoxelTag>;
using GlobalIndex = detail::Index3<detail::GlobalTag>;
using BlockIndexHash = detail::Index3Hash<detail::BlockTag>;
using GlobalIndexHash = detail::Index3Hash<detail::GlobalTag>;

// Grid geometry shared by every layer of one map.
struct GridGeometry {
  double voxel_size_m = 0.10;
  int voxels_per_side = 16;  // block side in voxels

  double blockSizeM() const { return voxel_size_m * voxels_per_side; }

  GlobalIndex globalIndexOf(const Eigen::Vector3d& p_world) const {
    return {static_cast<int>(std::floor(p_world.x() / voxel_size_m)),
            static_cast<int>(std::floor(p_world.y() / voxel_size_m)),
            static_cast<int>(std::floor(p_world.z() / voxel_size_m))};
  }
  Eigen::Vector3d centerOf(const GlobalIndex& g) const {
    return {(g.x + 0.5) * voxel_size_m, (g.y + 0.5) * voxel_size_m, (g.z + 0.5) * voxel_size_m};
  }
  BlockIndex blockOf(const GlobalIndex& g) const {
    return {detail::floorDiv(g.x, voxels_per_side), detail::floorDiv(g.y, voxels_per_side),
            detail::floorDiv(g.z, voxels_per_side)};
  }
  VoxelIndex voxelOf(const GlobalIndex& g) const {
    const BlockIndex b = blockOf(g);
    return {g.x - b.x * voxels_per_side, g.y - b.y * voxels_per_side, g.z - b.z * voxels_per_side};
  }
  GlobalIndex globalOf(const BlockIndex& b, const VoxelIndex& v) const {
    return {b.x * voxels_per_side + v.x, b.y * voxels_per_side + v.y, b.z * voxels_per_side + v.z};
  }
  std::size_t linear(const VoxelIndex& v) const {
    return static_cast<std::size_t>(v.x) +
           static_cast<std::size_t>(voxels_per_side) *
               (static_cast<std::size_t>(v.y) + static_cast<std::size_t>(voxels_per_side) * v.z);
  }
  VoxelIndex fromLinear(std::size_t i) const {
    const auto n = static_cast<std::size_t>(voxels_per_side);
    return {static_cast<int>(i % n), static_cast<int>((i / n) % n), static_cast<int>(i / (n * n))};
  }
};

}  // namespace dsgx::places
