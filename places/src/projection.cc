#include "projection.h"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace dsgx::places::detail {

Projection::Projection(const render::Frame& frame, const MapConfig& config) {
  const Eigen::Isometry3d T_sw = frame.T_world_sensor.inverse();
  R_sw = T_sw.linear().cast<float>();
  t_sw = T_sw.translation().cast<float>();
  sensor_world = frame.T_world_sensor.translation();
  const auto& k = frame.intrinsics;
  fx = static_cast<float>(k.fx);
  fy = static_cast<float>(k.fy);
  cx = static_cast<float>(k.cx);
  cy = static_cast<float>(k.cy);
  width = k.width;
  height = k.height;
  min_z = static_cast<float>(std::max(config.min_integration_range_m, 1e-3));
  max_z = static_cast<float>(config.max_integration_range_m);
  clear_no_return = config.clear_no_return;
  clear_beyond_range = config.clear_beyond_range;
}

DepthTiles::DepthTiles(const render::Frame& frame, const Projection& proj)
    : tiles_x_((proj.width + kTile - 1) / kTile), tiles_y_((proj.height + kTile - 1) / kTile) {
  max_.assign(static_cast<std::size_t>(tiles_x_) * tiles_y_, 0.0f);
  const float* depth = frame.depth_m.data();
  tbb::parallel_for(0, tiles_y_, [&](int ty) {
    const int v_end = std::min(proj.height, (ty + 1) * kTile);
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const int u_end = std::min(proj.width, (tx + 1) * kTile);
      float m = 0.0f;
      for (int v = ty * kTile; v < v_end; ++v)
        for (int u = tx * kTile; u < u_end; ++u) {
          const float d = depth[static_cast<std::size_t>(v) * proj.width + u];
          if (proj.isSurface(d)) m = std::max(m, d);
          else if (proj.clearsToMax(d)) m = proj.max_z;
        }
      max_[static_cast<std::size_t>(ty) * tiles_x_ + tx] = m;
    }
  });
  for (float m : max_) max_all_ = std::max(max_all_, m);
}

float DepthTiles::maxOver(int u0, int v0, int u1, int v1) const {
  float m = 0.0f;
  for (int ty = v0 / kTile; ty <= v1 / kTile; ++ty)
    for (int tx = u0 / kTile; tx <= u1 / kTile; ++tx)
      m = std::max(m, max_[static_cast<std::size_t>(ty) * tiles_x_ + tx]);
  return m;
}

}  // namespace dsgx::places::detail
