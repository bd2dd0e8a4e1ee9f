// Voxel frontiers on an analytic half-observed room: a camera at the centre of an 8 x 4 x 2.5 m
// box room looks only towards -x (two level frames of 90 deg FoV at yaw 135 and 225 deg), so the
// observed space is exactly the half x < 4 m, bounded by the plane x = 4 m through the camera.
// Frontier voxels must lie on that plane (voxel column x in [3.9, 4.0)) and nowhere else, except
// in the small cone above and below the camera that no frame sees; every free voxel of the
// plane must be one. Also: incremental = full re-extraction frame by frame; cluster splitting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "synthetic_frames.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/render/camera.h"

namespace dsgx::places {
namespace {


constexpr double kCamX = 4.0, kCamY = 2.0, kCamZ = 1.25;

render::Intrinsics wideCamera() {
  render::Intrinsics k;
  k.width = 128;
  k.height = 128;
  k.fx = k.fy = 64.0;  // 90 deg both ways
  k.cx = k.cy = 64.0;
  return k;
}

std::vector<render::Frame> halfRoomFrames() {
  places::testing::SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {8, 4, 2.5});
  std::vector<render::Frame> frames;
  for (const double yaw_deg : {135.0, 225.0})
    frames.push_back(scene.render(wideCamera(),
                                  render::sensorPose({kCamX, kCamY, kCamZ}, yaw_deg * M_PI / 180, 0.0)));
  return frames;
}

FrontierConfig bandConfig() {
  FrontierConfig c;
  c.min_height_m = 0.9;  // voxel centres 0.95 .. 1.55: within +-0.3 m of the camera
  c.max_height_m = 1.6;
  return c;
}

double distToCamera(const Eigen::Vector3d& p) { return std::hypot(p.x() - kCamX, p.y() - kCamY); }

TEST(FrontierVoxels, LieExactlyOnTheBoundaryOfTheObservedHalf) {
  places::VoxelMap map;
  for (const auto& f : halfRoomFrames()) map.integrate(f);
  const FrontierConfig config = bandConfig();
  const std::vector<GlobalIndex> frontier = extractAllFrontiers(map, config, 0.0);
  ASSERT_FALSE(frontier.empty());
  const auto& geo = map.geometry();
  std::set<GlobalIndex> set(frontier.begin(), frontier.end());
  std::size_t on_plane = 0;
  for (const GlobalIndex& g : frontier) {
    const Eigen::Vector3d c = geo.centerOf(g);
    EXPECT_GE(c.z(), 0.9);
    EXPECT_LE(c.z(), 1.6);
    if (distToCamera(c) <= 0.5) continue;  // the unseen cone above / below the camera
    EXPECT_EQ(g.x, 39) << "frontier voxel off the boundary at " << c.transpose();
    on_plane += g.x == 39 ? 1 : 0;
  }
  // Completeness: every voxel of the plane's column inside the room (away from the walls'
  // occupied band and the camera's cone) is free and a frontier.
  std::size_t expected = 0;
  for (int z = 10; z <= 15; ++z)
    for (int y = 2; y <= 37; ++y) {
      const GlobalIndex g(39, y, z);
      if (distToCamera(geo.centerOf(g)) <= 0.5) continue;
      ++expected;
      EXPECT_TRUE(isFreeVoxel(map, g, 0.0)) << y << " " << z;
      EXPECT_TRUE(isUnobservedVoxel(map, GlobalIndex(40, y, z))) << y << " " << z;
      EXPECT_TRUE(set.count(g)) << "missing frontier voxel y=" << y << " z=" << z;
    }
  EXPECT_GE(on_plane, expected);
  // The walls of the observed half (seen at grazing angles) carry no frontier, except where
  // they meet the boundary plane.
  for (const GlobalIndex& g : frontier) {
    if (g.x == 39) continue;
    EXPECT_GT(g.y, 0);
    EXPECT_LT(g.y, 39);
    EXPECT_GT(g.x, 0);
  }
}

TEST(FrontierVoxels, TwentySixNeighbourhoodIsASuperset) {
  places::VoxelMap map;
  for (const auto& f : halfRoomFrames()) map.integrate(f);
  FrontierConfig c6 = bandConfig();
  FrontierConfig c26 = c6;
  c26.use_26_neighbourhood = true;
  const auto f6 = extractAllFrontiers(map, c6, 0.0);
  const auto f26 = extractAllFrontiers(map, c26, 0.0);
  EXPECT_TRUE(std::includes(f26.begin(), f26.end(), f6.begin(), f6.end()));
  EXPECT_GE(f26.size(), f6.size());
}

TEST(FrontierVoxels, IncrementalEqualsFullExtractionFrameByFrame) {
  places::testing::SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {6, 5, 2.5});
  scene.addBox({2.0, 2.0, 0.0}, {2.8, 2.6, 0.9}, places::testing::SyntheticScene::cls("table"), 2);
  places::VoxelMap map;
  FrontierConfig config;
  FrontierExtractor extractor(config);
  render::Intrinsics k = wideCamera();
  std::size_t partial = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d eye(1.0 + 0.5 * i, 1.0 + 0.3 * i, 1.0);
    map.integrate(scene.render(k, render::sensorPose(eye, 0.7 * i, 0.3)));
    const FrontierUpdateStats stats = extractor.update(map, 0.0);
    if (i > 0) {
      EXPECT_FALSE(stats.full);
      partial += stats.blocks_extracted < stats.blocks_total ? 1 : 0;
    }
    EXPECT_EQ(extractor.voxels(), extractAllFrontiers(map, config, 0.0)) << "frame " << i;
  }
  EXPECT_GT(partial, 0u);  // some updates re-extracted only part of the map
}

