#include "dsgx/places/frontier_voxels.h"

#include <algorithm>
#include <array>
#include <deque>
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
    by_block_.erase(b);
    return;
  }
  // Skip blocks entirely outside the height band.
  const double z0 = b.z * geo.blockSizeM() - floor_z_m;
  if (z0 + geo.blockSizeM() < config_.min_height_m || z0 > config_.max_height_m) {
    by_block_.erase(b);
    return;
  }
  std::vector<GlobalIndex> found;
  const int n = geo.voxels_per_side;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const places::VoxelIndex v(x, y, z);
        const places::OccupancyVoxel& o = block->voxel(geo.linear(v));
        if (!o.observed || o.log_odds >= config_.free_max_log_odds) continue;
        const GlobalIndex g = geo.globalOf(b, v);
        if (isFrontierVoxel(map, g, config_, floor_z_m)) found.push_back(g);
      }
  std::sort(found.begin(), found.end());
  if (found.empty())
    by_block_.erase(b);
  else
    by_block_[b] = std::move(found);
}

FrontierUpdateStats FrontierExtractor::update(const places::VoxelMap& map, double floor_z_m) {
  core::ScopedTimer timer(timings_, "places/frontier_extract");
  FrontierUpdateStats stats;
  const auto& occ_blocks = map.occupancy().blocks();
  stats.blocks_total = occ_blocks.size();
  const bool full = !config_.incremental || map_ != &map || floor_z_m != floor_z_m_;
  std::set<BlockIndex> dirty;
  if (full) {
    by_block_.clear();
    seen_generation_.clear();
    for (const auto& [b, block] : occ_blocks) dirty.insert(b);
  } else {
    for (const auto& [b, block] : occ_blocks) {
      const auto* t = map.tsdf().findBlock(b);
      const std::uint64_t gen = t ? t->generation : 0;
      auto it = seen_generation_.find(b);
      if (it != seen_generation_.end() && it->second == gen) continue;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) dirty.insert(BlockIndex(b.x + dx, b.y + dy, b.z + dz));
    }
  }
  for (const BlockIndex& b : dirty) extractBlock(map, b, floor_z_m);
  for (auto it = by_block_.begin(); it != by_block_.end();)  // blocks removed from the map
    it = occ_blocks.count(it->first) ? std::next(it) : by_block_.erase(it);
  for (const auto& [b, block] : occ_blocks) {
    const auto* t = map.tsdf().findBlock(b);
    seen_generation_[b] = t ? t->generation : 0;
  }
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

std::vector<FrontierCluster> clusterFrontiers(const std::vector<GlobalIndex>& voxels,
                                              const places::GridGeometry& geometry,
                                              int max_cluster_voxels, int min_cluster_voxels) {
  std::vector<GlobalIndex> sorted = voxels;
  std::sort(sorted.begin(), sorted.end());
  std::unordered_set<GlobalIndex, places::GlobalIndexHash> unvisited(sorted.begin(), sorted.end());
  std::vector<FrontierCluster> out;
  for (const GlobalIndex& seed : sorted) {
    if (!unvisited.erase(seed)) continue;
    std::vector<GlobalIndex> component{seed};
    std::deque<GlobalIndex> queue{seed};
    while (!queue.empty()) {
      const GlobalIndex g = queue.front();
      queue.pop_front();
      for (const GlobalIndex& d : offsets(true)) {
        const GlobalIndex n = g + d;
        if (unvisited.erase(n)) {
          component.push_back(n);
          queue.push_back(n);
        }
      }
    }
    if (static_cast<int>(component.size()) < min_cluster_voxels) continue;
    for (FrontierCluster& piece :
         splitCluster(makeCluster(std::move(component), geometry), geometry, max_cluster_voxels))
      out.push_back(std::move(piece));
  }
  std::sort(out.begin(), out.end(), [](const FrontierCluster& a, const FrontierCluster& b) {
    return a.voxels.front() < b.voxels.front();
  });
  return out;
}

}  // namespace dsgx::places
