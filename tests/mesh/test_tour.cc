#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"

namespace dsgx::mesh {
namespace {

TEST(GroundTruthTour, VisitsEveryReachableRoomWithinSpeedLimits) {
  const auto bundled = findBundledScene("office_600");
  if (!bundled) GTEST_SKIP() << "bundled scene office_600 is missing (scripts/make-bundled-scenes)";
  const GroundTruth gt = readGroundTruth(bundled->ground_truth);
  TourConfig cfg;
  const auto tour = groundTruthTour(gt, cfg);
  ASSERT_GT(tour.size(), 100u);
  const double max_step = cfg.speed_m_s / cfg.frame_rate_hz + 1e-9;
  const double max_turn = cfg.turn_rate_rad_s / cfg.frame_rate_hz + 1e-9;
  for (std::size_t i = 0; i < tour.size(); ++i) {
    EXPECT_TRUE(gt.footprint.navigable(tour[i].xy)) << i;
    if (i == 0) continue;
    EXPECT_NEAR(tour[i].t_s - tour[i - 1].t_s, 1.0 / cfg.frame_rate_hz, 1e-9);
    EXPECT_LE((tour[i].xy - tour[i - 1].xy).norm(), max_step) << i;
    EXPECT_LE(std::abs(std::remainder(tour[i].yaw_rad - tour[i - 1].yaw_rad, 2 * M_PI)), max_turn) << i;
  }
  for (const auto& room : gt.rooms) {
    if (!room.counted && !cfg.visit_uncounted_rooms) continue;
    bool has_cell = false;
    for (int y = 0; y < gt.footprint.height && !has_cell; ++y)
      for (int x = 0; x < gt.footprint.width && !has_cell; ++x)
        has_cell = gt.footprint.cells[static_cast<std::size_t>(y) * gt.footprint.width + x] &&
                   pointInPolygon(room.polygon, gt.footprint.origin + Eigen::Vector2d((x + 0.5) * gt.footprint.resolution_m,
                                                                                   (y + 0.5) * gt.footprint.resolution_m));
    if (!has_cell) continue;
    bool visited = false;
    for (const auto& p : tour) visited = visited || pointInPolygon(room.polygon, p.xy);
    EXPECT_TRUE(visited) << "room " << room.id << " (" << room.label << ") not visited";
  }
}

TEST(GroundTruthTour, LooksUpInPlaceAfterEachLevelTurn) {
  const auto bundled = findBundledScene("studio");
  if (!bundled) GTEST_SKIP() << "bundled scene studio is missing (scripts/make-bundled-scenes)";
  const GroundTruth gt = readGroundTruth(bundled->ground_truth);
  TourConfig cfg;
  cfg.look_up_rad = 0.4;
  const auto tour = groundTruthTour(gt, cfg);
  // Runs of tilted poses: each in place, every pose tilted by look_up_rad, turning a full
  // turn_in_place_rad, right after a level pose at the same place.
  const int per_turn = static_cast<int>(
      std::ceil(cfg.turn_in_place_rad / (cfg.turn_rate_rad_s / cfg.frame_rate_hz) - 1e-9));
  std::size_t runs = 0;
  for (std::size_t i = 1; i < tour.size(); ++i) {
    if (tour[i].tilt_up_rad == 0.0 || tour[i - 1].tilt_up_rad != 0.0) continue;
    ++runs;
    std::size_t j = i;
    while (j < tour.size() && tour[j].tilt_up_rad != 0.0) {
      EXPECT_DOUBLE_EQ(tour[j].tilt_up_rad, cfg.look_up_rad);
      EXPECT_LT((tour[j].xy - tour[i - 1].xy).norm(), 1e-12);
      ++j;
    }
    EXPECT_EQ(static_cast<int>(j - i), per_turn);
  }
  cfg.look_up_rad = 0.0;
  const auto level = groundTruthTour(gt, cfg);
  for (const auto& p : level) EXPECT_EQ(p.tilt_up_rad, 0.0);
  // One tilted turn at the start and at each visited room's viewpoint.
  EXPECT_GE(runs, 2u);
  EXPECT_EQ(tour.size() - level.size(), runs * static_cast<std::size_t>(per_turn));
}

TEST(GroundTruthTour, PathAvoidsNonNavigableCellsAndFailsWhenUnreachable) {
  NavigableFootprint fp;
  fp.resolution_m = 1.0;
  fp.width = 5;
  fp.height = 3;
  // A wall at x = 2 with a gap at y = 2.
  fp.cells = {1, 1, 0, 1, 1,
              1, 1, 0, 1, 1,
              1, 1, 1, 1, 1};
  const auto path = footprintPath(fp, {0.5, 0.5}, {4.5, 0.5});
  ASSERT_FALSE(path.empty());
  for (const auto& p : path) EXPECT_TRUE(fp.navigable(p));
  fp.cells[12] = 0;
  EXPECT_TRUE(footprintPath(fp, {0.5, 0.5}, {4.5, 0.5}).empty());
  GroundTruth gt;
  EXPECT_THROW(groundTruthTour(gt, TourConfig{}), InputError);
}

}  // namespace
}  // namespace dsgx::mesh