TEST(FrontierVoxels, ConfigErrorsNameTheKey) {
  FrontierConfig c;
  c.min_height_m = 2.0;
  c.max_height_m = 1.0;
  try {
    FrontierExtractor e(c, nullptr, "voxel_frontier.frontier");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_frontier.frontier.min_height_m"), std::string::npos);
  }
}

// Clusters: connectivity and the recursive principal-axis split.
places::GridGeometry geometry() { return places::GridGeometry{0.1, 8}; }

TEST(FrontierClusters, SeparateComponentsAndDropSmallOnes) {
  std::vector<GlobalIndex> v;
  for (int x = 0; x < 10; ++x) v.emplace_back(x, 0, 0);
  for (int x = 0; x < 10; ++x) v.emplace_back(x, 5, 0);          // 5 voxels away: separate
  for (int x = 0; x < 3; ++x) v.emplace_back(x + 20, 20, 0);     // too small
  v.emplace_back(10, 1, 1);                                      // diagonal: joins the first
  const auto clusters = clusterFrontiers(v, geometry(), 1000, 5);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].voxels.size(), 11u);
  EXPECT_EQ(clusters[1].voxels.size(), 10u);
  EXPECT_NEAR(clusters[1].centroid.y(), 0.55, 1e-9);
}

TEST(FrontierClusters, AFarVoxelSetClustersAsItsPartsDo) {
  // Random blobs near the origin (their bounding box: a bit set) and the same blobs with one
  // far-away cluster added (a box past VoxelSet::kMaxCells: a hash set). The near clusters
  // must come out the same, voxel for voxel and in the same order.
  std::vector<GlobalIndex> near;
  unsigned state = 12345u;
  const auto next = [&state](int n) {
    state = state * 1103515245u + 12345u;
    return static_cast<int>((state >> 8) % static_cast<unsigned>(n));
  };
  for (int i = 0; i < 3000; ++i) near.emplace_back(next(60), next(40), next(6));
  near.push_back(near.front());  // a repeat counts once
  std::vector<GlobalIndex> far = near;
  for (int x = 0; x < 8; ++x) far.emplace_back(200000 + x, 150000, 900);
  const auto a = clusterFrontiers(near, geometry(), 1000, 2);
  const auto b = clusterFrontiers(far, geometry(), 1000, 2);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(b.size(), a.size() + 1);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].voxels, b[k].voxels) << k;
  EXPECT_EQ(b.back().voxels.size(), 8u);
  std::size_t total = 0;
  for (const auto& c : a) total += c.voxels.size();
  EXPECT_LE(total, near.size() - 1);
}

TEST(FrontierClusters, LargeClustersSplitAlongTheirPrincipalAxis) {
  // A 100 x 3 voxel strip along a diagonal of the xy plane.
  std::vector<GlobalIndex> v;
  for (int i = 0; i < 100; ++i)
    for (int w = 0; w < 3; ++w) v.emplace_back(i + w, i - w, 4);
  const auto whole = makeCluster(v, geometry());
  EXPECT_NEAR(std::abs(whole.principal_axis.dot(Eigen::Vector3d(1, 1, 0).normalized())), 1.0, 1e-6);
  const auto pieces = clusterFrontiers(v, geometry(), 40, 1);
  // 300 -> 150 -> 75 -> 37/38: eight pieces, each a slab across the strip.
  ASSERT_EQ(pieces.size(), 8u);
  std::size_t total = 0;
  for (const auto& p : pieces) {
    EXPECT_LE(p.voxels.size(), 40u);
    EXPECT_GE(p.voxels.size(), 30u);
    total += p.voxels.size();
    // Each piece is a contiguous interval of the strip's length coordinate (x + y).
    int lo = 1 << 30, hi = -(1 << 30);
    for (const auto& g : p.voxels) lo = std::min(lo, g.x + g.y), hi = std::max(hi, g.x + g.y);
    EXPECT_LE((hi - lo) / 2 + 1, static_cast<int>(p.voxels.size()) / 3 + 2);
  }
  EXPECT_EQ(total, v.size());
  // splitCluster alone keeps every voxel exactly once.
  std::set<GlobalIndex> seen;
  for (const auto& p : splitCluster(whole, geometry(), 40))
    for (const auto& g : p.voxels) EXPECT_TRUE(seen.insert(g).second);
  EXPECT_EQ(seen.size(), v.size());
}

}  // namespace
}  // namespace dsgx::places
