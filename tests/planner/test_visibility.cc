// The camera frustum and the ray through the voxel map (dsgx/planner/visibility.h) on an
// analytic map: a room of observed free space (0.1 m voxels) with a wall across it. A voxel is
// seen when its centre is in the frustum and no occupied voxel lies between; unobserved voxels
// do not occlude.
#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/planner/visibility.h"

namespace dsgx::planner {
namespace {

using places::GlobalIndex;

// Free: x, y in [0, 60), z in [0, 15) (1.5 m); the wall y = 30, x in [0, 60), z in [0, 20),
// occupied; above z = 15 only the wall is observed.
places::VoxelMap roomWithWall() {
  places::VoxelMap map;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        const bool wall = y == 30;
        if (!wall && z >= 15) continue;
        places::OccupancyVoxel& v = map.occupancy().allocateVoxel(GlobalIndex(x, y, z));
        v.observed = true;
        v.log_odds = wall ? 0.85f : -0.4f;
      }
  return map;
}

TEST(Visibility, FrustumRangeAndPitch) {
  const ViewpointConfig camera;  // 60 x 46.8 deg, 1.0 m high, pitched 0.2 rad down, 0.1-10 m
  const CameraModel model(camera, Pose2{{0.0, 0.0}, 0.0}, 0.0);  // facing +x
  EXPECT_TRUE(model.position().isApprox(Eigen::Vector3d(0.0, 0.0, 1.0)));
  EXPECT_TRUE(model.inFrustum({2.0, 0.0, 1.0}));    // 0.2 rad above the axis, 0.41 half-FoV
  EXPECT_FALSE(model.inFrustum({-2.0, 0.0, 1.0}));  // behind
  EXPECT_FALSE(model.inFrustum({11.0, 0.0, 1.0}));  // beyond max_range_m
  EXPECT_FALSE(model.inFrustum({2.0, 1.5, 1.0}));   // 36.9 deg to the side, half-FoV 30
  EXPECT_TRUE(model.inFrustum({2.0, 1.0, 1.0}));    // 26.6 deg
  // Up: atan(1.0 / 2) = 0.46 rad above level is 0.66 above the axis (out); level, 0.2 (in);
  // pitched up by 0.4 instead, the same point is 0.06 rad above the axis.
  EXPECT_FALSE(model.inFrustum({2.0, 0.0, 2.0}));
  const CameraModel up(camera, Pose2{{0.0, 0.0}, 0.0}, 0.0, -0.4);
  EXPECT_TRUE(up.inFrustum({2.0, 0.0, 2.0}));
  EXPECT_FALSE(up.inFrustum({2.0, 0.0, 0.0}));  // 0.46 below level, 0.86 below the axis
}

TEST(Visibility, TheWallHidesWhatLiesBehindIt) {
  const places::VoxelMap map = roomWithWall();
  // Through free space only, and ending inside the wall (the end voxels do not count).
  EXPECT_TRUE(lineOfSight(map, {1.05, 1.05, 1.0}, {4.05, 2.55, 0.55}));
  EXPECT_TRUE(lineOfSight(map, {1.05, 1.05, 1.0}, {3.05, 3.05, 0.55}));
  EXPECT_FALSE(lineOfSight(map, {1.05, 1.05, 1.0}, {3.05, 4.05, 0.55}));
  // Over the wall's top (z 2.0 m) through unobserved space: nothing occludes.
  EXPECT_TRUE(lineOfSight(map, {3.05, 2.05, 2.25}, {3.05, 4.05, 2.25}));
  // A 5 x 5 patch of voxels 1 m ahead of the camera on each side of the wall: the camera at
  // (3.05, 1.5) facing +y sees the near one whole and nothing of the far one.
  std::vector<GlobalIndex> near, far;
  for (int z = 5; z < 10; ++z)
    for (int x = 28; x < 33; ++x) {
      near.emplace_back(x, 25, z);
      far.emplace_back(x, 40, z);
    }
  const ViewpointConfig camera;
  const Pose2 pose{{3.05, 1.5}, M_PI / 2};
  EXPECT_EQ(visibleVoxels(map, camera, pose, 0.0, near).size(), near.size());
  EXPECT_TRUE(visibleVoxels(map, camera, pose, 0.0, far).empty());
  // From beyond the wall, facing -y, the other way round.
  const Pose2 back{{3.05, 5.5}, -M_PI / 2};
  EXPECT_TRUE(visibleVoxels(map, camera, back, 0.0, near).empty());
  EXPECT_EQ(visibleVoxels(map, camera, back, 0.0, far).size(), far.size());
}

TEST(Visibility, SubsampleIsEvenAndKeepsShortLists) {
  std::vector<GlobalIndex> v;
  for (int i = 0; i < 10; ++i) v.emplace_back(i, 0, 0);
  EXPECT_EQ(subsample(v, 20), v);
  const auto half = subsample(v, 5);
  ASSERT_EQ(half.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(half[static_cast<std::size_t>(i)].x, 2 * i);
}

}  // namespace
}  // namespace dsgx::planner
