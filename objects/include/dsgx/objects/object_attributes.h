#pragma once
// The attributes of one object node from its member voxels: boxes, centroid, mean class
// distribution, and the ObjectNodeAttributes that dsgx_layout.h prescribes.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dsgx/dsg/attributes.h"
#include "dsgx/mesh/ground_truth.h"
#include "dsgx/objects/surface_voxels.h"
#include "dsgx/places/semantic_model.h"

namespace dsgx::objects {

// Axis-aligned box of the voxels' cubes [m].
Eigen::AlignedBox3d voxelCubesAabb(const std::vector<places::GlobalIndex>& voxels,
                                   const places::GridGeometry& grid);

// The box with axes `rotation` (columns) that encloses every voxel cube: the centres'
// extents along each axis u, widened by half a cube's width along u (voxel/2 * |u|_1).
mesh::OrientedBox fitCubesAlong(const std::vector<places::GlobalIndex>& voxels,
                                const places::GridGeometry& grid, const Eigen::Matrix3d& rotation);

// The oriented box of the voxels: axes from CGAL's minimum-volume box of the voxel centres
// (mesh::orientedBoundingBox), or the upright box's, or the grid's, whichever gives the
// smallest box enclosing the cubes (fitCubesAlong); a proper rotation (det +1). Encloses every
// voxel cube.
mesh::OrientedBox orientedVoxelBox(const std::vector<places::GlobalIndex>& voxels,
                                   const places::GridGeometry& grid);
// The same without CGAL's 3D search (the upright box's axes or the grid's): about 1 ms.
mesh::OrientedBox uprightVoxelBox(const std::vector<places::GlobalIndex>& voxels,
                                  const places::GridGeometry& grid);

// Mean of the member voxels' class distributions, {"<class>": p, ..., "other": rest}: classes
// below `min_listed_probability`, and the label set's own "other", are folded into "other";
// the values sum to 1.
std::map<std::string, double> meanClassProbabilities(const std::vector<SurfaceVoxel>& voxels,
                                                     const places::SemanticModel& model,
                                                     double min_listed_probability);

// What an object node holds (per dsgx_layout.h).
struct ObjectSummary {
  std::uint16_t class_id = 0;
  Eigen::AlignedBox3d aabb;
  mesh::OrientedBox obb;
  std::map<std::string, double> class_probabilities;
  std::size_t num_points = 0;
  // Outward move of one box face to the wall the object stands against (wall_completion.h),
  // zero when the box is as observed [m].
  Eigen::Vector3d wall_extension = Eigen::Vector3d::Zero();
  // Downward move of the bottom face to the floor under a hidden lower part
  // (floor_completion.h), zero when the box is as observed [m].
  double floor_extension_m = 0.0;
  Eigen::Vector3d centroid() const { return aabb.center(); }
};

// ObjectNodeAttributes: name = class name, semantic_label = class id, position = centroid
// (centre of the axis-aligned bounds, as the ground truth defines it) moved by half the wall
// and floor extensions, bounding_box = the OBB (type kObb) extended to the wall and the floor
// (extendBox),
// orientation = its rotation, color = mesh::classColor, metadata
// class_probabilities, aabb {"min", "max"}, num_points.
dsg::ObjectNodeAttributes makeObjectAttributes(const ObjectSummary& summary);

}  // namespace dsgx::objects
