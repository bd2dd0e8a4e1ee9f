#include "dsgx/places/frontier_voxels.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <unordered_set>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "dsgx/core/error.h"

namespace dsgx::places {


namespace {

std::vector<GlobalIndex> neighbourOffsets(bool use_26) {
  std::vector<GlobalIndex> out;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (n == 0 || (!use_26 && n != 1)) continue;
        out.emplace_back(dx, dy, dz);
      }
  return out;
}

const std::vector<GlobalIndex>& offsets(bool use_26) {
  static const std::vector<GlobalIndex> k6 = neighbourOffsets(false);
  static const std::vector<GlobalIndex> k26 = neighbourOffsets(true);
  return use_26 ? k26 : k6;
}

// A set of voxels that can only lose members (clustering's "unvisited"): a bit per cell of
// the voxels' bounding box (one more cell on each side, so that a neighbour's test needs no
// bounds check), or a hash set when that box would exceed kMaxCells.
class VoxelSet {
 public:
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 28;  // 32 MiB of bits

  explicit VoxelSet(const std::vector<GlobalIndex>& members) {
    if (members.empty()) return;
    GlobalIndex lo = members.front(), hi = members.front();
    for (const GlobalIndex& g : members) {
      lo = {std::min(lo.x, g.x), std::min(lo.y, g.y), std::min(lo.z, g.z)};
      hi = {std::max(hi.x, g.x), std::max(hi.y, g.y), std::max(hi.z, g.z)};
    }
    lo_ = {lo.x - 1, lo.y - 1, lo.z - 1};
    nx_ = std::int64_t{hi.x} - lo.x + 3;
    ny_ = std::int64_t{hi.y} - lo.y + 3;
    const std::int64_t nz = std::int64_t{hi.z} - lo.z + 3;
    if (nx_ * ny_ * nz > kMaxCells) {
      hashed_.insert(members.begin(), members.end());
      return;
    }
    bits_.assign(static_cast<std::size_t>((nx_ * ny_ * nz + 63) / 64), 0);
    for (const GlobalIndex& g : members) {
      const std::size_t c = cell(g);
      bits_[c / 64] |= std::uint64_t{1} << (c % 64);
    }
    dense_ = true;
  }

  // Removes `g`; whether it was a member. `g` may lie one cell outside the members' box.
  bool erase(const GlobalIndex& g) {
    if (!dense_) return hashed_.erase(g) > 0;
    const std::size_t c = cell(g);
    const std::uint64_t bit = std::uint64_t{1} << (c % 64);
    if ((bits_[c / 64] & bit) == 0) return false;
    bits_[c / 64] &= ~bit;
    return true;
  }

 private:
  std::size_t cell(const GlobalIndex& g) const {
    return static_cast<std::size_t>((std::int64_t{g.z} - lo_.z) * ny_ * nx_ +
                                    (std::int64_t{g.y} - lo_.y) * nx_ + (g.x - lo_.x));
  }
  bool dense_ = false;
  GlobalIndex lo_{0, 0, 0};
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::uint64_t> bits_;
  std::unordered_set<GlobalIndex, places::GlobalIndexHash> hashed_;
};

// The occupancy and TSDF blocks of a block's 3 x 3 x 3 neighbourhood (null: unallocated),
// indexed (dx + 1) + 3 ((dy + 1) + 3 (dz + 1)).
struct BlockNeighbourhood {
  BlockNeighbourhood(const places::VoxelMap& map, const BlockIndex& b) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const BlockIndex nb(b.x + dx, b.y + dy, b.z + dz);
          const int c = (dx + 1) + 3 * ((dy + 1) + 3 * (dz + 1));
          occupancy[c] = map.occupancy().findBlock(nb);
          tsdf[c] = map.tsdf().findBlock(nb);
        }
  }
  std::array<const places::Block<places::OccupancyVoxel>*, 27> occupancy{};
  std::array<const places::Block<places::TsdfVoxel>*, 27> tsdf{};
};

}  // namespace

void validateFrontierConfig(const FrontierConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  if (config.min_height_m > config.max_height_m)
    throw InputError(fmt::format("config key '{}.min_height_m': value {} exceeds max_height_m {}",
                                 prefix, config.min_height_m, config.max_height_m));
}

bool isFreeVoxel(const places::VoxelMap& map, const GlobalIndex& g, double free_max_log_odds) {
  const places::OccupancyVoxel* o = map.occupancy().findVoxel(g);
  return o != nullptr && o->observed && o->log_odds < free_max_log_odds;
}

bool isUnobservedVoxel(const places::VoxelMap& map, const GlobalIndex& g) {
  const places::OccupancyVoxel* o = map.occupancy().findVoxel(g);
  if (o != nullptr && o->observed) return false;
  const places::TsdfVoxel* t = map.tsdf().findVoxel(g);
  return t == nullptr || t->weight <= 0.0f;
}

