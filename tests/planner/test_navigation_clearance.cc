// EsdfClearance's column: the voxels whose centres lie between min_height_m and max_height_m
// above the floor, checked against the exact distance of an analytic room (places' oracle).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dsgx/places/distance_oracle.h"
#include "dsgx/places/esdf_integrator.h"
#include "dsgx/planner/traversability.h"

namespace dsgx::planner {
namespace {

constexpr double kVoxel = 0.10;

struct Room {
  places::oracle::BoxScene scene = places::oracle::roomScene({2.0, 2.0, 2.5}, 0.2, true);
  places::GridGeometry geometry{kVoxel, 8};
  places::Layer<places::TsdfVoxel> tsdf{geometry};
  places::EsdfIntegrator esdf{geometry, places::EsdfConfig{}};
  Room() {
    places::oracle::writeTsdf(scene, 0.3, places::oracle::blocksOverlapping(geometry, scene.region),
                              tsdf);
    esdf.recompute(tsdf);
  }
};

// Exact clearance of the column at xy: min over the voxel centres within the heights.
double exactColumnClearance(const places::oracle::BoxScene& scene, const Eigen::Vector2d& xy,
                            double lo_m, double hi_m) {
  double out = 1e9;
  for (double zc = kVoxel / 2; zc < 2.5; zc += kVoxel)
    if (zc >= lo_m - 1e-9 && zc <= hi_m + 1e-9)
      out = std::min(out, scene.signedDistance({xy.x(), xy.y(), zc}));
  return out;
}

TEST(NavigationClearance, ColumnStartsAtTheFirstVoxelCentreAboveMinHeight) {
  const Room room;
  ClearanceConfig cfg;
  cfg.robot_radius_m = 0.3;  // the floor is 0.25 m below the centre of the voxel under 0.3 m
  cfg.min_height_m = 0.3;
  cfg.max_height_m = 1.2;
  const EsdfClearance clear(room.esdf.layer(), cfg);
  const Eigen::Vector2d centre(1.0, 1.0);
  const double exact = exactColumnClearance(room.scene, centre, 0.3, 1.2);
  EXPECT_NEAR(exact, 0.35, 1e-9);  // the voxel centred 0.35 m above the floor, not 0.25 m
  EXPECT_NEAR(clear.clearance(centre, 0.0), exact, 0.03);
  EXPECT_TRUE(clear.isFree(centre, 0.0));
  // Near a wall the column's clearance is the horizontal distance.
  for (double x : {0.45, 0.55, 0.75}) {
    const Eigen::Vector2d p(x, 1.0);
    EXPECT_NEAR(clear.clearance(p, 0.0), exactColumnClearance(room.scene, p, 0.3, 1.2), 0.03) << x;
  }
}

TEST(NavigationClearance, ColumnFollowsTheFloorHeight) {
  const Room room;
  ClearanceConfig cfg;
  cfg.robot_radius_m = 0.2;
  cfg.min_height_m = 0.2;
  cfg.max_height_m = 1.0;
  const EsdfClearance clear(room.esdf.layer(), cfg);
  // A floor 1 m up (a mezzanine's height: 1.25 m and up is the checked band, to 2.0 m): the
  // column runs 1.25 ... 1.95 m, whose nearest surface is the ceiling, 0.55 m above 1.95 m.
  const Eigen::Vector2d centre(1.0, 1.0);
  EXPECT_NEAR(clear.clearance(centre, 1.0), exactColumnClearance(room.scene, centre, 1.2, 2.0), 0.03);
  EXPECT_NEAR(exactColumnClearance(room.scene, centre, 1.2, 2.0), 0.55, 1e-9);
}

}  // namespace
}  // namespace dsgx::planner
