#pragma once
// Trajectories for the agent-graph tests: straight drives and turns in place, sampled densely
// (1 cm, 0.01 rad) like a ground-truth tour, fed to an AgentGraph or collected as a path.
#include <cmath>
#include <vector>

#include "dsgx/spectral/agent_graph.h"

namespace dsgx::spectral::test {

class Driver {
 public:
  explicit Driver(Pose2 start) : pose_(start) { poses_.push_back(pose_); }

  // Straight ahead along the current heading.
  Driver& drive(double distance_m, double step_m = 0.01) {
    const int steps = static_cast<int>(std::ceil(distance_m / step_m - 1e-9));
    const Eigen::Vector2d dir(std::cos(pose_.yaw_rad), std::sin(pose_.yaw_rad));
    const Eigen::Vector2d start = pose_.xy;
    for (int i = 1; i <= steps; ++i) {
      pose_.xy = start + dir * (distance_m * i / steps);
      poses_.push_back(pose_);
    }
    return *this;
  }
  // In place, by `angle_rad` (positive = left).
  Driver& turn(double angle_rad, double step_rad = 0.01) {
    const int steps = static_cast<int>(std::ceil(std::abs(angle_rad) / step_rad - 1e-9));
    const double start = pose_.yaw_rad;
    for (int i = 1; i <= steps; ++i) {
      pose_.yaw_rad = wrapAngle(start + angle_rad * i / steps);
      poses_.push_back(pose_);
    }
    return *this;
  }
  const std::vector<Pose2>& poses() const { return poses_; }
  const Pose2& pose() const { return pose_; }

 private:
  Pose2 pose_;
  std::vector<Pose2> poses_;
};

inline void feed(AgentGraph& graph, const std::vector<Pose2>& poses) {
  for (const Pose2& p : poses) graph.addPose(p);
}

inline constexpr double kHalfPi = 1.5707963267948966;

}  // namespace dsgx::spectral::test
