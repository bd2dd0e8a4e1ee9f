#pragma once
// The metric-semantic voxel map: three sparse layers sharing one GridGeometry —
//   tsdf       projective truncated signed distance (m) + weight + running-average colour,
//   occupancy  log-odds occupancy with an explicit `observed` flag (for entropy/exploration),
//   semantics  top-k Bayesian class distribution of voxels near surfaces (allocated only in
//              blocks that contain labelled surface voxels).
// Integration of RGB-D + semantic frames is projective and parallel over blocks (one task
// writes one block), so results are bit-identical whatever the thread count. Blocks outside
// the active window around the sensor are frozen: kept, not updated until the sensor comes
// back within the window (then they thaw).
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "dsgx/core/timing.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/map_config.h"
#include "dsgx/places/semantic_model.h"
#include "dsgx/places/voxels.h"
#include "dsgx/render/frame.h"

namespace dsgx::places {

// What one integration touched.
struct IntegrationStats {
  std::size_t candidate_blocks = 0;  // blocks in the frustum, range and window
  std::size_t updated_blocks = 0;    // blocks in which at least one voxel changed
  std::size_t updated_voxels = 0;    // voxels whose TSDF or occupancy changed
  std::size_t semantic_updates = 0;  // label fusions
  std::size_t frozen_blocks = 0;     // blocks frozen by this frame's active-window update
};

class VoxelMap {
 public:
  // Throws InputError naming the key ("map.voxel_size_m", ...) on a bad configuration.
  explicit VoxelMap(const MapConfig& config = {});

  const MapConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geometry_; }
  double truncationM() const { return config_.truncation_voxels * config_.voxel_size_m; }

  Layer<TsdfVoxel>& tsdf() { return tsdf_; }
  const Layer<TsdfVoxel>& tsdf() const { return tsdf_; }
  Layer<OccupancyVoxel>& occupancy() { return occupancy_; }
  const Layer<OccupancyVoxel>& occupancy() const { return occupancy_; }
  Layer<SemanticVoxel>& semantics() { return semantics_; }
  const Layer<SemanticVoxel>& semantics() const { return semantics_; }
  const SemanticModel& semanticModel() const { return semantic_model_; }

  // Freezes blocks outside the active window around the sensor, then integrates TSDF,
  // occupancy, semantics and colour. Bad input (non-finite pose, empty or mis-sized images,
  // bad intrinsics, class ids beyond the label set) throws InputError and leaves the map as
  // it was. Timer "places/tsdf_integrate" when `timings` is set.
  IntegrationStats integrate(const render::Frame& frame, core::Timings* timings = nullptr);

  // Freezes every block whose box is farther than active_window_radius_m from `sensor_m`.
  // Returns how many blocks were newly frozen.
  std::size_t updateActiveWindow(const Eigen::Vector3d& sensor_m);
  // Whether a block's box lies within the active window around `sensor_m`.
  bool inActiveWindow(const BlockIndex& block, const Eigen::Vector3d& sensor_m) const;

  // Point queries. nullopt = unobserved.
  std::optional<float> distanceAt(const Eigen::Vector3d& p_world) const;
  std::optional<double> occupancyProbabilityAt(const Eigen::Vector3d& p_world) const;
  // MAP class at p (SemanticVoxel::kNoClass when the voxel has no label).
  std::uint16_t classAt(const Eigen::Vector3d& p_world) const;

  // Bytes held by the three layers (voxels, block headers, hash-table nodes and buckets).
  std::size_t memoryBytes() const;
  std::size_t observedVoxelCount() const;
  std::size_t framesIntegrated() const { return frames_integrated_; }

 private:
  MapConfig config_;
  GridGeometry geometry_;
  Layer<TsdfVoxel> tsdf_;
  Layer<OccupancyVoxel> occupancy_;
  Layer<SemanticVoxel> semantics_;
  SemanticModel semantic_model_;
  std::size_t frames_integrated_ = 0;
};

}  // namespace dsgx::places
