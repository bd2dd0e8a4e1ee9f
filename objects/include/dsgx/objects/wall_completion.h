#pragma once
// Completing the box of an object seen from one side against the wall it stands against.
//
// A wardrobe, bookcase or sofa seen only from the front leaves surface voxels on its front
// face: the box of those voxels is shallower than the object and its centre lies toward the
// camera. When the space behind the box's face is unobserved (no TSDF voxel of free space) up
// to a wall — surface voxels of a wall class beside or behind the face, the wall the object
// hides — the object most likely fills that space: the box is extended to the wall. Only one
// side of one axis is completed (the one with the nearest wall); an object with observed free
// space between it and every wall, or a wall within a voxel already, is left as observed.
#include <optional>

#include <Eigen/Core>

#include "dsgx/mesh/ground_truth.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::objects {

struct WallCompletion {
  double max_extension_m = 0.6;   // farthest wall behind a face [m]; <= 0 disables
  double lateral_margin_m = 0.4;  // the wall is sought this far beside the face too [m]
  int min_wall_voxels = 4;        // wall surface voxels in one slice to count as the wall
  double max_free_fraction = 0.05;  // observed free space behind the face beyond this: no wall
};

// The extension of an upright box against a wall: the outward unit direction (horizontal)
// times the distance [m] the face moves; nullopt when no side qualifies.
std::optional<Eigen::Vector3d> wallExtension(const mesh::OrientedBox& box, const places::VoxelMap& map,
                                             const WallCompletion& config);

// `box` with the face whose outward normal is nearest `extension`'s direction moved by its
// length (the box grows by it, its centre moves by half of it).
mesh::OrientedBox extendBox(const mesh::OrientedBox& box, const Eigen::Vector3d& extension);

}  // namespace dsgx::objects
