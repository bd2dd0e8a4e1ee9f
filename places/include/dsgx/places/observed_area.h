#pragma once
// The map's observed floor area: the explored area A of the spectral stopping criterion
// (thesis eq. 5.15, "A the explored area") and of coverage reports, measured from the map alone
// (no ground truth), so that every planner stops on the same evidence.
//
// A floor column (x, y) of one voxel is observed when some voxel of the occupancy layer in the
// height band [floor_z_m − band_m, floor_z_m + band_m] was observed (hit or passed through by
// a ray). The band absorbs the floor surface's voxelisation (the floor plane lies on a voxel
// boundary or inside the lowest voxel row). Area = number of such columns × voxel².
#include "dsgx/places/voxel_map.h"

namespace dsgx::places {

// [m²]. band_m ≥ 0; with band_m < half a voxel only the voxel row containing floor_z_m counts.
double observedFloorAreaM2(const VoxelMap& map, double floor_z_m, double band_m);

}  // namespace dsgx::places