bool isFrontierVoxel(const places::VoxelMap& map, const GlobalIndex& g,
                     const FrontierConfig& config, double floor_z_m) {
  const double h = map.geometry().centerOf(g).z() - floor_z_m;
  if (h < config.min_height_m || h > config.max_height_m) return false;
  if (!isFreeVoxel(map, g, config.free_max_log_odds)) return false;
  for (const GlobalIndex& d : offsets(config.use_26_neighbourhood))
    if (isUnobservedVoxel(map, g + d)) return true;
  return false;
}

FrontierExtractor::FrontierExtractor(FrontierConfig config, core::Timings* timings,
                                     const std::string& prefix)
    : config_(std::move(config)), timings_(timings) {
  validateFrontierConfig(config_, prefix);
}

void FrontierExtractor::extractBlock(const places::VoxelMap& map, const BlockIndex& b,
                                     double floor_z_m) {
  const places::GridGeometry& geo = map.geometry();
  const auto* block = map.occupancy().findBlock(b);
  if (block == nullptr) {
    setBlock(b, {});
    return;
  }
  // Skip blocks entirely outside the height band.
  const double z0 = b.z * geo.blockSizeM() - floor_z_m;
  if (z0 + geo.blockSizeM() < config_.min_height_m || z0 > config_.max_height_m) {
    setBlock(b, {});
    return;
  }
  // isFrontierVoxel for each voxel of the block, with the 27 blocks around it looked up once
  // (a neighbour of a voxel lies in one of them) instead of twice per neighbour.
  const BlockNeighbourhood around(map, b);
  const int n = geo.voxels_per_side;
  const auto unobserved = [&](int x, int y, int z) {
    const int cx = x < 0 ? 0 : (x < n ? 1 : 2), cy = y < 0 ? 0 : (y < n ? 1 : 2),
              cz = z < 0 ? 0 : (z < n ? 1 : 2);
    const int c = cx + 3 * (cy + 3 * cz);
    const places::VoxelIndex v(x - (cx - 1) * n, y - (cy - 1) * n, z - (cz - 1) * n);
    const std::size_t lin = geo.linear(v);
    const places::Block<places::OccupancyVoxel>* o = around.occupancy[c];
    if (o != nullptr && o->voxel(lin).observed) return false;
    const places::Block<places::TsdfVoxel>* t = around.tsdf[c];
    return t == nullptr || t->voxel(lin).weight <= 0.0f;
  };
  const std::vector<GlobalIndex>& steps = offsets(config_.use_26_neighbourhood);
  std::vector<GlobalIndex> found;
  for (int z = 0; z < n; ++z) {
    const GlobalIndex g0 = geo.globalOf(b, places::VoxelIndex(0, 0, z));
    const double h = geo.centerOf(g0).z() - floor_z_m;
    if (h < config_.min_height_m || h > config_.max_height_m) continue;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const places::VoxelIndex v(x, y, z);
        const places::OccupancyVoxel& o = block->voxel(geo.linear(v));
        if (!o.observed || o.log_odds >= config_.free_max_log_odds) continue;
        for (const GlobalIndex& d : steps)
          if (unobserved(x + d.x, y + d.y, z + d.z)) {
            found.push_back(geo.globalOf(b, v));
            break;
          }
      }
  }
  std::sort(found.begin(), found.end());
  setBlock(b, std::move(found));
}

void FrontierExtractor::setBlock(const BlockIndex& b, std::vector<GlobalIndex> found) {
  const auto it = by_block_.find(b);
  if (found.empty()) {
    if (it == by_block_.end()) return;
    by_block_.erase(it);
  } else if (it == by_block_.end()) {
    by_block_.emplace(b, std::move(found));
  } else if (it->second != found) {
    it->second = std::move(found);
  } else {
    return;  // unchanged
  }
  changed_.push_back(b);
}

const std::vector<GlobalIndex>* FrontierExtractor::findBlockVoxels(const BlockIndex& b) const {
  const auto it = by_block_.find(b);
  return it == by_block_.end() ? nullptr : &it->second;
}

FrontierUpdateStats FrontierExtractor::update(const places::VoxelMap& map, double floor_z_m) {
  core::ScopedTimer timer(timings_, "places/frontier_extract");
  FrontierUpdateStats stats;
  const auto& occ_blocks = map.occupancy().blocks();
  stats.blocks_total = occ_blocks.size();
  const bool full = !config_.incremental || map_ != &map || floor_z_m != floor_z_m_;
  changed_.clear();
  if (full) {
    for (const auto& [b, list] : by_block_) changed_.push_back(b);  // each may lose its voxels
    by_block_.clear();
    seen_generation_.clear();
  }
  // One pass: a block whose TSDF generation is not the one seen last makes itself and its 26
  // neighbours dirty (a frontier voxel reads its neighbours), and is recorded as seen.
  std::vector<BlockIndex> dirty;
  for (const auto& [b, block] : occ_blocks) {
    const auto* t = map.tsdf().findBlock(b);
    const std::uint64_t gen = t ? t->generation : 0;
    const auto [seen, inserted] = seen_generation_.try_emplace(b, gen);
    if (full) {
      dirty.push_back(b);
      continue;
    }
    if (!inserted && seen->second == gen) continue;
    seen->second = gen;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) dirty.emplace_back(b.x + dx, b.y + dy, b.z + dz);
  }
  std::sort(dirty.begin(), dirty.end());
  dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  for (const BlockIndex& b : dirty) extractBlock(map, b, floor_z_m);
  for (auto it = by_block_.begin(); it != by_block_.end();) {  // blocks removed from the map
    if (occ_blocks.count(it->first)) {
      ++it;
      continue;
    }
    changed_.push_back(it->first);
    it = by_block_.erase(it);
  }
  std::sort(changed_.begin(), changed_.end());
  changed_.erase(std::unique(changed_.begin(), changed_.end()), changed_.end());
  map_ = &map;
  floor_z_m_ = floor_z_m;
  stats.full = full;
  stats.blocks_extracted = dirty.size();
  for (const auto& [b, list] : by_block_) stats.frontier_voxels += list.size();
  return stats;
}

