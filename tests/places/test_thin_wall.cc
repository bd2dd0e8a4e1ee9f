// TSDF / occupancy agreement (MapConfig::free_space_max_log_odds): a thin wall seen from both
// sides must not put ESDF sites into the free space in front of its near face. Analytic scene,
// noise-free frames; the oracle is the exact distance to the wall's near face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dsgx/core/error.h"
#include "dsgx/places/front_end.h"
#include "map_test_util.h"
#include "synthetic_frames.h"

namespace dsgx::places {
namespace {

using testing::SyntheticScene;

constexpr double kNearFaceX = 3.02;  // the wall spans x in [3.02, 3.08] (6 cm), y in [0, 2.6]
constexpr double kFarFaceX = 3.08;

// A 6 x 4 x 2.5 m room split by the thin wall (a 1.4 m opening at y > 2.6). The near side
// (x < 3.02) is seen in 2 frames, the far side in 10, as when a robot looks at a partition
// from the next room for a while and passes along its other side once.
std::unique_ptr<FrontEnd> mapThinWall(double free_space_max_log_odds) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {6, 4, 2.5});
  scene.addBox({kNearFaceX, 0, 0}, {kFarFaceX, 2.6, 2.5}, SyntheticScene::cls("wall"), 2);
  FrontEndConfig cfg;
  cfg.map.free_space_max_log_odds = free_space_max_log_odds;
  auto fe = std::make_unique<FrontEnd>(cfg);
  const auto k = testing::intrinsics(160, 120);
  for (double pitch_deg : {0.0, -12.0})
    fe->processFrame(scene.render(k, render::sensorPose({1.2, 1.3, 1.0}, 0.0, pitch_deg * M_PI / 180)));
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d eye(4.4 + 0.15 * i, 0.8 + 0.1 * i, 1.0);
    fe->processFrame(scene.render(k, testing::lookAt(eye, {kFarFaceX, 1.3, 0.9 + 0.02 * i})));
  }
  fe->flush();
  return fe;
}

struct NearSide {
  int phantoms = 0;        // free voxels whose ESDF distance is negative (inside an obstacle)
  int checked = 0;
  double max_error_m = 0;  // max |ESDF - true distance|
};

// Voxels 0.17 and 0.27 m in front of the near face, within the wall's span and away from
// every other surface (true distance = distance to the near face). Sites (|tsdf| < 2 voxels)
// carry their TSDF value, the others the propagated distance: both must match the truth.
NearSide nearSide(const FrontEnd& fe) {
  NearSide out;
  const GridGeometry& g = fe.map().geometry();
  for (double x : {2.75, 2.85})
    for (double y = 0.65; y < 2.0; y += 0.1)
      for (double z = 0.55; z < 1.5; z += 0.1) {
        const EsdfVoxel* e = fe.esdf().layer().findVoxel(g.globalIndexOf({x, y, z}));
        if (!e || !e->observed) continue;
        ++out.checked;
        out.phantoms += e->distance_m < 0.0f ? 1 : 0;
        out.max_error_m = std::max(out.max_error_m, std::fabs(e->distance_m - (kNearFaceX - x)));
      }
  return out;
}

TEST(ThinWall, FarSideViewsLeaveTheNearSideDistancesTrue) {
  const auto map = mapThinWall(MapConfig{}.free_space_max_log_odds);
  const FrontEnd& fe = *map;
  const NearSide near = nearSide(fe);
  EXPECT_GT(near.checked, 200);
  EXPECT_EQ(near.phantoms, 0);
  // Measured 0.019 m (0.309 m without the rule); the ESDF's own error near a surface is up to
  // ~0.3 voxel (esdf_integrator.h).
  EXPECT_LE(near.max_error_m, 0.03);
  // The wall is still an obstacle: its voxels are sites or inside, and the free space beyond
  // the far face is still close to it.
  const GridGeometry& g = fe.map().geometry();
  for (double y = 0.65; y < 2.0; y += 0.1)
    for (double z = 0.55; z < 1.5; z += 0.1) {
      const EsdfVoxel* wall = fe.esdf().layer().findVoxel(g.globalIndexOf({3.05, y, z}));
      ASSERT_TRUE(wall && wall->observed);
      EXPECT_TRUE(wall->fixed || wall->inside) << y << " " << z;
      const EsdfVoxel* beyond = fe.esdf().layer().findVoxel(g.globalIndexOf({3.25, y, z}));
      ASSERT_TRUE(beyond && beyond->observed);
      EXPECT_LT(beyond->distance_m, 3.25 - kFarFaceX + 0.06) << y << " " << z;
    }
}

TEST(ThinWall, WithoutTheAgreementTheFarSideMakesPhantomSites) {
  // At the occupancy clamp the rule never applies (the pre-fix integration).
  const auto map = mapThinWall(MapConfig{}.occupancy_min_log_odds);
  const NearSide near = nearSide(*map);
  EXPECT_GT(near.checked, 200);
  EXPECT_GT(near.phantoms, near.checked / 4);  // measured 168 of 280
  EXPECT_GT(near.max_error_m, 0.2);
}

TEST(ThinWall, BadFreeSpaceLogOddsIsRejected) {
  MapConfig cfg;
  cfg.free_space_max_log_odds = 0.5;
  try {
    VoxelMap map(cfg);
    FAIL() << "accepted a positive free_space_max_log_odds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("map.free_space_max_log_odds"), std::string::npos);
  }
}

}  // namespace
}  // namespace dsgx::places
