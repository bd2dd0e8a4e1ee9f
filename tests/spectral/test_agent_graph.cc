// Agent keyframe graph: keyframe spacing, the eq. 5.1 odometry information by hand, loop
// closures on a revisiting trajectory (against a brute-force application of the rule), config
// validation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "agent_test_util.h"
#include "dsgx/spectral/agent_graph.h"

namespace dsgx::spectral {
namespace {

using test::Driver;
using test::kHalfPi;

TEST(AgentGraph, KeyframesEveryHalfMetreOnAStraightDrive) {
  AgentGraph g;
  test::feed(g, Driver({}).drive(5.0).poses());
  // Poses every 1 cm: a keyframe at 0 and at the first pose ≥ 0.5 m from the previous one.
  // The 1 cm samples hit multiples of 0.5 m exactly: keyframes at 0, 0.5, ..., 5.0.
  ASSERT_EQ(g.numKeyframes(), 11u);
  for (std::size_t i = 1; i < g.numKeyframes(); ++i) {
    const double d = (g.keyframes()[i].pose.xy - g.keyframes()[i - 1].pose.xy).norm();
    EXPECT_NEAR(d, 0.5, 1e-12);
  }
  EXPECT_EQ(g.poseGraph().numEdges(), g.numKeyframes() - 1);
  EXPECT_EQ(g.numLoopClosures(), 0u);
  EXPECT_NEAR(g.travelM(), 5.0, 1e-9);
}

TEST(AgentGraph, KeyframesEveryHalfRadianWhenTurningInPlace) {
  AgentGraph g;
  test::feed(g, Driver({}).turn(2.0 * M_PI).poses());
  // 0.01 rad steps: keyframes at 0 and every ~0.5 rad over 2π → 1 + 12 (6.28 / 0.5 = 12.57).
  ASSERT_EQ(g.numKeyframes(), 13u);
  for (std::size_t i = 1; i < g.numKeyframes(); ++i) {
    const double a =
        std::abs(wrapAngle(g.keyframes()[i].pose.yaw_rad - g.keyframes()[i - 1].pose.yaw_rad));
    EXPECT_GE(a, 0.5 - 1e-12);
    EXPECT_LT(a, 0.5 + 0.011);
  }
  EXPECT_EQ(g.numLoopClosures(), 0u);  // no travel: an in-place turn never closes a loop
}

TEST(AgentGraph, OdometryInformationIsTheInverseOfEq51ByHand) {
  const OdometryNoiseConfig noise;
  const Eigen::Matrix3d s = odometryCovariance(noise, 0.7, 0.3);
  EXPECT_DOUBLE_EQ(s(0, 0), 0.04);
  EXPECT_DOUBLE_EQ(s(0, 1), 0.001);
  EXPECT_DOUBLE_EQ(s(1, 0), 0.001);
  EXPECT_DOUBLE_EQ(s(1, 1), 0.04);
  EXPECT_DOUBLE_EQ(s(2, 2), 0.008);
  EXPECT_DOUBLE_EQ(s(0, 2), 0.0);
  // Inverse by hand: the 2×2 block [a b; b a]⁻¹ = [a −b; −b a] / (a² − b²), heading 1/0.008.
  const double det2 = 0.04 * 0.04 - 0.001 * 0.001;
  const Eigen::Matrix3d info = odometryInformation(noise, 0.7, 0.3);
  EXPECT_NEAR(info(0, 0), 0.04 / det2, 1e-9);
  EXPECT_NEAR(info(0, 1), -0.001 / det2, 1e-9);
  EXPECT_NEAR(info(1, 1), 0.04 / det2, 1e-9);
  EXPECT_NEAR(info(2, 2), 125.0, 1e-9);
  EXPECT_NEAR(info(0, 2), 0.0, 1e-12);
  // γ = ‖Φ‖₀ = det(Φ)^{1/3} = (125 / det2)^{1/3}.
  EXPECT_NEAR(dOptWeight(info), std::cbrt(125.0 / det2), 1e-9);

  // Motion-dependent extension: var_x, var_y += k·d, var_θ += k_θ·|Δθ|.
  OdometryNoiseConfig moving;
  moving.var_per_m_m = 0.01;
  moving.var_yaw_per_rad_rad = 0.02;
  const Eigen::Matrix3d sm = odometryCovariance(moving, 2.0, -0.5);
  EXPECT_DOUBLE_EQ(sm(0, 0), 0.06);
  EXPECT_DOUBLE_EQ(sm(1, 1), 0.06);
  EXPECT_DOUBLE_EQ(sm(2, 2), 0.018);
  EXPECT_DOUBLE_EQ(sm(0, 1), 0.001);

  // The graph's odometry edges carry exactly this information and weight.
  AgentGraph g;
  test::feed(g, Driver({}).drive(1.2).poses());
  ASSERT_GE(g.poseGraph().numEdges(), 1u);
  const Edge& e = g.poseGraph().edges()[0];
  EXPECT_LT((e.information - info).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(g.edgeWeights()[0], std::cbrt(125.0 / det2), 1e-9);
  EXPECT_NEAR(e.relative.t.x(), 0.5, 1e-9);
}

TEST(AgentGraph, DOptWeightIsFrameInvariantInSE2) {
  // det Ad = 1 in SE(2): the world-frame Φ (eq. 4.20) has the local Φ's D-opt weight.
  AgentGraph g;
  test::feed(g, Driver({{3.0, -2.0}, 0.7}).drive(2.0).turn(1.0).drive(1.0).poses());
  const auto world = worldInformations(g.poseGraph());
  for (std::size_t j = 0; j < world.size(); ++j)
    EXPECT_NEAR(dOptWeight(world[j]) / g.edgeWeights()[j], 1.0, 1e-9);
}

// Brute-force oracle of the loop-closure rule over every pair of keyframes.
std::set<std::pair<std::size_t, std::size_t>> bruteForceClosures(const AgentGraph& g) {
  const LoopClosureConfig& lc = g.config().loop_closure;
  std::set<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t k = 0; k < g.numKeyframes(); ++k) {
    std::vector<std::tuple<double, std::size_t>> found;
    const Keyframe& a = g.keyframes()[k];
    for (std::size_t c = 0; c < k; ++c) {
      const Keyframe& b = g.keyframes()[c];
      const double d = (a.pose.xy - b.pose.xy).norm();
      if (d <= lc.radius_m && a.travel_m - b.travel_m >= lc.min_travel_m &&
          std::abs(wrapAngle(a.pose.yaw_rad - b.pose.yaw_rad)) <= lc.max_yaw_diff_rad &&
          viewOverlap(a.pose, b.pose, lc) >= lc.min_overlap)
        found.emplace_back(d, c);
    }
    std::sort(found.begin(), found.end());
    for (int i = 0; i < std::min<int>(lc.max_per_keyframe, static_cast<int>(found.size())); ++i)
      out.insert({std::get<1>(found[i]), k});
  }
  return out;
}

std::set<std::pair<std::size_t, std::size_t>> graphClosures(const AgentGraph& g) {
  std::set<std::pair<std::size_t, std::size_t>> out;
  for (const Edge& e : g.poseGraph().edges())
    if (e.to != e.from + 1) out.insert({e.from, e.to});
  return out;
}

TEST(AgentGraph, LoopClosuresWhenRevisitingTheStart) {
  // A 4 m square, counter-clockwise, back to the start facing east again, then 1.5 m more.
  Driver d({});
  d.drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi).drive(4.0);
  const std::size_t before_last_turn = d.poses().size();
  d.turn(kHalfPi).drive(1.5);
  AgentGraph g;
  std::size_t keyframes_before_last_turn = 0;
  for (std::size_t i = 0; i < d.poses().size(); ++i) {
    g.addPose(d.poses()[i]);
    if (i + 1 == before_last_turn) keyframes_before_last_turn = g.numKeyframes();
  }
  const auto closures = graphClosures(g);
  EXPECT_EQ(closures, bruteForceClosures(g));
  EXPECT_EQ(closures.size(), g.numLoopClosures());
  // Heading south towards the start the views do not overlap (90°): closures appear only once
  // the robot faces east again near the start, and they link to the first keyframes.
  ASSERT_GE(closures.size(), 3u);
  const Eigen::Matrix3d lc_info = loopClosureInformation(g.config().loop_closure);
  for (const auto& [c, k] : closures) {
    EXPECT_GE(k, keyframes_before_last_turn);
    EXPECT_LE(c, 4u);
    for (const Edge& e : g.poseGraph().edges()) {
      if (e.from != c || e.to != k) continue;
      // Relative pose from the ground-truth poses, information ω · diag(1/σ²).
      const Pose expected = g.poseGraph().nodes()[c].pose.inverse() * g.poseGraph().nodes()[k].pose;
      EXPECT_LT((e.relative.t - expected.t).norm(), 1e-12);
      const double omega =
          viewOverlap(g.keyframes()[k].pose, g.keyframes()[c].pose, g.config().loop_closure);
      EXPECT_GE(omega, g.config().loop_closure.min_overlap);
      EXPECT_LE(omega, 1.0);
      EXPECT_LT((e.information - omega * lc_info).cwiseAbs().maxCoeff(), 1e-9 * 2500.0);
    }
  }
  EXPECT_NEAR(lc_info(0, 0), 400.0, 1e-9);
  EXPECT_NEAR(lc_info(2, 2), 2500.0, 1e-9);
}

TEST(AgentGraph, NoLoopClosureOnAStraightPassOrWithoutOverlap) {
  // Out and straight back: within 2 m and travelled ≥ 5 m, but facing the other way.
  AgentGraph g;
  test::feed(g, Driver({}).drive(4.0).turn(M_PI).drive(4.0).poses());
  EXPECT_EQ(g.numLoopClosures(), 0u);
  // With a 180° heading limit the same drive closes loops, exactly as the brute force says.
  AgentGraphConfig wide;
  wide.loop_closure.max_yaw_diff_rad = M_PI;
  wide.loop_closure.max_per_keyframe = 2;
  AgentGraph h(wide);
  test::feed(h, Driver({}).drive(4.0).turn(M_PI).drive(4.0).poses());
  EXPECT_GT(h.numLoopClosures(), 0u);
  EXPECT_EQ(graphClosures(h), bruteForceClosures(h));
}

// Monte Carlo reference of the sector overlap (uniform points in a's sector).
double monteCarloOverlap(const Pose2& a, const Pose2& b, double range, double fov) {
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  int inside = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double r = range * std::sqrt(uniform());
    const double t = a.yaw_rad + (uniform() - 0.5) * fov;
    const Eigen::Vector2d q = a.xy + r * Eigen::Vector2d(std::cos(t), std::sin(t)) - b.xy;
    if (q.norm() <= range && std::abs(wrapAngle(std::atan2(q.y(), q.x()) - b.yaw_rad)) <= 0.5 * fov)
      ++inside;
  }
  return static_cast<double>(inside) / n;
}

