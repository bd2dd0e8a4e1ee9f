// The map-dependent inputs of hallucination (planner/trajectory_terms.h) and the observed floor
// area of the stopping criterion (places/observed_area.h) on hand-set occupancy maps whose
// answers are known by counting.
#include <cmath>

#include <gtest/gtest.h>

#include "dsgx/places/observed_area.h"
#include "dsgx/planner/trajectory_terms.h"

namespace dsgx::planner {
namespace {

using places::GlobalIndex;

// Marks voxel (x, y, z) of the occupancy layer observed, occupied when `hit`.
void observe(places::VoxelMap& map, int x, int y, int z, bool hit) {
  places::OccupancyVoxel& v = map.occupancy().allocateVoxel(GlobalIndex{x, y, z});
  v.observed = true;
  v.log_odds = hit ? 2.0f : -2.0f;
}

TEST(ObservedArea, CountsFloorColumnsOnceInTheBand) {
  places::VoxelMap map;  // 0.10 m voxels; the floor at z = 0 lies on a voxel boundary
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 20; ++y) {
      observe(map, x, y, 0, true);   // the floor's voxel row
      observe(map, x, y, -1, true);  // below it: same column, counted once
    }
  for (int x = 0; x < 5; ++x) observe(map, x, 100, 15, false);  // 1.5 m up: out of the band
  EXPECT_NEAR(places::observedFloorAreaM2(map, 0.0, 0.1), 200 * 0.01, 1e-9);
  // Columns across a block boundary (8 voxels per block) and in negative coordinates.
  for (int x = -12; x < -2; ++x) observe(map, x, -3, 0, false);
  EXPECT_NEAR(places::observedFloorAreaM2(map, 0.0, 0.1), 210 * 0.01, 1e-9);
  EXPECT_NEAR(places::observedFloorAreaM2(map, 1.5, 0.0), 5 * 0.01, 1e-9);
  EXPECT_EQ(places::observedFloorAreaM2(places::VoxelMap{}, 0.0, 0.1), 0.0);
}

TEST(TrajectoryTerms, NoveltyIsTheUnobservedShareOfTheDisc) {
  places::VoxelMap map;
  // The half-plane x < 0 is observed free at 0.5 m above the floor; x ≥ 0 never seen.
  for (int x = -30; x < 0; ++x)
    for (int y = -30; y < 30; ++y) observe(map, x, y, 5, false);
  spectral::HallucinationConfig cfg;  // 1.5 m disc
  const auto sigma = noveltyFromMap(map, cfg, 0.0, 1.2);
  EXPECT_NEAR(sigma({{0.0, 0.0}, 0.0}), 0.5, 0.04);       // on the boundary: half
  EXPECT_NEAR(sigma({{-1.5, 0.0}, 0.0}), 0.0, 1e-12);     // the disc inside the seen half
  EXPECT_NEAR(sigma({{5.0, 0.0}, 0.0}), 1.0, 1e-12);      // in the unknown
  // Exact count for one disc.
  const NeighbourhoodStats s = neighbourhoodStats(map, {-0.05, 0.05}, 0.5, 0.2, 1.2);
  std::size_t columns = 0, unseen = 0;
  for (int x = -10; x <= 10; ++x)
    for (int y = -10; y <= 10; ++y) {
      const Eigen::Vector2d c((x + 0.5) * 0.1, (y + 0.5) * 0.1);
      if ((c - Eigen::Vector2d(-0.05, 0.05)).norm() > 0.5) continue;
      ++columns;
      unseen += x >= 0 ? 1 : 0;
    }
  EXPECT_EQ(s.columns, columns);
  EXPECT_NEAR(s.unobserved_share, static_cast<double>(unseen) / columns, 1e-12);
  EXPECT_EQ(s.occupied_share, 0.0);
}

TEST(TrajectoryTerms, LoopProbabilityGrowsWithStructureAroundTheOverlap) {
  places::VoxelMap map;
  for (int x = -20; x < 20; ++x)
    for (int y = -20; y < 20; ++y) observe(map, x, y, 5, false);
  spectral::HallucinationConfig cfg;
  cfg.structure_share_for_certain = 0.3;
  const auto p_lc = loopProbabilityFromMap(map, cfg, 0.0, 1.2);
  EXPECT_EQ(p_lc({{0.0, 0.0}, 0.0}, {{0.5, 0.0}, 0.0}), 0.0);  // an empty room: nothing to register
  // A wall (a row of occupied columns at y = 0.5 m) and a cabinet near the overlap.
  for (int x = -20; x < 20; ++x) observe(map, x, 5, 8, true);
  const NeighbourhoodStats s = neighbourhoodStats(map, {0.25, 0.0}, 1.5, 0.2, 1.2);
  ASSERT_GT(s.occupied_share, 0.0);
  EXPECT_NEAR(p_lc({{0.0, 0.0}, 0.0}, {{0.5, 0.0}, 0.0}), std::min(1.0, s.occupied_share / 0.3),
              1e-12);
  for (int x = -15; x < 15; ++x)
    for (int y = -15; y < 5; ++y) observe(map, x, y, 3, true);
  EXPECT_EQ(p_lc({{0.0, 0.0}, 0.0}, {{0.5, 0.0}, 0.0}), 1.0);
}

}  // namespace
}  // namespace dsgx::planner
