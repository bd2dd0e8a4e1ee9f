// SSMI's exploration loop on an analytic case: the 6 x 4 x 2.5 m box room of the navigation
// tests (exact ESDF, grid places), of which the semantic octree has seen only what a
// look-around from (1, 2) with a 2.5 m range shows: the room's eastern part stays unknown, so
// the map has frontiers, and the decision is a deterministic function of map and robot pose.
// Oracles: a frontier whose cells are still unknown stays a candidate after its goal was
// reached (the published loop has no visited-goal rule); the goal counts as reached, and a
// re-plan is due, within goal_check_radius_m; a goal whose navigation failed is blacklisted
// for blacklist_retry_s, then retried, and dropped for good after max_goal_failures; rays come
// from every 50th pixel in raster order of the image's top half.
#include <gtest/gtest.h>

#include <cmath>

#include "../places/synthetic_frames.h"
#include "../planner/navigation_fixtures.h"
#include "dsgx/render/camera.h"
#include "dsgx/ssmi/ssmi_planner.h"

namespace dsgx::ssmi {
namespace {

using planner::PlannerStatus;
using planner::testing::AnalyticRoom;

constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;

SsmiCamera camera320() {
  SsmiCamera c;
  c.intrinsics = places::testing::intrinsics(320, 240);
  c.max_range_m = 5.0;
  c.camera_height_m = kCameraHeightM;
  c.camera_pitch_rad = kPitchRad;
  return c;
}

struct Fixture {
  AnalyticRoom room{false};
  dsg::SceneGraph graph = planner::testing::gridPlaces(false);
  SsmiNavigation navigation;
  std::unique_ptr<SsmiPlanner> planner;
  const Eigen::Vector2d start{1.0, 2.0};

  explicit Fixture(SsmiConfig config = {}) {
    config.integration_pixel_stride = 2;
    planner = std::make_unique<SsmiPlanner>(config, camera320(), navigation);
    places::testing::SyntheticScene scene;
    scene.addRoom({0, 0, 0}, {planner::testing::kRoomX, planner::testing::kRoomY,
                              planner::testing::kRoomZ});
    const render::Intrinsics k = places::testing::intrinsics(160, 120);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Isometry3d T = render::sensorPose({start.x(), start.y(), kCameraHeightM},
                                                     2 * M_PI * i / 8, kPitchRad);
      planner->observe(scene.render(k, T, 2.5));
    }
  }

  planner::PlannerState state(const Eigen::Vector2d& robot, double t_s, std::uint64_t index) const {
    planner::PlannerState s;
    s.graph = &graph;
    s.esdf = room.esdf.get();
    s.robot = {robot, 0.0};
    s.floor_z_m = 0.0;
    s.sim_time_s = t_s;
    s.decision_index = index;
    return s;
  }

