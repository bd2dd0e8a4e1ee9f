#include "dsgx/builder/simulated_agent.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "dsgx/core/error.h"
#include "dsgx/render/camera.h"

namespace dsgx::builder {

double wrapAngle(double a) {
  a = std::fmod(a, 2 * M_PI);
  if (a <= -M_PI) a += 2 * M_PI;
  if (a > M_PI) a -= 2 * M_PI;
  return a;
}

SimulatedAgent::SimulatedAgent(const AgentConfig& config, const AgentPose& start, double floor_z_m)
    : config_(config),
      pose_(start),
      floor_z_m_(floor_z_m),
      pitch_rad_(config.camera_pitch_rad),
      hold_pitch_rad_(config.camera_pitch_rad) {
  config::validateConfig(config_, "agent");
  if (!start.xy.allFinite() || !std::isfinite(start.yaw_rad) || !std::isfinite(floor_z_m))
    throw InputError(fmt::format("agent start pose ({}, {}, yaw {}, floor {}) is not finite",
                                 start.xy.x(), start.xy.y(), start.yaw_rad, floor_z_m));
  pose_.floor_z_m = floor_z_m;
}

void SimulatedAgent::setPath(std::vector<Eigen::Vector2d> path, std::optional<double> goal_yaw,
                             std::optional<double> goal_pitch) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (!path[i].allFinite())
      throw InputError(fmt::format("agent path point {} is not finite", i));
  if ((goal_yaw && !std::isfinite(*goal_yaw)) || (goal_pitch && !std::isfinite(*goal_pitch)))
    throw InputError("agent goal heading or pitch is not finite");
  path_ = std::move(path);
  next_ = 0;
  goal_yaw_ = goal_yaw;
  pending_turn_rad_ = 0.0;
  hold_pitch_rad_ = goal_pitch.value_or(config_.camera_pitch_rad);
}

void SimulatedAgent::turnInPlace(double angle_rad) {
  path_.clear();
  next_ = 0;
  goal_yaw_.reset();
  pending_turn_rad_ = angle_rad;
  hold_pitch_rad_ = config_.camera_pitch_rad;
}

void SimulatedAgent::stop() {
  path_.clear();
  next_ = 0;
  goal_yaw_.reset();
  pending_turn_rad_ = 0.0;
  hold_pitch_rad_ = pitch_rad_;
}

bool SimulatedAgent::idle() const {
  return next_ >= path_.size() && !goal_yaw_ && pending_turn_rad_ == 0.0 &&
         pitch_rad_ == hold_pitch_rad_;
}

void SimulatedAgent::tilt() {
  const double target = next_ < path_.size() ? config_.camera_pitch_rad : hold_pitch_rad_;
  const double max_tilt = config_.max_tilt_rate_rad_s * stepS();
  pitch_rad_ = std::abs(target - pitch_rad_) <= max_tilt
                   ? target
                   : pitch_rad_ + std::copysign(max_tilt, target - pitch_rad_);
}

double SimulatedAgent::turnTowards(double target_yaw, double budget_s) {
  const double err = wrapAngle(target_yaw - pose_.yaw_rad);
  const double max_turn = config_.max_turn_rate_rad_s * budget_s;
  if (std::abs(err) <= max_turn) {
    pose_.yaw_rad = wrapAngle(target_yaw);
    return std::abs(err) / config_.max_turn_rate_rad_s;
  }
  pose_.yaw_rad = wrapAngle(pose_.yaw_rad + std::copysign(max_turn, err));
  return budget_s;
}

void SimulatedAgent::step() {
  ++steps_;
  double budget = stepS();
  // Skip path points the agent already stands on.
  constexpr double kReachedM = 1e-6;
  while (budget > 0 && next_ < path_.size()) {
    const Eigen::Vector2d d = path_[next_] - pose_.xy;
    const double len = d.norm();
    if (len < kReachedM) {
      ++next_;
      continue;
    }
    const double seg_yaw = std::atan2(d.y(), d.x());
    if (std::abs(wrapAngle(seg_yaw - pose_.yaw_rad)) > config_.max_heading_error_rad) {
      budget -= turnTowards(seg_yaw, budget);
      continue;
    }
    // Drive (turning towards the segment at the same time).
    const double move = std::min(len, config_.max_speed_m_s * budget);
    turnTowards(seg_yaw, budget);
    pose_.xy += d * (move / len);
    travelled_m_ += move;
    budget -= move / config_.max_speed_m_s;
    if (move >= len - kReachedM) {
      pose_.xy = path_[next_];
      ++next_;
    }
  }
  if (budget > 0 && next_ >= path_.size() && goal_yaw_) {
    budget -= turnTowards(*goal_yaw_, budget);
    if (std::abs(wrapAngle(*goal_yaw_ - pose_.yaw_rad)) < 1e-9) goal_yaw_.reset();
  }
  if (budget > 0 && idle() == false && pending_turn_rad_ != 0.0) {
    const double max_turn = config_.max_turn_rate_rad_s * budget;
    const double turn = std::clamp(pending_turn_rad_, -max_turn, max_turn);
    pose_.yaw_rad = wrapAngle(pose_.yaw_rad + turn);
    pending_turn_rad_ -= turn;
    if (std::abs(pending_turn_rad_) < 1e-12) pending_turn_rad_ = 0.0;
  }
  tilt();
}

std::vector<Eigen::Vector2d> SimulatedAgent::remainingPath() const {
  std::vector<Eigen::Vector2d> out{pose_.xy};
  for (std::size_t i = next_; i < path_.size(); ++i) out.push_back(path_[i]);
  return out;
}

Eigen::Isometry3d SimulatedAgent::cameraPose() const {
  return render::sensorPose({pose_.xy.x(), pose_.xy.y(), floor_z_m_ + config_.camera_height_m},
                            pose_.yaw_rad, pitch_rad_);
}

}  // namespace dsgx::builder
