#pragma once
// Projective integration of one RGB-D + semantic frame into a VoxelMap.
//
// For every block that the camera frustum, the measured depths and the active window allow,
// each voxel centre is projected into the image (nearest pixel) and compared with the depth
// there. With sdf = (depth - z) * |p| / z (distance along the ray, m):
//   TSDF       sdf >= -truncation: weighted running mean of min(sdf, truncation); the
//              measurement weight is 1, dropping linearly to 0 from -voxel_size to -truncation
//              behind the surface; colour averaged within the band |sdf| < truncation.
//   occupancy  |sdf| <= hit band: hit; sdf > hit band: miss (free space); behind: untouched.
//   semantics  |sdf| <= truncation and a labelled pixel: Bayes update with the pixel's class.
//   agreement  a voxel the occupancy holds as free (log-odds < free_space_max_log_odds) takes
//              no TSDF update from behind a surface, and its TSDF restarts from the miss that
//              made it free if it was negative (MapConfig::free_space_max_log_odds).
// Pixels with no return update nothing unless MapConfig::clear_no_return, in which case they
// count as free space up to max range (TSDF +truncation, occupancy miss).
//
// Blocks are selected sequentially (allocation), then integrated in parallel with one TBB
// task per block: the result does not depend on the thread count.
#include "dsgx/core/timing.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/frame.h"

namespace dsgx::places {

// Throws InputError when `frame` cannot be integrated (see VoxelMap::integrate).
void validateFrame(const render::Frame& frame, std::size_t num_classes);

IntegrationStats integrateFrame(VoxelMap& map, const render::Frame& frame,
                                core::Timings* timings = nullptr);

}  // namespace dsgx::places
