#include "backtrack.h"

namespace dsgx::planner::detail {

void DrivenPath::add(const Eigen::Vector2d& xy) {
  if (points_.empty() || (xy - points_.back()).norm() >= min_step_m_) points_.push_back(xy);
}

std::vector<Eigen::Vector2d> DrivenPath::takeBack(const Eigen::Vector2d& from, double length_m) {
  std::vector<Eigen::Vector2d> path{from};
  double covered = 0.0;
  while (!points_.empty() && covered < length_m) {
    const Eigen::Vector2d p = points_.back();
    points_.pop_back();
    const double step = (p - path.back()).norm();
    if (step < min_step_m_) continue;  // where the robot stands now
    covered += step;
    path.push_back(p);
  }
  if (path.size() < 2) return {};
  points_.push_back(path.back());  // the robot will stand there: the next backtrack starts there
  return path;
}

}  // namespace dsgx::planner::detail
