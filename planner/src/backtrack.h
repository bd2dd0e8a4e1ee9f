#pragma once
// The exploration loop's way out of a spot it cannot plan from (exploration.h): the robot drove
// into it, so the reverse of its own recent path leads out. Private to planner/src.
//
// Why: house_4bed (quick, seeds 0 and 2, coarse pass) stopped `unreachable` at 724 s and 708 s:
// from where the robot stood every leg failed `no_motion_plan` four decisions in a row, with
// a turn in place between them, while it had arrived there along a path planned in the same
// map a few seconds before.
#include <vector>

#include <Eigen/Core>

namespace dsgx::planner::detail {

// Positions the robot drove through, oldest first, at least min_step_m apart.
class DrivenPath {
 public:
  explicit DrivenPath(double min_step_m = 0.05) : min_step_m_(min_step_m) {}

  // Appends `xy` when it is at least min_step_m from the last kept position.
  void add(const Eigen::Vector2d& xy);
  // The path back from `from` along the kept positions until length_m of them is covered
  // (or the oldest is reached): from, then the positions in reverse order. The positions
  // retraced are removed, so that a second backtrack continues further back instead of
  // returning. Empty when no kept position is more than min_step_m away from `from`.
  std::vector<Eigen::Vector2d> takeBack(const Eigen::Vector2d& from, double length_m);
  std::size_t size() const { return points_.size(); }

 private:
  double min_step_m_;
  std::vector<Eigen::Vector2d> points_;
};

}  // namespace dsgx::planner::detail