std::vector<GlobalIndex> FrontierExtractor::voxels() const {
  std::vector<GlobalIndex> out;
  for (const auto& [b, list] : by_block_) out.insert(out.end(), list.begin(), list.end());
  std::sort(out.begin(), out.end());
  return out;
}

bool FrontierExtractor::contains(const GlobalIndex& g) const {
  if (map_ == nullptr) return false;
  auto it = by_block_.find(map_->geometry().blockOf(g));
  return it != by_block_.end() && std::binary_search(it->second.begin(), it->second.end(), g);
}

std::vector<GlobalIndex> extractAllFrontiers(const places::VoxelMap& map,
                                             const FrontierConfig& config, double floor_z_m) {
  FrontierConfig c = config;
  c.incremental = false;
  FrontierExtractor extractor(c);
  extractor.update(map, floor_z_m);
  return extractor.voxels();
}

FrontierCluster makeCluster(std::vector<GlobalIndex> voxels, const places::GridGeometry& geometry) {
  FrontierCluster c;
  std::sort(voxels.begin(), voxels.end());
  c.voxels = std::move(voxels);
  if (c.voxels.empty()) return c;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const GlobalIndex& g : c.voxels) mean += geometry.centerOf(g);
  mean /= static_cast<double>(c.voxels.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const GlobalIndex& g : c.voxels) {
    const Eigen::Vector3d d = geometry.centerOf(g) - mean;
    cov += d * d.transpose();
  }
  c.centroid = mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Eigen::Vector3d axis = solver.eigenvectors().col(2);  // eigenvalues ascending
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  if (axis[largest] < 0) axis = -axis;
  c.principal_axis = axis;
  return c;
}

std::vector<FrontierCluster> splitCluster(const FrontierCluster& cluster,
                                          const places::GridGeometry& geometry, int max_voxels) {
  if (static_cast<int>(cluster.voxels.size()) <= max_voxels) return {cluster};
  std::vector<GlobalIndex> lo, hi;
  for (const GlobalIndex& g : cluster.voxels)
    ((geometry.centerOf(g) - cluster.centroid).dot(cluster.principal_axis) < 0 ? lo : hi).push_back(g);
  if (lo.empty() || hi.empty()) return {cluster};  // degenerate (all on the plane)
  std::vector<FrontierCluster> out = splitCluster(makeCluster(std::move(lo), geometry), geometry, max_voxels);
  std::vector<FrontierCluster> rest = splitCluster(makeCluster(std::move(hi), geometry), geometry, max_voxels);
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

std::vector<std::vector<GlobalIndex>> frontierComponents(const std::vector<GlobalIndex>& sorted) {
  VoxelSet unvisited(sorted);
  std::vector<std::vector<GlobalIndex>> out;
  for (const GlobalIndex& seed : sorted) {
    if (!unvisited.erase(seed)) continue;
    std::vector<GlobalIndex> component{seed};  // breadth first: read from `head` on
    for (std::size_t head = 0; head < component.size(); ++head) {
      const GlobalIndex g = component[head];
      for (const GlobalIndex& d : offsets(true))
        if (const GlobalIndex n = g + d; unvisited.erase(n)) component.push_back(n);
    }
    out.push_back(std::move(component));
  }
  return out;
}

std::vector<FrontierCluster> componentClusters(std::vector<GlobalIndex> component,
                                               const places::GridGeometry& geometry,
                                               int max_cluster_voxels, int min_cluster_voxels) {
  if (static_cast<int>(component.size()) < min_cluster_voxels) return {};
  return splitCluster(makeCluster(std::move(component), geometry), geometry, max_cluster_voxels);
}

std::vector<FrontierCluster> clusterFrontiers(const std::vector<GlobalIndex>& voxels,
                                              const places::GridGeometry& geometry,
                                              int max_cluster_voxels, int min_cluster_voxels) {
  std::vector<GlobalIndex> sorted = voxels;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<FrontierCluster> out;
  for (std::vector<GlobalIndex>& component : frontierComponents(sorted))
    for (FrontierCluster& piece : componentClusters(std::move(component), geometry,
                                                    max_cluster_voxels, min_cluster_voxels))
      out.push_back(std::move(piece));
  std::sort(out.begin(), out.end(), [](const FrontierCluster& a, const FrontierCluster& b) {
    return a.voxels.front() < b.voxels.front();
  });
  return out;
}

}  // namespace dsgx::places