TEST(AgentGraph, ViewOverlapOfSectors) {
  const double fov = M_PI / 3.0, range = 3.0;
  // Same apex: the shared angle over the sector's angle, exactly (to the grid's 1/32).
  for (const double delta : {0.0, 0.2, 0.5, 0.9, 1.2})
    EXPECT_NEAR(viewOverlap({{1, 2}, 0.3}, {{1, 2}, 0.3 + delta}, range, fov),
                std::max(0.0, (fov - delta) / fov), 1.0 / 32.0)
        << delta;
  // Facing each other from 2 m, back to back, and far apart.
  EXPECT_GT(viewOverlap({{0, 0}, 0.0}, {{2, 0}, M_PI}, range, fov), 0.05);
  EXPECT_EQ(viewOverlap({{0, 0}, 0.0}, {{0, 0}, M_PI}, range, fov), 0.0);
  EXPECT_EQ(viewOverlap({{0, 0}, 0.0}, {{10, 0}, 0.0}, range, fov), 0.0);
  // Displaced and rotated views against a Monte Carlo integral.
  const std::vector<std::pair<Pose2, Pose2>> cases = {
      {{{0, 0}, 0.0}, {{1.0, 0.5}, 0.4}},
      {{{0, 0}, 0.0}, {{-1.5, 0.0}, 0.0}},
      {{{0.5, -0.5}, 1.0}, {{0.0, 0.5}, 0.2}},
      {{{0, 0}, 0.0}, {{2, 0}, M_PI}}};
  for (const auto& [a, b] : cases)
    EXPECT_NEAR(viewOverlap(a, b, range, fov), monteCarloOverlap(a, b, range, fov), 0.03);
}

TEST(AgentGraph, ConfigErrorsNameTheKey) {
  AgentGraphConfig c;
  c.keyframe_distance_m = 0.0;
  try {
    AgentGraph g(c);
    FAIL() << "no error";
  } catch (const PoseGraphError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe_distance_m"), std::string::npos) << e.what();
  }
  AgentGraphConfig r;
  r.loop_closure.radius_m = -1.0;
  try {
    AgentGraph g(r);
    FAIL() << "no error";
  } catch (const PoseGraphError& e) {
    EXPECT_NE(std::string(e.what()).find("loop_closure.radius_m"), std::string::npos) << e.what();
  }
  AgentGraphConfig s;
  s.odometry.cov_xy_m2 = 0.05;  // |cov| > sqrt(var_x var_y): not positive definite
  EXPECT_THROW(AgentGraph{s}, PoseGraphError);
  AgentGraph g;
  EXPECT_THROW(g.addPose({{NAN, 0.0}, 0.0}), PoseGraphError);
  EXPECT_THROW(g.lastKeyframe(), PoseGraphError);
}

}  // namespace
}  // namespace dsgx::spectral
