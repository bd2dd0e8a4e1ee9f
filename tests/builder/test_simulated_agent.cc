#include <cmath>

#include <gtest/gtest.h>

#include "dsgx/builder/simulated_agent.h"
#include "dsgx/core/error.h"

namespace dsgx::builder {
namespace {

TEST(SimulatedAgent, DrivesAStraightPathAtTopSpeed) {
  AgentConfig cfg;  // 1 m/s, 5 Hz
  SimulatedAgent agent(cfg, {{0, 0}, 0.0}, 0.0);
  agent.setPath({{0, 0}, {2, 0}}, std::nullopt);
  int steps = 0;
  while (!agent.idle()) {
    agent.step();
    ++steps;
    ASSERT_LT(steps, 100);
  }
  EXPECT_EQ(steps, 10);  // 2 m at 1 m/s in 0.2 s steps
  EXPECT_NEAR(agent.pose().xy.x(), 2.0, 1e-12);
  EXPECT_NEAR(agent.timeS(), 2.0, 1e-12);
  EXPECT_NEAR(agent.distanceTravelledM(), 2.0, 1e-12);
}

TEST(SimulatedAgent, TurnsBeforeDrivingAndRespectsTheTurnRate) {
  AgentConfig cfg;  // 1.5 rad/s, drives when the heading error is <= 0.5 rad
  SimulatedAgent agent(cfg, {{0, 0}, 0.0}, 0.0);
  agent.setPath({{0, 0}, {0, 1}}, std::nullopt);  // straight left: 90 degrees to turn
  double last_yaw = 0.0;
  while (!agent.idle()) {
    agent.step();
    EXPECT_LE(std::abs(wrapAngle(agent.pose().yaw_rad - last_yaw)),
              cfg.max_turn_rate_rad_s * agent.stepS() + 1e-12);
    last_yaw = agent.pose().yaw_rad;
    // Never leaves the path's segment.
    EXPECT_NEAR(agent.pose().xy.x(), 0.0, 1e-12);
  }
  EXPECT_NEAR(agent.pose().xy.y(), 1.0, 1e-12);
  EXPECT_NEAR(agent.pose().yaw_rad, M_PI / 2, 1e-9);
  // The turn of (pi/2 - 0.5) rad at 1.5 rad/s delays arrival beyond 1 s.
  EXPECT_GT(agent.timeS(), 1.0 + (M_PI / 2 - 0.5) / 1.5 - 0.2);
}

TEST(SimulatedAgent, TurnsToTheGoalHeadingAndInPlace) {
  SimulatedAgent agent(AgentConfig{}, {{1, 1}, 0.0}, 0.5);
  agent.setPath({{1, 1}}, M_PI);
  while (!agent.idle()) agent.step();
  EXPECT_NEAR(std::abs(agent.pose().yaw_rad), M_PI, 1e-9);
  EXPECT_NEAR(agent.timeS(), 2.2, 1e-9);  // pi / 1.5 = 2.09 s -> 11 steps of 0.2 s
  const double t0 = agent.timeS();
  agent.turnInPlace(2 * M_PI);
  while (!agent.idle()) agent.step();
  EXPECT_NEAR(agent.timeS() - t0, 4.2, 1e-9);  // 2 pi / 1.5 = 4.19 s -> 21 steps
  EXPECT_NEAR(std::abs(agent.pose().yaw_rad), M_PI, 1e-9);
  EXPECT_EQ(agent.pose().xy, Eigen::Vector2d(1, 1));
  // The camera rides at floor + height.
  EXPECT_NEAR(agent.cameraPose().translation().z(), 0.5 + AgentConfig{}.camera_height_m, 1e-12);
}

// The camera's pitch about its own optical frame: positive looks down (the optical z axis
// points below the horizon).
double opticalPitch(const Eigen::Isometry3d& T_world_sensor) {
  const Eigen::Vector3d z = T_world_sensor.linear().col(2);
  return -std::atan2(z.z(), z.head<2>().norm());
}

TEST(SimulatedAgent, HoldsTheDrivingPitchThenTiltsToTheGoalPitchAtTheTiltRate) {
  AgentConfig cfg;  // camera 0.2 rad down, 1 rad/s tilt
  SimulatedAgent agent(cfg, {{0, 0}, 0.0}, 0.0);
  agent.setPath({{0, 0}, {1, 0}}, 0.0, -0.4);  // look 0.4 rad up at the end
  double last = agent.pitchRad();
  int steps = 0;
  bool tilted_while_driving = false;
  while (!agent.idle()) {
    agent.step();
    ++steps;
    ASSERT_LT(steps, 100);
    EXPECT_LE(std::abs(agent.pitchRad() - last), cfg.max_tilt_rate_rad_s * agent.stepS() + 1e-12);
    if (agent.pose().xy.x() < 1.0 - 1e-9 && agent.pitchRad() != cfg.camera_pitch_rad)
      tilted_while_driving = true;
    last = agent.pitchRad();
    EXPECT_NEAR(opticalPitch(agent.cameraPose()), agent.pitchRad(), 1e-9);
  }
  EXPECT_FALSE(tilted_while_driving);
  EXPECT_NEAR(agent.pitchRad(), -0.4, 1e-12);
  // 1 m at 1 m/s = 5 steps, the last of which starts the tilt: 0.6 rad at 0.2 rad per step.
  EXPECT_EQ(steps, 7);
  // The next path tilts back to the driving pitch; a turn in place too.
  agent.setPath({{1, 0}, {2, 0}}, std::nullopt);
  agent.step();
  EXPECT_NEAR(agent.pitchRad(), -0.2, 1e-12);
  while (!agent.idle()) agent.step();
  EXPECT_NEAR(agent.pitchRad(), cfg.camera_pitch_rad, 1e-12);
  agent.setPath({{2, 0}}, std::nullopt, 0.5);
  while (!agent.idle()) agent.step();
  EXPECT_NEAR(agent.pitchRad(), 0.5, 1e-12);
  agent.turnInPlace(1.0);
  while (!agent.idle()) agent.step();
  EXPECT_NEAR(agent.pitchRad(), cfg.camera_pitch_rad, 1e-12);
  // Without a goal pitch the camera never leaves the configured pitch.
  SimulatedAgent fixed(cfg, {{0, 0}, 0.0}, 0.0);
  fixed.setPath({{0, 0}, {0, 2}}, M_PI);
  while (!fixed.idle()) {
    fixed.step();
    EXPECT_EQ(fixed.pitchRad(), cfg.camera_pitch_rad);
  }
}

TEST(SimulatedAgent, RejectsBadConfigAndInput) {
  AgentConfig cfg;
  cfg.max_speed_m_s = 0.0;
  try {
    SimulatedAgent agent(cfg, {}, 0.0);
    FAIL() << "accepted a zero speed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agent.max_speed_m_s"), std::string::npos) << e.what();
  }
  SimulatedAgent agent(AgentConfig{}, {}, 0.0);
  EXPECT_THROW(agent.setPath({{0, 0}, {NAN, 1}}, std::nullopt), InputError);
  EXPECT_THROW(agent.setPath({{0, 0}}, 0.0, NAN), InputError);
  EXPECT_THROW(SimulatedAgent(AgentConfig{}, {{INFINITY, 0}, 0}, 0.0), InputError);
}

}  // namespace
}  // namespace dsgx::builder
