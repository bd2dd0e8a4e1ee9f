// Trajectory utility: a path that closes a loop scores above a path of the same length into
// the unknown; the relative and log forms agree; novelty raises the utility.
#include <cmath>

#include <gtest/gtest.h>

#include "agent_test_util.h"
#include "dsgx/spectral/trajectory_utility.h"

namespace dsgx::spectral {
namespace {

using test::Driver;
using test::kHalfPi;

// The robot drove three sides of a 4 m square and stands at (0, 4) facing south.
AgentGraph threeSides() {
  Driver d({});
  d.drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi);
  AgentGraph g;
  test::feed(g, d.poses());
  return g;
}

// South 4 m to the start, turn left, 1.5 m east: closes the loop.
std::vector<Pose2> closingPath() {
  return {Pose2{{0, 4}, -kHalfPi}, Pose2{{0, 0}, -kHalfPi}, Pose2{{0, 0}, 0.0},
          Pose2{{1.5, 0}, 0.0}};
}
// The mirror image away from the known area: north 4 m, turn right, 1.5 m east.
std::vector<Pose2> unknownPath() {
  return {Pose2{{0, 4}, -kHalfPi}, Pose2{{0, 4}, kHalfPi}, Pose2{{0, 8}, kHalfPi},
          Pose2{{0, 8}, 0.0}, Pose2{{1.5, 8}, 0.0}};
}

TEST(TrajectoryUtility, ClosingALoopBeatsThePathIntoTheUnknown) {
  const AgentGraph g = threeSides();
  DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
  const Branch closing = hallucinate(g, closingPath());
  // Same distance and turns; the unknown path first turns around (π in place).
  const Branch unknown = hallucinate(g, unknownPath());
  const TrajectoryUtility uc = trajectoryUtility(ev, closing);
  const TrajectoryUtility uu = trajectoryUtility(ev, unknown);
  EXPECT_GT(uc.loop_closures, 0u);
  EXPECT_EQ(uu.loop_closures, 0u);
  EXPECT_GE(uu.new_nodes, uc.new_nodes);  // it has the extra half-turn
  EXPECT_GT(uc.relative_change, uu.relative_change);
  EXPECT_GT(uc.relative_change, 0.0);  // closures (γ ≈ 737) outweigh the new nodes
  for (const TrajectoryUtility& u : {uc, uu}) {
    EXPECT_NEAR(u.relative_change, u.d_after / u.d_before - 1.0, 1e-12);
    EXPECT_NEAR(u.relative_change, std::expm1(u.log_ratio), 1e-15);
    EXPECT_NEAR(u.d_before, ev.dOpt(), 1e-12 * u.d_before);
  }
}

TEST(TrajectoryUtility, SameLengthPathsWithAndWithoutAClosure) {
  // From (0, 4) facing south. Closing: 4 m south to the start, left turn, 1.5 m east (14
  // nodes). Away: a right quarter turn, 4 m west, left turn, 1.5 m south — the same drives and
  // turns plus the first quarter turn (3 more nodes), all outside the known square.
  const AgentGraph g = threeSides();
  DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
  const std::vector<Pose2> away_path = {Pose2{{0, 4}, -kHalfPi}, Pose2{{0, 4}, -M_PI},
                                        Pose2{{-4, 4}, M_PI}, Pose2{{-4, 4}, -kHalfPi},
                                        Pose2{{-4, 2.5}, -kHalfPi}};
  const Branch closing = hallucinate(g, closingPath());
  const Branch away = hallucinate(g, away_path);
  EXPECT_EQ(closing.numNodes(), 14u);
  EXPECT_EQ(away.numNodes(), 17u);
  EXPECT_EQ(away.numLoopClosures(), 0u);
  EXPECT_GT(trajectoryUtility(ev, closing).relative_change,
            trajectoryUtility(ev, away).relative_change);
}

TEST(TrajectoryUtility, NoveltyRaisesTheUtilityAndTheConvenienceFormAgrees) {
  const AgentGraph g = threeSides();
  DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
  const auto novel = [](const Pose2&) { return 1.0; };
  const TrajectoryUtility plain = trajectoryUtility(ev, hallucinate(g, unknownPath()));
  const TrajectoryUtility fresh = trajectoryUtility(ev, hallucinate(g, unknownPath(), {}, novel));
  EXPECT_GT(fresh.relative_change, plain.relative_change);
  const TrajectoryUtility once = trajectoryUtility(g, unknownPath(), {}, novel);
  EXPECT_NEAR(once.relative_change, fresh.relative_change, 1e-12);
  EXPECT_EQ(once.new_nodes, fresh.new_nodes);
}

}  // namespace
}  // namespace dsgx::spectral
