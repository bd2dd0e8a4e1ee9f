// Hallucination along candidate paths: node counts and exact spacing, odometry and loop-closure
// edges and their weights (eq. 5.13–5.14 with (1 + σ) and P(lc)), and agreement with the graph
// the robot builds when it actually drives the path.
#include <cmath>

#include <gtest/gtest.h>

#include "agent_test_util.h"
#include "dsgx/spectral/hallucination.h"

namespace dsgx::spectral {
namespace {

using test::Driver;
using test::kHalfPi;

AgentGraph singleKeyframe(const Pose2& pose, const AgentGraphConfig& config = {}) {
  AgentGraph g(config);
  g.addPose(pose);
  return g;
}

double baseOdometryWeight(const AgentGraphConfig& c = {}) {
  return dOptWeight(odometryInformation(c.odometry, 0.5, 0.0));
}

TEST(Hallucination, StraightPathGetsANodeEveryHalfMetrePlusTheGoal) {
  const AgentGraph g = singleKeyframe({});
  const Branch b = hallucinate(g, posesAlongPolyline({{0, 0}, {3, 0}}, 0.0));
  ASSERT_EQ(b.numNodes(), 6u);  // 0.5, 1.0, ..., 3.0 (the goal)
  for (std::size_t i = 0; i < b.numNodes(); ++i)
    EXPECT_NEAR(b.keyframes[i].xy.x(), 0.5 * (i + 1), 1e-12);
  ASSERT_EQ(b.edges.size(), 6u);
  EXPECT_EQ(b.numLoopClosures(), 0u);
  for (std::size_t i = 0; i < b.edges.size(); ++i) {
    EXPECT_EQ(b.edges[i].from, i);
    EXPECT_EQ(b.edges[i].to, i + 1);
    EXPECT_NEAR(b.edges[i].weight, baseOdometryWeight(), 1e-9);
  }
  EXPECT_EQ(b.base_nodes, 1u);

  const Branch longer = hallucinate(g, posesAlongPolyline({{0, 0}, {3.2, 0}}, 0.0));
  ASSERT_EQ(longer.numNodes(), 7u);  // ... 3.0, then the goal at 3.2
  EXPECT_NEAR(longer.keyframes.back().xy.x(), 3.2, 1e-12);
  EXPECT_EQ(hallucinate(g, posesAlongPolyline({{0, 0}, {6.0, 0}}, 0.0)).numNodes(), 12u);
}

TEST(Hallucination, KeyframesAreExactlySpacedAcrossSegmentBoundaries) {
  const double yaw = M_PI / 4.0;
  const AgentGraph g = singleKeyframe({{0, 0}, yaw});
  const auto path = posesAlongPolyline({{0, 0}, {0.3, 0.3}, {1, 1}, {2.2, 2.2}}, yaw);
  const Branch b = hallucinate(g, path);
  ASSERT_EQ(b.numNodes(), 7u);  // 3.11 m: 6 crossings + the goal
  Eigen::Vector2d prev(0, 0);
  for (std::size_t i = 0; i + 1 < b.numNodes(); ++i) {
    EXPECT_NEAR((b.keyframes[i].xy - prev).norm(), 0.5, 1e-12);
    prev = b.keyframes[i].xy;
  }
  EXPECT_NEAR((b.keyframes.back().xy - Eigen::Vector2d(2.2, 2.2)).norm(), 0.0, 1e-12);
}

TEST(Hallucination, TurnInPlaceGetsANodeEveryHalfRadian) {
  const AgentGraph g = singleKeyframe({});
  const Branch b = hallucinate(g, {Pose2{{0, 0}, 0.0}, Pose2{{0, 0}, kHalfPi}});
  ASSERT_EQ(b.numNodes(), 4u);  // 0.5, 1.0, 1.5, π/2
  EXPECT_NEAR(b.keyframes[0].yaw_rad, 0.5, 1e-12);
  EXPECT_NEAR(b.keyframes[2].yaw_rad, 1.5, 1e-12);
  EXPECT_NEAR(b.keyframes[3].yaw_rad, kHalfPi, 1e-12);
}

TEST(Hallucination, PolylineHeadingsFollowTheSegments) {
  const auto p = posesAlongPolyline({{0, 0}, {1, 0}, {1, 1}}, M_PI);
  ASSERT_EQ(p.size(), 5u);  // turn at the start, drive, turn at the corner, drive
  EXPECT_NEAR(p[0].yaw_rad, M_PI, 1e-12);
  EXPECT_NEAR(p[1].yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(p[2].xy.x(), 1.0, 1e-12);
  EXPECT_NEAR(p[3].yaw_rad, kHalfPi, 1e-12);
  EXPECT_NEAR(p[4].xy.y(), 1.0, 1e-12);
}

// The square of test_agent_graph without its last leg: the robot stands at (0, 4) facing south.
Driver squareWithoutLastLeg() {
  Driver d({});
  d.drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi);
  return d;
}

std::vector<Pose2> closingPath() {
  return {Pose2{{0, 4}, -kHalfPi}, Pose2{{0, 0}, -kHalfPi}, Pose2{{0, 0}, 0.0},
          Pose2{{1.5, 0}, 0.0}};
}

TEST(Hallucination, PredictsTheLoopClosuresThatDrivingThePathMakes) {
  AgentGraph g;
  test::feed(g, squareWithoutLastLeg().poses());
  ASSERT_EQ(g.numLoopClosures(), 0u);
  const Branch b = hallucinate(g, closingPath());
  EXPECT_GE(b.numLoopClosures(), 3u);
  const LoopClosureConfig& lc = g.config().loop_closure;
  for (const BranchEdge& e : b.edges) {
    EXPECT_GE(e.to, b.base_nodes);
    if (!e.loop_closure) {
      EXPECT_EQ(e.to, e.from + 1);
      continue;
    }
    ASSERT_LT(e.from, b.base_nodes);
    const Pose2& p = b.keyframes[e.to - b.base_nodes];
    const Pose2& c = g.keyframes()[e.from].pose;
    EXPECT_LE((p.xy - c.xy).norm(), lc.radius_m);
    EXPECT_LE(std::abs(wrapAngle(p.yaw_rad - c.yaw_rad)), lc.max_yaw_diff_rad);
    // No marginal information given: the measurement's weight, ω‖Φ̂‖₀.
    const double omega = viewOverlap(p, c, lc);
    EXPECT_GE(omega, lc.min_overlap);
    EXPECT_NEAR(e.weight, omega * dOptWeight(loopClosureInformation(lc)), 1e-9 * e.weight);
  }
  // Drive it for real (1 cm / 0.01 rad samples): the same number of nodes and closures.
  AgentGraph driven;
  Driver d = squareWithoutLastLeg();
  d.drive(4.0).turn(kHalfPi).drive(1.5);
  test::feed(driven, d.poses());
  EXPECT_EQ(driven.numKeyframes(), g.numKeyframes() + b.numNodes());
  EXPECT_EQ(driven.numLoopClosures(), b.numLoopClosures());

  const PoseGraph full = b.materialize(g);
  EXPECT_EQ(full.numNodes(), g.numKeyframes() + b.numNodes());
  EXPECT_EQ(full.numEdges(), g.poseGraph().numEdges() + b.edges.size());
}

TEST(Hallucination, NoveltyAndProbabilityScaleTheWeights) {
  AgentGraph g;
  test::feed(g, squareWithoutLastLeg().poses());
  const double odo = baseOdometryWeight(), loop = dOptWeight(loopClosureInformation({}));
  HallucinationConfig half;
  half.loop_closure_probability = 0.5;
  const Branch b = hallucinate(g, closingPath(), half, [](const Pose2&) { return 0.5; });
  ASSERT_GT(b.numLoopClosures(), 0u);
  const auto overlap = [&g](const Branch& br, const BranchEdge& e) {
    return viewOverlap(br.keyframes[e.to - br.base_nodes], g.keyframes()[e.from].pose,
                       g.config().loop_closure);
  };
  for (const BranchEdge& e : b.edges) {
    const double expected = e.loop_closure ? 1.5 * 0.5 * overlap(b, e) * loop : 1.5 * odo;
    EXPECT_NEAR(e.weight, expected, 1e-9 * expected);
    EXPECT_NEAR(dOptWeight(e.information), e.weight, 1e-9 * expected);
  }
  // A callback probability wins over the config; σ is clamped to [0, max_novelty].
  const Branch c = hallucinate(g, closingPath(), {}, [](const Pose2&) { return 7.0; },
                               [](const Pose2&, const Pose2&) { return 0.25; });
  for (const BranchEdge& e : c.edges) {
    const double expected = e.loop_closure ? 2.0 * 0.25 * overlap(c, e) * loop : 2.0 * odo;
    EXPECT_NEAR(e.weight, expected, 1e-9 * expected);
  }
  HallucinationConfig never;
  never.loop_closure_probability = 0.0;
  const Branch n = hallucinate(g, closingPath(), never);
  EXPECT_EQ(n.numLoopClosures(), 0u);
  EXPECT_EQ(n.numNodes(), b.numNodes());
}

TEST(Hallucination, Equation5_3WeighsClosuresByInformationDifferenceAndLoopShare) {
  AgentGraph g;
  test::feed(g, squareWithoutLastLeg().poses());
  // A hand-made marginal: J_i = 10 + i, so ΔΦ between the last keyframe and c is (n−1) − c.
  const std::size_t n = g.numKeyframes();
  const MarginalInformationFunction marginal = [](std::size_t i) { return 10.0 + i; };
  const Branch b = hallucinate(g, closingPath(), {}, [](const Pose2&) { return 0.25; }, {},
                               marginal);
  ASSERT_GE(b.numLoopClosures(), 3u);
  const double total = static_cast<double>(n + b.numNodes());
  for (const BranchEdge& e : b.edges) {
    if (!e.loop_closure) continue;
    ASSERT_LT(e.from, n);
    const double delta_phi = static_cast<double>(n - 1 - e.from);
    const double psi = static_cast<double>(e.to - e.from + 1) / total;
    const double expected = 1.25 * psi * delta_phi;
    EXPECT_NEAR(e.weight, expected, 1e-12 * expected);
    EXPECT_NEAR(dOptWeight(e.information), expected, 1e-9 * expected);
    EXPECT_GT(psi, 0.0);
    EXPECT_LE(psi, 1.0);
  }
  // Equal marginal information (re-observing what is known as well as here): no closure.
  const Branch flat = hallucinate(g, closingPath(), {}, {}, {}, [](std::size_t) { return 3.0; });
  EXPECT_EQ(flat.numLoopClosures(), 0u);
  EXPECT_EQ(flat.numNodes(), b.numNodes());
  // Switched off: the measurement weight again.
  HallucinationConfig off;
  off.information_difference = false;
  const Branch m = hallucinate(g, closingPath(), off, {}, {}, marginal);
  EXPECT_EQ(m.numLoopClosures(), b.numLoopClosures());
  for (const BranchEdge& e : m.edges) {
    if (!e.loop_closure) continue;
    EXPECT_NEAR(e.weight,
                viewOverlap(m.keyframes[e.to - n], g.keyframes()[e.from].pose,
                            g.config().loop_closure) *
                    dOptWeight(loopClosureInformation(g.config().loop_closure)),
                1e-9 * e.weight);
  }
}

TEST(Hallucination, EdgeCases) {
  AgentGraph empty;
  EXPECT_THROW(hallucinate(empty, closingPath()), PoseGraphError);
  const AgentGraph g = singleKeyframe({});
  EXPECT_EQ(hallucinate(g, {}).numNodes(), 0u);
  EXPECT_EQ(hallucinate(g, {Pose2{}}).numNodes(), 0u);  // the goal is the last keyframe
  HallucinationConfig bad;
  bad.loop_closure_probability = 1.5;
  try {
    hallucinate(g, closingPath(), bad);
    FAIL() << "no error";
  } catch (const PoseGraphError& e) {
    EXPECT_NE(std::string(e.what()).find("hallucination.loop_closure_probability"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dsgx::spectral
