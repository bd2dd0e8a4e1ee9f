#pragma once
// Ordering of candidate viewpoints (thesis Sec. 7.4.3): an open travelling-salesman path from
// the robot (fixed start, node 0) through every viewpoint, under a cost-utility objective that
// penalises path length and turning and favours reaching high-utility viewpoints first.
//
// Objective (minimised). Let c(a, b) be the cost of the leg a -> b (path length [m] plus
// w_turn * heading change [rad], see legCost), u_i >= 0 the utility of viewpoint i and
// A_i = the summed leg costs from the start until i is reached (its "arrival cost"). Then
//
//   J(order) = sum_legs c  +  utility_weight * sum_i (u_i / U) * A_i,      U = sum_i u_i,
//
// i.e. travel cost plus the utility-weighted latency: every unit of (normalised) utility still
// unobserved accrues cost while the robot travels, so with utility_weight = 0 this is the plain
// shortest open path and with a large weight the high-utility viewpoints come first. Unlike a
// discounted reward (sum u_i exp(-lambda A_i)) it decomposes over (visited set, last node):
// extending a partial path by a leg costs c * (1 + utility_weight * remaining utility share),
// so Held-Karp is exact for it.
//
// Solvers: Held-Karp dynamic programming, exact, O(2^n n^2), for n <= exact_max_nodes; beyond,
// nearest-neighbour (by leg cost) plus `restarts - 1` seeded random orders, each improved by
// 2-opt (segment reversal) and Or-opt (moving runs of 1-3 nodes) until no move improves J by
// more than a relative 1e-12. Deterministic for a given seed and input.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"

namespace dsgx::planner {

struct TspConfig {
  std::size_t exact_max_nodes = 12;  // Held-Karp up to this many viewpoints (start excluded)
  double utility_weight = 1.0;       // weight of the utility-weighted latency [-]
  double turn_weight_m_per_rad = 0.5;  // metres of path that one radian of turning costs
  std::size_t restarts = 4;          // heuristic: nearest neighbour + (restarts - 1) random orders
  std::size_t max_improvement_passes = 200;  // heuristic: cap on 2-opt / Or-opt sweeps
  std::uint64_t seed = 1;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("exact_max_nodes", exact_max_nodes, "Held-Karp up to this many viewpoints",
            Range{0, 16});
    v.field("utility_weight", utility_weight, "weight of the utility-weighted latency",
            Range{0.0, 1e6});
    v.field("turn_weight_m_per_rad", turn_weight_m_per_rad,
            "path length one radian of turning costs [m/rad]", Range{0.0, 100.0});
    v.field("restarts", restarts, "heuristic starts (nearest neighbour + random)", Range{1, 1000});
    v.field("max_improvement_passes", max_improvement_passes, "cap on local-search sweeps",
            Range{1, 100000});
    v.field("seed", seed, "seed of the heuristic's random starts", Range{0, 1.8e19});
  }
};

// The input: node 0 is the start (the robot), nodes 1..n the viewpoints.
struct TspProblem {
  Eigen::MatrixXd cost;          // (n+1) x (n+1) leg costs, may be asymmetric; +inf = no leg
  std::vector<double> utility;   // n + 1 values; utility[0] (the start) is ignored
};

struct TspSolution {
  std::vector<std::size_t> order;  // viewpoint nodes 1..n in visiting order (start omitted)
  double objective = 0.0;          // J(order); +inf when some leg is missing
  double travel_cost = 0.0;        // sum of leg costs
  bool exact = false;              // true when Held-Karp (or n <= 1) produced it
};

// Cost of one leg from pose (a, yaw_a) to (b, yaw_b) over a path of `length_m` whose first and
// last headings are `depart_yaw` and `arrive_yaw` [rad]: length + w_turn * (|yaw_a -> depart| +
// |arrive -> yaw_b|), angle differences wrapped to [0, pi].
double legCost(double length_m, double yaw_a, double depart_yaw, double arrive_yaw, double yaw_b,
               double turn_weight_m_per_rad);

// J of a given order (1..n, each once). Throws InputError on a malformed problem or order.
double tourObjective(const TspProblem& problem, const std::vector<std::size_t>& order,
                     double utility_weight);

// Throws InputError on a bad config or a malformed problem (non-square matrix, size mismatch,
// negative or NaN cost or utility).
TspSolution solveTour(const TspProblem& problem, const TspConfig& config);

// Exhaustive search over every permutation (reference for tests and benchmarks; n <= 10).
TspSolution solveTourBruteForce(const TspProblem& problem, double utility_weight);

}  // namespace dsgx::planner
