// Oracle tests of TSDF and occupancy integration against analytic scenes.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "dsgx/core/error.h"
#include "map_test_util.h"
#include "synthetic_frames.h"

namespace dsgx::places {
namespace {

using testing::SyntheticScene;

constexpr double kVoxel = 0.10;

TEST(Tsdf, PlaneZeroCrossingAndBandValues) {
  SyntheticScene scene;
  const double wall_x = 2.03;
  scene.addPlane({wall_x, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  VoxelMap map;
  const auto k = testing::intrinsics(160, 120);
  map.integrate(scene.render(k, render::sensorPose({0, 0.02, 1.0}, 0.0)));
  const GridGeometry& g = map.geometry();
  int crossings = 0, band = 0;
  for (int y = -3; y <= 3; ++y)
    for (int z = 7; z <= 13; ++z) {
      for (int x = 12; x < 23; ++x) {
        const TsdfVoxel* a = map.tsdf().findVoxel({x, y, z});
        const TsdfVoxel* b = map.tsdf().findVoxel({x + 1, y, z});
        ASSERT_TRUE(a && b);
        const double ca = g.centerOf({x, y, z}).x();
        const double truth = wall_x - ca;
        if (std::abs(truth) <= 0.25) {
          ASSERT_GT(a->weight, 0.0f);
          EXPECT_NEAR(a->distance_m, truth, 0.3 * kVoxel) << "x " << ca;
          ++band;
        }
        if (a->weight > 0 && b->weight > 0 && (a->distance_m >= 0) != (b->distance_m >= 0)) {
          const double t = a->distance_m / (a->distance_m - b->distance_m);
          EXPECT_NEAR(ca + t * kVoxel, wall_x, 0.5 * kVoxel);
          ++crossings;
        }
      }
    }
  EXPECT_EQ(crossings, 49);
  EXPECT_GT(band, 49 * 4);
}

TEST(Tsdf, SphereZeroCrossingAndBandValues) {
  SyntheticScene scene;
  const Eigen::Vector3d c(3.0, 0.04, 1.02);
  const double r = 0.7;
  scene.addSphere(c, r, SyntheticScene::cls("box"), 1);
  VoxelMap map;
  const Eigen::Vector3d eye(0.5, 0.0, 1.0);
  map.integrate(scene.render(testing::intrinsics(320, 240), testing::lookAt(eye, c)));
  const GridGeometry& g = map.geometry();
  const Eigen::Vector3d to_eye = (eye - c).normalized();
  int crossings = 0, band = 0;
  for (const BlockIndex& bi : map.tsdf().sortedBlockIndices()) {
    const Block<TsdfVoxel>& block = *map.tsdf().findBlock(bi);
    for (std::size_t i = 0; i < block.voxels().size(); ++i) {
      const GlobalIndex gi = g.globalOf(bi, g.fromLinear(i));
      const Eigen::Vector3d p = g.centerOf(gi);
      const TsdfVoxel& v = block.voxel(i);
      const Eigen::Vector3d radial = (p - c).normalized();
      const double cos_angle = radial.dot(to_eye);
      const double truth = (p - c).norm() - r;
      if (cos_angle > std::cos(10 * M_PI / 180) && std::abs(truth) <= 0.2) {
        ASSERT_GT(v.weight, 0.0f);
        EXPECT_NEAR(v.distance_m, truth, 0.3 * kVoxel);
        ++band;
      }
      const TsdfVoxel* nx = map.tsdf().findVoxel(gi + GlobalIndex(-1, 0, 0));  // toward the eye
      if (cos_angle > std::cos(30 * M_PI / 180) && nx && v.weight > 0 && nx->weight > 0 &&
          (v.distance_m >= 0) != (nx->distance_m >= 0)) {
        const double t = v.distance_m / (v.distance_m - nx->distance_m);
        const Eigen::Vector3d zero = p - Eigen::Vector3d(t * kVoxel, 0, 0);
        EXPECT_NEAR((zero - c).norm(), r, 0.5 * kVoxel);
        ++crossings;
      }
    }
  }
  EXPECT_GE(band, 10);
  EXPECT_GE(crossings, 20);
}

TEST(Occupancy, FreeBeforeWallOccupiedAtWallUnknownBehind) {
  SyntheticScene scene;
  scene.addPlane({3.02, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  VoxelMap map;
  map.integrate(scene.render(testing::intrinsics(160, 120), render::sensorPose({0.05, 0.05, 1.05}, 0.0)));
  for (double x = 0.35; x < 2.9; x += kVoxel) {
    const auto p = map.occupancyProbabilityAt({x, 0.05, 1.05});
    ASSERT_TRUE(p.has_value()) << x;
    EXPECT_LT(*p, 0.5) << x;
  }
  const auto wall = map.occupancyProbabilityAt({3.05, 0.05, 1.05});
  ASSERT_TRUE(wall.has_value());
  EXPECT_GT(*wall, 0.5);
  for (double x = 3.15; x < 4.0; x += kVoxel)
    EXPECT_FALSE(map.occupancyProbabilityAt({x, 0.05, 1.05}).has_value()) << x;
  // Behind the surface the TSDF band is observed, beyond it nothing is.
  EXPECT_TRUE(map.distanceAt({3.15, 0.05, 1.05}).has_value());
  EXPECT_FALSE(map.distanceAt({3.55, 0.05, 1.05}).has_value());
}

TEST(Occupancy, NoReturnClearsOnlyWhenConfigured) {
  SyntheticScene empty;
  const auto k = testing::intrinsics(64, 48);
  const auto pose = render::sensorPose({0, 0, 1}, 0.0);
  VoxelMap off;
  off.integrate(empty.render(k, pose));
  EXPECT_EQ(off.tsdf().blockCount(), 0u);
  MapConfig cfg;
  cfg.clear_no_return = true;
  cfg.max_integration_range_m = 3.0;
  VoxelMap on(cfg);
  on.integrate(empty.render(k, pose));
  const auto p = on.occupancyProbabilityAt({2.0, 0.05, 1.05});
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(*p, 0.5);
  EXPECT_FALSE(on.occupancyProbabilityAt({3.6, 0.05, 1.05}).has_value());
  // Free space only: no surface anywhere.
  for (const auto& [i, b] : on.tsdf().blocks())
    for (const auto& v : b->voxels()) ASSERT_TRUE(v.weight == 0 || v.distance_m > 0);
}

// A wall 4.5 m ahead with a 3 m range: the returns are beyond the range, so by default they
// clear free space up to 3 m (no surface, nothing past it); with clear_beyond_range off the
// frame integrates nothing.
TEST(Occupancy, ReturnsBeyondRangeClearToTheRange) {
  SyntheticScene scene;
  scene.addPlane({4.5, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  const auto k = testing::intrinsics(64, 48);
  const auto frame = scene.render(k, render::sensorPose({0, 0, 1}, 0.0));
  MapConfig cfg;
  cfg.max_integration_range_m = 3.0;
  VoxelMap on(cfg);
  on.integrate(frame);
  const auto p = on.occupancyProbabilityAt({2.0, 0.05, 1.05});
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(*p, 0.5);
  EXPECT_FALSE(on.occupancyProbabilityAt({3.6, 0.05, 1.05}).has_value());
  EXPECT_FALSE(on.distanceAt({4.45, 0.05, 1.05}).has_value());
  for (const auto& [i, b] : on.tsdf().blocks())
    for (const auto& v : b->voxels()) ASSERT_TRUE(v.weight == 0 || v.distance_m > 0);
  cfg.clear_beyond_range = false;
  VoxelMap off(cfg);
  off.integrate(frame);
  EXPECT_EQ(off.tsdf().blockCount(), 0u);
}

TEST(Map, BadInputsThrowInputError) {
  SyntheticScene scene;
  scene.addPlane({2, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  const auto k = testing::intrinsics(32, 24);
  const render::Frame good = scene.render(k, render::sensorPose({0, 0, 1}, 0.0));
  VoxelMap map;
  render::Frame f = good;
  f.T_world_sensor.translation().x() = std::nan("");
  EXPECT_THROW(map.integrate(f), InputError);
  f = good;
  f.T_world_sensor.linear() *= 2.0;
  EXPECT_THROW(map.integrate(f), InputError);
  f = good;
  f.T_world_sensor.linear().col(0) *= -1.0;  // a reflection
  EXPECT_THROW(map.integrate(f), InputError);
  f = good;
  f.depth_m.pop_back();
  EXPECT_THROW(map.integrate(f), InputError);
  f = good;
  f.class_id.resize(3);
  EXPECT_THROW(map.integrate(f), InputError);
  f = good;
  f.class_id[5] = 4000;
  EXPECT_THROW(map.integrate(f), InputError);
  render::Frame empty;
  EXPECT_THROW(map.integrate(empty), InputError);
  f = good;
  f.intrinsics.fx = 0;
  EXPECT_THROW(map.integrate(f), InputError);
  EXPECT_EQ(map.tsdf().blockCount(), 0u);
  // NaN / negative depths are "no return", not errors.
  f = good;
  f.depth_m[0] = std::nanf("");
  f.depth_m[1] = -1.0f;
  EXPECT_NO_THROW(map.integrate(f));
  EXPECT_GT(map.tsdf().blockCount(), 0u);
}

TEST(Map, BadConfigNamesTheKey) {
  auto message = [](MapConfig c) {
    try {
      VoxelMap m(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MapConfig c;
  c.voxel_size_m = 0.0;
  EXPECT_NE(message(c).find("map.voxel_size_m"), std::string::npos);
  c = {};
  c.voxel_size_m = -0.1;
  EXPECT_NE(message(c).find("map.voxel_size_m"), std::string::npos);
  c = {};
  c.voxels_per_side = 1;
  EXPECT_NE(message(c).find("map.voxels_per_side"), std::string::npos);
  c = {};
  c.voxels_per_side = 4;
  c.truncation_voxels = 5;
  EXPECT_NE(message(c).find("map.truncation_voxels"), std::string::npos);
  c = {};
  c.max_integration_range_m = 0.05;
  EXPECT_NE(message(c).find("map.max_integration_range_m"), std::string::npos);
}

std::vector<render::Frame> furnishedRoomFrames(int width, int height) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {5, 4, 2.6});
  scene.addBox({1.0, 1.0, 0}, {2.0, 1.6, 0.75}, SyntheticScene::cls("table"), 2);
  scene.addSphere({3.5, 2.8, 0.5}, 0.4, SyntheticScene::cls("box"), 3);
  std::vector<render::Frame> out;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 6; ++i) {
    auto f = scene.render(testing::intrinsics(width, height),
                          render::sensorPose({2.5, 2.0, 1.3}, i * M_PI / 3, 0.3));
    testing::applyLabelNoise(f, 0.2, rng, 52);
    out.push_back(std::move(f));
  }
  return out;
}

TEST(Map, BitIdenticalWithOneAndTwoThreads) {
  const auto frames = furnishedRoomFrames(200, 150);
  VoxelMap one, two;
  tbb::task_arena a1(1), a2(2);
  for (const auto& f : frames) {
    a1.execute([&] { one.integrate(f); });
    a2.execute([&] { two.integrate(f); });
  }
  EXPECT_GT(one.tsdf().blockCount(), 10u);
  testing::expectLayersIdentical(one, two);
}

TEST(ActiveWindow, FrozenBlockIsNotUpdated) {
  SyntheticScene scene;
  scene.addPlane({2.55, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  const auto k = testing::intrinsics(120, 90);
  const auto near = scene.render(k, render::sensorPose({0.0, 0.05, 1.05}, 0.0));
  const auto far = scene.render(k, render::sensorPose({-2.5, 0.0, 1.0}, 0.0));
  MapConfig cfg;
  cfg.max_integration_range_m = 8.0;
  cfg.active_window_radius_m = 3.0;
  VoxelMap map(cfg);
  map.integrate(near);
  const BlockIndex wall_block = map.geometry().blockOf(map.geometry().globalIndexOf({2.45, 0.05, 1.05}));
  const Block<TsdfVoxel>* block = map.tsdf().findBlock(wall_block);
  ASSERT_NE(block, nullptr);
  const std::vector<TsdfVoxel> before = block->voxels();
  const std::uint64_t generation = block->generation;
  const IntegrationStats s = map.integrate(far);
  EXPECT_GT(s.frozen_blocks, 0u);
  EXPECT_TRUE(block->frozen);
  EXPECT_EQ(block->generation, generation);
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(testing::bits(before[i].distance_m), testing::bits(block->voxel(i).distance_m));
    ASSERT_EQ(testing::bits(before[i].weight), testing::bits(block->voxel(i).weight));
  }
  // Control: without the window the same frame does change the block.
  cfg.active_window_radius_m = 100.0;
  VoxelMap open(cfg);
  open.integrate(near);
  const auto gen_open = open.tsdf().findBlock(wall_block)->generation;
  open.integrate(far);
  EXPECT_GT(open.tsdf().findBlock(wall_block)->generation, gen_open);
}

// A revisit: the sensor comes back near a frozen block, which thaws and is updated again (a
// room first glimpsed from afar, frozen, then entered must not stay as first seen).
TEST(ActiveWindow, FrozenBlockThawsWhenTheSensorReturns) {
  SyntheticScene scene;
  scene.addPlane({2.55, 0, 0}, {-1, 0, 0}, SyntheticScene::cls("wall"), 1);
  const auto k = testing::intrinsics(120, 90);
  MapConfig cfg;
  cfg.max_integration_range_m = 8.0;
  cfg.active_window_radius_m = 3.0;
  VoxelMap map(cfg);
  map.integrate(scene.render(k, render::sensorPose({0.0, 0.05, 1.05}, 0.0)));
  const BlockIndex wall_block = map.geometry().blockOf(map.geometry().globalIndexOf({2.45, 0.05, 1.05}));
  const Block<TsdfVoxel>* block = map.tsdf().findBlock(wall_block);
  ASSERT_NE(block, nullptr);
  map.integrate(scene.render(k, render::sensorPose({-2.5, 0.0, 1.0}, 0.0)));
  ASSERT_TRUE(block->frozen);
  const std::uint64_t generation = block->generation;
  const IntegrationStats back = map.integrate(scene.render(k, render::sensorPose({0.5, -0.05, 1.0}, 0.0)));
  EXPECT_EQ(back.frozen_blocks, 0u);
  EXPECT_FALSE(block->frozen);
  EXPECT_GT(block->generation, generation);
}

TEST(Map, MemoryGrowsWithMappedArea) {
  const auto frames = furnishedRoomFrames(160, 120);
  VoxelMap map;
  const std::size_t empty = map.memoryBytes();
  core::Timings timings;
  map.integrate(frames[0], &timings);
  EXPECT_EQ(timings.snapshot().at("places/tsdf_integrate").count, 1u);
  const std::size_t one = map.memoryBytes();
  for (const auto& f : frames) map.integrate(f);
  EXPECT_GT(one, empty);
  EXPECT_GE(map.memoryBytes(), one);
  EXPECT_GT(map.observedVoxelCount(), 1000u);
  EXPECT_EQ(map.framesIntegrated(), frames.size() + 1);
}

// floorDiv's shift path (powers of two) and division path both round towards minus infinity.
TEST(Index, FloorDivRoundsDownForEveryDivisor) {
  for (const int b : {1, 2, 3, 5, 8, 16, 17, 32, 64})
    for (int a = -1000; a <= 1000; ++a)
      ASSERT_EQ(detail::floorDiv(a, b), static_cast<int>(std::floor(static_cast<double>(a) / b)))
          << a << " / " << b;
  const GridGeometry geo{0.1, 16};
  EXPECT_EQ(geo.blockOf(GlobalIndex(-1, -16, -17)), BlockIndex(-1, -1, -2));
  EXPECT_EQ(geo.voxelOf(GlobalIndex(-1, -16, -17)), VoxelIndex(15, 0, 15));
}

}  // namespace
}  // namespace dsgx::places
