#pragma once
// Which voxels of a VoxelMap are object surface, with their class and class distribution.
//
// Why voxels and not the welded semantic mesh: the voxel map is the front end's incremental
// product — its blocks carry generations, so an update finds exactly what changed near the
// sensor and reclusters only that — while the welded mesh is rebuilt whole on each request.
// A surface voxel is one whose TSDF weight is > 0 and whose |distance| is below the band (the
// cube the surface passes through, within the TSDF's accuracy) or whose 6-neighbour has the
// other sign (a zero crossing: needed where surfaces are seen at grazing angles, where the
// projective TSDF overestimates |distance| by 1 / sin(angle) and no voxel lies in the band),
// so the voxel cubes cover the observed surface; its SemanticVoxel holds the fused class
// distribution.
#include <cstdint>
#include <vector>

#include "dsgx/objects/objects_config.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::objects {

struct SurfaceVoxel {
  places::GlobalIndex index;
  std::uint16_t class_id = places::SemanticVoxel::kNoClass;  // MAP class
  places::SemanticVoxel semantics;                           // the fused distribution
};

class SurfaceFilter {
 public:
  // Throws InputError for a class name of config.ignored_classes outside the label set.
  SurfaceFilter(const ObjectsConfig& config, const places::VoxelMap& map);

  // Appends the object-surface voxels of block `b` (none when it has no semantic block) in
  // index order.
  void collect(const places::VoxelMap& map, const places::BlockIndex& b,
               std::vector<SurfaceVoxel>& out) const;
  // Whether class `c` may form objects (not structure, not ignored, in the label set).
  bool objectClass(std::uint16_t c) const { return c < object_class_.size() && object_class_[c]; }

 private:
  std::vector<bool> object_class_;
  float band_m_;
  std::uint16_t min_observations_;
  double min_probability_;
};

}  // namespace dsgx::objects
