#pragma once
// Internal: the frame as the integrator reads it — world-to-sensor transform and intrinsics in
// float, depth limits, and a coarse max-depth image (tiles of kTile x kTile pixels) used to
// reject blocks that lie entirely behind every measured surface.
#include <vector>

#include <Eigen/Core>

#include "dsgx/places/map_config.h"
#include "dsgx/render/frame.h"

namespace dsgx::places::detail {

struct Projection {
  Eigen::Matrix3f R_sw;  // world -> sensor rotation
  Eigen::Vector3f t_sw;  // world -> sensor translation
  Eigen::Vector3d sensor_world;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  float min_z = 0, max_z = 0;  // integrated optical depth range, m
  bool clear_no_return = false;
  bool clear_beyond_range = true;

  Projection(const render::Frame& frame, const MapConfig& config);
  Eigen::Vector3f toSensor(const Eigen::Vector3d& p_world) const {
    return R_sw * p_world.cast<float>() + t_sw;
  }
  // A measured depth counts as a surface when it lies in [min_z, max_z] (NaN does not).
  bool isSurface(float d) const { return d >= min_z && d <= max_z; }
  // A pixel that is no surface but clears free space up to max_z: no return (when
  // clear_no_return) or a return beyond max_z (when clear_beyond_range).
  bool clearsToMax(float d) const { return d > max_z ? clear_beyond_range : clear_no_return && d <= 0.0f; }
};

class DepthTiles {
 public:
  static constexpr int kTile = 8;
  // Per tile: the farthest depth up to which the tile's pixels carry information (a surface
  // depth, or max_z for no-return pixels when clearing is on); 0 when none.
  DepthTiles(const render::Frame& frame, const Projection& proj);
  // Max over the tiles covering pixels [u0, u1] x [v0, v1] (inclusive, clamped by caller).
  float maxOver(int u0, int v0, int u1, int v1) const;
  float maxAll() const { return max_all_; }

 private:
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<float> max_;
  float max_all_ = 0;
};

}  // namespace dsgx::places::detail
