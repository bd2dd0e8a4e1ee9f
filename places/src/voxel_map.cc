#include "dsgx/places/voxel_map.h"

#include <cmath>

#include "dsgx/mesh/labels.h"
#include "dsgx/places/tsdf_integrator.h"

namespace dsgx::places {

namespace {

GridGeometry geometryOf(const MapConfig& c) {
  validateMapConfig(c);
  GridGeometry g;
  g.voxel_size_m = c.voxel_size_m;
  g.voxels_per_side = c.voxels_per_side;
  return g;
}

// Approximate heap footprint of one layer: voxel arrays, Block objects, unordered_map nodes
// (key + unique_ptr + next pointer + cached hash) and the bucket array.
template <typename V>
std::size_t layerBytes(const Layer<V>& layer) {
  const std::size_t n = static_cast<std::size_t>(layer.geometry().voxels_per_side);
  const std::size_t per_block = sizeof(Block<V>) + n * n * n * sizeof(V) +
                                sizeof(BlockIndex) + 3 * sizeof(void*);
  return layer.blockCount() * per_block + layer.blocks().bucket_count() * sizeof(void*);
}

}  // namespace

VoxelMap::VoxelMap(const MapConfig& config)
    : config_(config),
      geometry_(geometryOf(config)),
      tsdf_(geometry_),
      occupancy_(geometry_),
      semantics_(geometry_),
      semantic_model_(mesh::classCount(), config.semantic_confusion_prob,
                      config.semantic_min_log_prob) {}

IntegrationStats VoxelMap::integrate(const render::Frame& frame, core::Timings* timings) {
  validateFrame(frame, semantic_model_.numClasses());
  IntegrationStats stats;
  stats.frozen_blocks = updateActiveWindow(frame.T_world_sensor.translation());
  const IntegrationStats s = integrateFrame(*this, frame, timings);
  stats.candidate_blocks = s.candidate_blocks;
  stats.updated_blocks = s.updated_blocks;
  stats.updated_voxels = s.updated_voxels;
  stats.semantic_updates = s.semantic_updates;
  ++frames_integrated_;
  return stats;
}

bool VoxelMap::inActiveWindow(const BlockIndex& b, const Eigen::Vector3d& sensor_m) const {
  const double side = geometry_.blockSizeM();
  const Eigen::Vector3d lo = b.vec().cast<double>() * side;
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(side);
  const Eigen::Vector3d nearest = sensor_m.cwiseMax(lo).cwiseMin(hi);
  return (nearest - sensor_m).norm() <= config_.active_window_radius_m;
}

std::size_t VoxelMap::updateActiveWindow(const Eigen::Vector3d& sensor_m) {
  std::size_t frozen = 0;
  for (const auto& [index, block] : tsdf_.blocks()) {
    const bool outside = !inActiveWindow(index, sensor_m);
    if (block->frozen == outside) continue;
    // Frozen while outside the window; thawed when the sensor comes back (a revisited room
    // must be mapped again: a block first seen from afar and frozen would stay unknown).
    block->frozen = outside;
    if (auto* o = occupancy_.findBlock(index)) o->frozen = outside;
    if (auto* s = semantics_.findBlock(index)) s->frozen = outside;
    frozen += outside ? 1 : 0;
  }
  return frozen;
}

std::optional<float> VoxelMap::distanceAt(const Eigen::Vector3d& p) const {
  const TsdfVoxel* v = tsdf_.findVoxel(geometry_.globalIndexOf(p));
  if (!v || v->weight <= 0.0f) return std::nullopt;
  return v->distance_m;
}

std::optional<double> VoxelMap::occupancyProbabilityAt(const Eigen::Vector3d& p) const {
  const OccupancyVoxel* v = occupancy_.findVoxel(geometry_.globalIndexOf(p));
  if (!v || !v->observed) return std::nullopt;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(v->log_odds)));
}

std::uint16_t VoxelMap::classAt(const Eigen::Vector3d& p) const {
  const SemanticVoxel* v = semantics_.findVoxel(geometry_.globalIndexOf(p));
  return v ? semantic_model_.mapClass(*v) : SemanticVoxel::kNoClass;
}

std::size_t VoxelMap::memoryBytes() const {
  return sizeof(*this) + layerBytes(tsdf_) + layerBytes(occupancy_) + layerBytes(semantics_);
}

std::size_t VoxelMap::observedVoxelCount() const {
  std::size_t n = 0;
  for (const auto& [index, block] : tsdf_.blocks())
    for (const auto& v : block->voxels()) n += v.weight > 0.0f ? 1 : 0;
  return n;
}

}  // namespace dsgx::places
