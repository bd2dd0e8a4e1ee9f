#include "dsgx/places/observed_area.h"

#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace dsgx::places {
namespace {

std::uint64_t columnKey(int x, int y) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
         static_cast<std::uint32_t>(y);
}

}  // namespace

double observedFloorAreaM2(const VoxelMap& map, double floor_z_m, double band_m) {
  const GridGeometry& g = map.geometry();
  const double v = g.voxel_size_m;
  const int z_lo = static_cast<int>(std::floor((floor_z_m - band_m) / v));
  const int z_hi = static_cast<int>(std::floor((floor_z_m + band_m) / v));
  const int n = g.voxels_per_side;
  std::unordered_set<std::uint64_t> columns;
  for (const auto& [block_index, block] : map.occupancy().blocks()) {
    const int bz0 = block_index.z * n;
    if (bz0 + n - 1 < z_lo || bz0 > z_hi) continue;
    for (int z = std::max(0, z_lo - bz0); z <= std::min(n - 1, z_hi - bz0); ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          if (!block->voxel(g.linear(VoxelIndex{x, y, z})).observed) continue;
          columns.insert(columnKey(block_index.x * n + x, block_index.y * n + y));
        }
  }
  return static_cast<double>(columns.size()) * v * v;
}

}  // namespace dsgx::places
