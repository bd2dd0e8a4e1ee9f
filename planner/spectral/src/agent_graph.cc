#include "dsgx/spectral/agent_graph.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include <Eigen/Cholesky>

namespace dsgx::spectral {

double wrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

void OdometryNoiseConfig::validate() const {
  validateFields(*this, "odometry");
  if (cov_xy_m2 * cov_xy_m2 >= var_x_m2 * var_y_m2)
    throw PoseGraphError("config key 'odometry.cov_xy_m2': covariance is not positive definite");
}

Eigen::Matrix3d odometryCovariance(const OdometryNoiseConfig& noise, double distance_m,
                                   double turn_rad) {
  Eigen::Matrix3d s;
  s << noise.var_x_m2, noise.cov_xy_m2, 0.0,  //
      noise.cov_xy_m2, noise.var_y_m2, 0.0,   //
      0.0, 0.0, noise.var_yaw_rad2;
  s(0, 0) += noise.var_per_m_m * std::abs(distance_m);
  s(1, 1) += noise.var_per_m_m * std::abs(distance_m);
  s(2, 2) += noise.var_yaw_per_rad_rad * std::abs(turn_rad);
  return s;
}

Eigen::Matrix3d odometryInformation(const OdometryNoiseConfig& noise, double distance_m,
                                    double turn_rad) {
  const Eigen::Matrix3d info = odometryCovariance(noise, distance_m, turn_rad).inverse();
  return 0.5 * (info + info.transpose());
}

void LoopClosureConfig::validate() const { validateFields(*this, "loop_closure"); }

Eigen::Matrix3d loopClosureInformation(const LoopClosureConfig& config) {
  return Eigen::Vector3d(1.0 / (config.sigma_xy_m * config.sigma_xy_m),
                         1.0 / (config.sigma_xy_m * config.sigma_xy_m),
                         1.0 / (config.sigma_yaw_rad * config.sigma_yaw_rad))
      .asDiagonal();
}

double viewOverlap(const Pose2& a, const Pose2& b, double range_m, double fov_rad) {
  constexpr int kAngles = 32;
  constexpr int kRings = 16;
  const double half_b = 0.5 * fov_rad;
  double inside = 0.0, total = 0.0;
  for (int i = 0; i < kRings; ++i) {
    const double r = (i + 0.5) / kRings * range_m;  // ring midpoints; cell area ∝ r
    for (int j = 0; j < kAngles; ++j) {
      const double t = a.yaw_rad + ((j + 0.5) / kAngles - 0.5) * fov_rad;
      const Eigen::Vector2d p = a.xy + r * Eigen::Vector2d(std::cos(t), std::sin(t));
      const Eigen::Vector2d q = p - b.xy;
      total += r;
      if (q.norm() > range_m) continue;
      if (q.norm() > 1e-12 &&
          std::abs(wrapAngle(std::atan2(q.y(), q.x()) - b.yaw_rad)) > half_b)
        continue;
      inside += r;
    }
  }
  return inside / total;
}

double viewOverlap(const Pose2& a, const Pose2& b, const LoopClosureConfig& config) {
  return viewOverlap(a, b, config.view_range_m, config.view_fov_rad);
}

void AgentGraphConfig::validate() const {
  validateFields(*this, "");
  odometry.validate();
}

double dOptWeight(const Eigen::MatrixXd& information) {
  const Eigen::LLT<Eigen::MatrixXd> llt(information);
  if (llt.info() != Eigen::Success) throw PoseGraphError("edge information is not positive definite");
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return std::exp(log_det / static_cast<double>(information.rows()));
}

AgentGraph::AgentGraph(const AgentGraphConfig& config) : config_(config) { config_.validate(); }

const Keyframe& AgentGraph::lastKeyframe() const {
  if (keyframes_.empty()) throw PoseGraphError("the agent graph has no keyframes");
  return keyframes_.back();
}

std::optional<std::size_t> AgentGraph::addPose(const Pose2& pose) {
  track(pose);
  if (!keyframes_.empty()) {
    const Pose2& k = keyframes_.back().pose;
    if ((pose.xy - k.xy).norm() < config_.keyframe_distance_m &&
        std::abs(wrapAngle(pose.yaw_rad - k.yaw_rad)) < config_.keyframe_angle_rad)
      return std::nullopt;
  }
  return makeKeyframe(pose);
}

std::size_t AgentGraph::addKeyframe(const Pose2& pose) {
  track(pose);
  if (!keyframes_.empty() && (pose.xy - keyframes_.back().pose.xy).norm() == 0.0 &&
      wrapAngle(pose.yaw_rad - keyframes_.back().pose.yaw_rad) == 0.0)
    return keyframes_.size() - 1;  // the same pose again: nothing new to add
  return makeKeyframe(pose);
}

void AgentGraph::track(const Pose2& pose) {
  if (!pose.xy.allFinite() || !std::isfinite(pose.yaw_rad))
    throw PoseGraphError("agent pose is not finite");
  if (last_pose_) travel_m_ += (pose.xy - last_pose_->xy).norm();
  last_pose_ = pose;
}

std::size_t AgentGraph::makeKeyframe(const Pose2& pose) {
  const std::size_t index = keyframes_.size();
  const std::vector<std::size_t> loops = loopClosureCandidates(pose, travel_m_);
  keyframes_.push_back({pose, travel_m_});
  graph_.addNode(static_cast<long>(index), Pose::fromSE2(pose.xy.x(), pose.xy.y(), pose.yaw_rad));
  grid_[cellKey(pose.xy, 0, 0)].push_back(index);
  if (index > 0) {
    const Pose2& prev = keyframes_[index - 1].pose;
    connect(index - 1, index,
            odometryInformation(config_.odometry, (pose.xy - prev.xy).norm(),
                                wrapAngle(pose.yaw_rad - prev.yaw_rad)));
  }
  const Eigen::Matrix3d lc_info = loopClosureInformation(config_.loop_closure);
  for (std::size_t c : loops) {
    connect(c, index, viewOverlap(pose, keyframes_[c].pose, config_.loop_closure) * lc_info);
    ++num_loop_closures_;
  }
  return index;
}

void AgentGraph::connect(std::size_t from, std::size_t to, const Eigen::Matrix3d& information) {
  Edge e;
  e.from = from;
  e.to = to;
  e.relative = graph_.nodes()[from].pose.inverse() * graph_.nodes()[to].pose;
  e.information = information;
  graph_.addEdge(e);
  weights_.push_back(dOptWeight(information));
}

long AgentGraph::cellKey(const Eigen::Vector2d& xy, int dx, int dy) const {
  const double cell = config_.loop_closure.radius_m;
  const long cx = static_cast<long>(std::floor(xy.x() / cell)) + dx;
  const long cy = static_cast<long>(std::floor(xy.y() / cell)) + dy;
  return cx * 1000003L + cy;
}

std::vector<std::size_t> AgentGraph::loopClosureCandidates(const Pose2& pose,
                                                           double travel_m) const {
  const LoopClosureConfig& lc = config_.loop_closure;
  std::vector<std::tuple<double, std::size_t>> found;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const auto it = grid_.find(cellKey(pose.xy, dx, dy));
      if (it == grid_.end()) continue;
      for (std::size_t c : it->second) {
        const Keyframe& k = keyframes_[c];
        if (!closesLoop(pose, travel_m, k.pose, k.travel_m)) continue;
        found.emplace_back((k.pose.xy - pose.xy).norm(), c);
      }
    }
  std::sort(found.begin(), found.end());
  std::vector<std::size_t> out;
  for (const auto& [dist, c] : found) {
    if (static_cast<int>(out.size()) >= lc.max_per_keyframe) break;
    out.push_back(c);
  }
  return out;
}

bool AgentGraph::closesLoop(const Pose2& a, double travel_a_m, const Pose2& b,
                            double travel_b_m) const {
  const LoopClosureConfig& lc = config_.loop_closure;
  return (a.xy - b.xy).norm() <= lc.radius_m && std::abs(travel_a_m - travel_b_m) >= lc.min_travel_m &&
         std::abs(wrapAngle(a.yaw_rad - b.yaw_rad)) <= lc.max_yaw_diff_rad &&
         viewOverlap(a, b, lc) >= lc.min_overlap;
}

}  // namespace dsgx::spectral
