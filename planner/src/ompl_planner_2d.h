#pragma once
// Private: an RAII wrapper around OMPL for planar (x, y) queries, so that no OMPL type leaves
// planner/src. One object per query; see navigator.h for the determinism argument.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace dsgx::planner::detail {

struct OmplQuery {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();  // sampling bounds [m]
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  std::function<bool(const Eigen::Vector2d&)> valid;  // state validity
  double check_resolution_m = 0.05;  // motion checks every this many metres
  double range_m = 0.5;              // RRT-Connect extension step
  unsigned max_iterations = 5000;   // RRT-Connect iterations (deterministic limit)
  double time_limit_s = 5.0;         // wall-time safety cap [s]
  int simplify_steps = 200;
  std::uint32_t seed = 1;
};

// RRT-Connect + vertex reduction + shortcutting; nullopt when no path was found within the
// iteration limit (or, as a safety cap only, the time limit).
std::optional<std::vector<Eigen::Vector2d>> planOmpl2d(const OmplQuery& query);

}  // namespace dsgx::planner::detail