  // True when one of the last decision's candidates has its goal at `xy`.
  bool candidateAt(const Eigen::Vector2d& xy) const {
    for (const SsmiCandidate& c : planner->lastDecision().candidates)
      if ((c.goal.xy - xy).norm() < 1e-9) return true;
    return false;
  }
};

TEST(SsmiReplanning, TheLookAroundLeavesTheEastUnknown) {
  Fixture f;
  const planner::PlanResult r = f.planner->plan(f.state(f.start, 10, 0), {});
  ASSERT_EQ(r.status, PlannerStatus::kGoalFound) << r.message;
  EXPECT_GE(f.planner->lastDecision().frontiers, 1u);
  EXPECT_FALSE(f.planner->lastDecision().failsafe);
  // The goal lies beyond what a 2.5 m range showed from x = 1 (walls at x = 0 and y = 0, 4).
  EXPECT_GT(r.goal.pose.xy.x(), 2.0) << r.message;
  EXPECT_GT(r.goal.utility, 0.0);
  // The goal's heading is the path's last leg.
  const Eigen::Vector2d leg = r.path.back() - r.path[r.path.size() - 2];
  EXPECT_NEAR(r.goal.pose.yaw_rad, std::atan2(leg.y(), leg.x()), 1e-9);
}

TEST(SsmiReplanning, AReachedGoalKeepsItsFrontierWhileItIsUnobserved) {
  Fixture f;
  const planner::PlanResult first = f.planner->plan(f.state(f.start, 10, 0), {});
  ASSERT_EQ(first.status, PlannerStatus::kGoalFound) << first.message;
  const Eigen::Vector2d goal = first.goal.pose.xy;
  const std::size_t frontiers = f.planner->lastDecision().frontiers;
  // Reached, but nothing new was integrated: the frontier's cells are still unknown.
  f.planner->goalFinished(f.state(goal, 20, 1), true);
  const planner::PlanResult second = f.planner->plan(f.state(f.start, 21, 1), {});
  ASSERT_EQ(second.status, PlannerStatus::kGoalFound) << second.message;
  EXPECT_EQ(f.planner->lastDecision().frontiers, frontiers);
  EXPECT_EQ(f.planner->lastDecision().blacklisted, 0u);
  EXPECT_TRUE(f.candidateAt(goal)) << second.message;
  // Same map, same robot pose: the same decision.
  EXPECT_LT((second.goal.pose.xy - goal).norm(), 1e-9) << second.message;
}

TEST(SsmiReplanning, ReplansWithinTheGoalCheckRadiusAndCountsTheGoalReached) {
  Fixture f;
  EXPECT_FALSE(f.planner->shouldReplan(f.state(f.start, 0, 0)));  // no goal yet
  const planner::PlanResult r = f.planner->plan(f.state(f.start, 10, 0), {});
  ASSERT_EQ(r.status, PlannerStatus::kGoalFound) << r.message;
  const Eigen::Vector2d goal = r.goal.pose.xy;
  const Eigen::Vector2d away = (f.start - goal).normalized();
  EXPECT_FALSE(f.planner->shouldReplan(f.state(f.start, 11, 1)));
  EXPECT_FALSE(f.planner->shouldReplan(f.state(goal + 0.6 * away, 12, 1)));
  EXPECT_TRUE(f.planner->shouldReplan(f.state(goal + 0.4 * away, 13, 1)));
  // The loop reports a re-plan on the way as "not reached"; 0.4 m from the goal it was.
  f.planner->goalFinished(f.state(goal + 0.4 * away, 13, 1), false);
  f.planner->plan(f.state(f.start, 14, 1), {});
  EXPECT_EQ(f.planner->lastDecision().blacklisted, 0u);
  EXPECT_TRUE(f.candidateAt(goal));
}

TEST(SsmiReplanning, AFailedGoalIsBlacklistedRetriedAndDroppedAfterMaxFailures) {
  SsmiConfig config;
  config.blacklist_retry_s = 30.0;
  config.max_goal_failures = 3;
  Fixture f(config);
  double t = 10;
  const planner::PlanResult r = f.planner->plan(f.state(f.start, t, 0), {});
  ASSERT_EQ(r.status, PlannerStatus::kGoalFound) << r.message;
  const Eigen::Vector2d goal = r.goal.pose.xy;
  for (int failure = 1; failure <= 3; ++failure) {
    // Given up on from the start (e.g. the path was blocked): a failure.
    t += 1;
    f.planner->goalFinished(f.state(f.start, t, 1), false);
    const double failed_at = t;
    f.planner->plan(f.state(f.start, failed_at + 1, 2), {});
    EXPECT_GE(f.planner->lastDecision().blacklisted, 1u) << "failure " << failure;
    EXPECT_FALSE(f.candidateAt(goal)) << "failure " << failure;
    f.planner->goalFinished(f.state(f.start, failed_at + 1, 2), true);
    t = failed_at + config.blacklist_retry_s + 1;
    const planner::PlanResult retry = f.planner->plan(f.state(f.start, t, 3), {});
    if (failure < 3) {
      EXPECT_TRUE(f.candidateAt(goal)) << "failure " << failure;
      EXPECT_LT((retry.goal.pose.xy - goal).norm(), 1e-9) << retry.message;
    } else {
      EXPECT_FALSE(f.candidateAt(goal)) << "blacklisted for good";
    }
  }
}

TEST(SsmiReplanning, NoCandidateLeftTakesTheFailsafeRandomCell) {
  SsmiConfig config;
  config.blacklist_radius_m = 10.0;  // one failure blacklists every goal of the room
  config.max_goal_failures = 1;
  Fixture f(config);
  ASSERT_EQ(f.planner->plan(f.state(f.start, 10, 0), {}).status, PlannerStatus::kGoalFound);
  f.planner->goalFinished(f.state(f.start, 11, 1), false);
  const planner::PlanResult r = f.planner->plan(f.state(f.start, 12, 1), {});
  ASSERT_EQ(r.status, PlannerStatus::kGoalFound) << r.message;
  EXPECT_TRUE(f.planner->lastDecision().failsafe);
  EXPECT_GE(f.planner->lastDecision().frontiers, 1u);
  // A free cell of the octree's grid, inside the room, reached by a path.
  const OccupancyGrid2D grid = projectOctree(f.planner->octree(), 0.0, config.grid_min_height_m,
                                             config.grid_max_height_m);
  const auto cell = grid.findCell(r.goal.pose.xy);
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(grid.at(cell->x(), cell->y()), kFreeCell);
  EXPECT_GT(r.path.size(), 1u);

  config.failsafe_random_goal = false;
  Fixture g(config);
  ASSERT_EQ(g.planner->plan(g.state(g.start, 10, 0), {}).status, PlannerStatus::kGoalFound);
  g.planner->goalFinished(g.state(g.start, 11, 1), false);
  EXPECT_EQ(g.planner->plan(g.state(g.start, 12, 1), {}).status, PlannerStatus::kUnreachable);
}

TEST(SsmiReplanning, RaysFromEvery50thPixelInRasterOrderOfTheTopHalf) {
  const SsmiCamera camera = camera320();
  const planner::Pose2 pose{{1.0, 2.0}, 0.3};
  const auto rays = informationRays(camera, pose, 0.0, 50, 0.5);
  ASSERT_EQ(rays.size(), 768u);  // 320 x 120 pixels / 50
  const Eigen::Isometry3d T = render::sensorPose({1.0, 2.0, kCameraHeightM}, 0.3, kPitchRad);
  for (std::size_t k : {0ul, 1ul, 7ul, 767ul}) {
    const int u = static_cast<int>(50 * k % 320), v = static_cast<int>(50 * k / 320);
    EXPECT_LT(v, 120);
    const Eigen::Vector3d expected = T * (camera.intrinsics.rayDirection(u, v) * camera.max_range_m);
    EXPECT_LT((rays[k].first - T.translation()).norm(), 1e-9);
    EXPECT_LT((rays[k].second - expected).norm(), 1e-9) << "ray " << k << " pixel " << u << ", " << v;
  }
}

}  // namespace
}  // namespace dsgx::ssmi
