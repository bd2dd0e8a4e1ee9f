#pragma once
// Configuration of the metric-semantic voxel map (TSDF + occupancy + semantics), with units
// in the field names. Validated by the VoxelMap constructor (config key prefix "map").
#include <string>

#include "dsgx/core/config.h"

namespace dsgx::places {

struct MapConfig {
  double voxel_size_m = 0.10;
  // Block side in voxels (block = N^3 voxels). 8 rather than 16: finer allocation halves the
  // memory of an indoor map (bench_integration) at the same integration speed.
  int voxels_per_side = 8;
  double truncation_voxels = 3.0;   // TSDF truncation distance, in voxels
  double max_weight = 100.0;        // TSDF weight cap (bounds memory of old measurements)
  double min_integration_range_m = 0.1;  // optical z-depth below which nothing is integrated
  double max_integration_range_m = 5.0;  // optical z-depth beyond which no surface is integrated
  // Pixels with no return (depth 0) clear free space up to max range when true. Off by
  // default: a simulated dropout or a window must not carve free space.
  bool clear_no_return = false;
  // Pixels whose return lies beyond max range clear free space up to max range (no surface):
  // the ray was measured free that far. Without it the air along a corridor or across a hall
  // longer than the range — straight ahead of the camera, at its height — is never observed,
  // and the GVD (so the places graph) breaks there.
  bool clear_beyond_range = true;

  // Occupancy in log-odds: a voxel within `occupancy_hit_band_voxels` of the measured surface
  // is a hit; a voxel in front of it (along the ray) a miss; behind it nothing.
  double occupancy_hit_log_odds = 0.85;   // p(hit) = 0.7
  double occupancy_miss_log_odds = -0.4;  // p(miss) = 0.4
  double occupancy_min_log_odds = -2.0;   // clamping keeps the map able to change
  double occupancy_max_log_odds = 3.5;
  double occupancy_hit_band_voxels = 0.5;
  // TSDF / occupancy agreement: a voxel whose occupancy log-odds is below this (observed free:
  // rays went through it more often than they ended in it) takes no TSDF update from behind a
  // surface (sdf < -hit band), and its TSDF restarts from the free-space measurement when a
  // miss first makes it free while its TSDF is negative. Behind-surface updates only infer
  // that the surface is thick; a thin wall seen from its far side otherwise writes negative
  // distances into the free space behind it, up to the truncation, and the ESDF puts sites
  // there. At or below occupancy_min_log_odds the rule is off.
  double free_space_max_log_odds = 0.0;

  // Semantics: a measured class c has probability (1 - p) of being right and p / (C - 1) of
  // being any given wrong class (p = semantic_confusion_prob).
  double semantic_confusion_prob = 0.2;
  double semantic_min_log_prob = -30.0;  // floor on a class's log-probability (adaptivity)
  bool integrate_semantics = true;

  // Only blocks within this distance of the sensor are updated; blocks that fall outside are
  // frozen (kept, not updated while outside; they thaw when the sensor comes back).
  double active_window_radius_m = 8.0;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("voxel_size_m", voxel_size_m, "voxel edge length", Range{1e-3, 10.0});
    v.field("voxels_per_side", voxels_per_side, "block side in voxels", Range{2, 64});
    v.field("truncation_voxels", truncation_voxels, "TSDF truncation in voxels", Range{1.5, 64});
    v.field("max_weight", max_weight, "TSDF weight cap", Range{1.0, 1e6});
    v.field("min_integration_range_m", min_integration_range_m, "closest integrated depth",
            Range{0.0, 1000.0});
    v.field("max_integration_range_m", max_integration_range_m, "farthest integrated depth",
            Range{0.01, 1000.0});
    v.field("clear_no_return", clear_no_return, "no-return pixels clear free space to max range");
    v.field("clear_beyond_range", clear_beyond_range,
            "returns beyond max range clear free space to max range");
    v.field("occupancy_hit_log_odds", occupancy_hit_log_odds, "log-odds added by a hit",
            Range{1e-3, 20.0});
    v.field("occupancy_miss_log_odds", occupancy_miss_log_odds, "log-odds added by a miss",
            Range{-20.0, -1e-3});
    v.field("occupancy_min_log_odds", occupancy_min_log_odds, "lower clamp", Range{-50.0, -1e-3});
    v.field("occupancy_max_log_odds", occupancy_max_log_odds, "upper clamp", Range{1e-3, 50.0});
    v.field("occupancy_hit_band_voxels", occupancy_hit_band_voxels,
            "half-width of the hit band around the surface, voxels", Range{0.1, 10.0});
    v.field("free_space_max_log_odds", free_space_max_log_odds,
            "below it a voxel is observed free: no behind-surface TSDF updates",
            Range{-50.0, 0.0});
    v.field("semantic_confusion_prob", semantic_confusion_prob,
            "probability that a measured label is wrong", Range{1e-4, 0.9});
    v.field("semantic_min_log_prob", semantic_min_log_prob, "floor on class log-probability",
            Range{-1000.0, -1.0});
    v.field("integrate_semantics", integrate_semantics, "fuse class labels");
    v.field("active_window_radius_m", active_window_radius_m, "radius of updated blocks",
            Range{0.1, 1e4});
  }
};

// validateConfig plus the cross-field rules; throws InputError naming the key.
void validateMapConfig(const MapConfig& config, const std::string& prefix = "map");

}  // namespace dsgx::places
