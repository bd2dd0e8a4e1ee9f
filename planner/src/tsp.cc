#include "dsgx/planner/tsp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "dsgx/core/error.h"

namespace dsgx::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrappedAbs(double a) {
  double d = std::fmod(std::abs(a), 2.0 * M_PI);
  return d > M_PI ? 2.0 * M_PI - d : d;
}

void checkProblem(const TspProblem& p) {
  const auto n = p.cost.rows();
  if (n < 1 || p.cost.cols() != n)
    throw InputError("tsp: cost matrix must be square with at least the start node, got " +
                     std::to_string(p.cost.rows()) + "x" + std::to_string(p.cost.cols()));
  if (static_cast<Eigen::Index>(p.utility.size()) != n)
    throw InputError("tsp: " + std::to_string(p.utility.size()) + " utilities for " +
                     std::to_string(n) + " nodes");
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::isnan(p.cost(i, j)) || p.cost(i, j) < 0.0)
        throw InputError("tsp: cost(" + std::to_string(i) + ", " + std::to_string(j) +
                         ") is negative or NaN");
  for (std::size_t i = 1; i < p.utility.size(); ++i)
    if (!std::isfinite(p.utility[i]) || p.utility[i] < 0.0)
      throw InputError("tsp: utility of node " + std::to_string(i) + " is negative or not finite");
}

// Normalised utilities (share of the total; all zero when the total is zero).
std::vector<double> shares(const TspProblem& p) {
  std::vector<double> s(p.utility.size(), 0.0);
  double total = 0.0;
  for (std::size_t i = 1; i < p.utility.size(); ++i) total += p.utility[i];
  if (total > 0.0)
    for (std::size_t i = 1; i < p.utility.size(); ++i) s[i] = p.utility[i] / total;
  return s;
}

// J of `order` with precomputed shares; also returns the plain travel cost.
double evaluate(const Eigen::MatrixXd& cost, const std::vector<double>& share,
                const std::vector<std::size_t>& order, double w, double* travel = nullptr) {
  double remaining = 0.0;
  for (std::size_t v : order) remaining += share[v];
  double j = 0.0, t = 0.0;
  std::size_t at = 0;
  for (std::size_t v : order) {
    const double c = cost(static_cast<Eigen::Index>(at), static_cast<Eigen::Index>(v));
    j += c * (1.0 + w * std::max(0.0, remaining));
    t += c;
    remaining -= share[v];
    at = v;
  }
  if (travel) *travel = t;
  return j;
}

TspSolution finish(const TspProblem& p, const std::vector<double>& share,
                   std::vector<std::size_t> order, double w, bool exact) {
  TspSolution s;
  s.objective = evaluate(p.cost, share, order, w, &s.travel_cost);
  s.order = std::move(order);
  s.exact = exact;
  return s;
}

std::vector<std::size_t> heldKarp(const TspProblem& p, const std::vector<double>& share, double w) {
  const std::size_t n = static_cast<std::size_t>(p.cost.rows()) - 1;
  const std::size_t full = (std::size_t{1} << n) - 1;
  std::vector<double> visited_share(full + 1, 0.0);
  for (std::size_t m = 1; m <= full; ++m) {
    const std::size_t low = static_cast<std::size_t>(__builtin_ctzll(m));
    visited_share[m] = visited_share[m & (m - 1)] + share[low + 1];
  }
  std::vector<double> dp((full + 1) * n, kInf);
  std::vector<std::uint8_t> prev((full + 1) * n, 0xFF);
  for (std::size_t j = 0; j < n; ++j)
    dp[(std::size_t{1} << j) * n + j] =
        p.cost(0, static_cast<Eigen::Index>(j + 1)) * (1.0 + w * visited_share[full]);
  for (std::size_t m = 1; m <= full; ++m) {
    const double factor = 1.0 + w * std::max(0.0, visited_share[full] - visited_share[m]);
    for (std::size_t j = 0; j < n; ++j) {
      const double base = dp[m * n + j];
      if (!(m >> j & 1) || base == kInf) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (m >> k & 1) continue;
        const double c = p.cost(static_cast<Eigen::Index>(j + 1), static_cast<Eigen::Index>(k + 1));
        const std::size_t mk = m | (std::size_t{1} << k);
        const double v = base + c * factor;
        if (v < dp[mk * n + k]) {
          dp[mk * n + k] = v;
          prev[mk * n + k] = static_cast<std::uint8_t>(j);
        }
      }
    }
  }
  std::size_t last = 0;
  for (std::size_t j = 1; j < n; ++j)
    if (dp[full * n + j] < dp[full * n + last]) last = j;
  std::vector<std::size_t> order;
  std::size_t m = full, j = last;
  while (true) {
    order.push_back(j + 1);
    const std::uint8_t pj = prev[m * n + j];
    m &= ~(std::size_t{1} << j);
    if (m == 0 || pj == 0xFF) break;
    j = pj;
  }
  std::reverse(order.begin(), order.end());
  if (order.size() != n) {  // no finite tour: any order has J = inf
    order.resize(n);
    std::iota(order.begin(), order.end(), std::size_t{1});
  }
  return order;
}

std::vector<std::size_t> nearestNeighbour(const Eigen::MatrixXd& cost) {
  const std::size_t n = static_cast<std::size_t>(cost.rows()) - 1;
  std::vector<bool> used(n + 1, false);
  std::vector<std::size_t> order;
  std::size_t at = 0;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = 0;
    for (std::size_t v = 1; v <= n; ++v)
      if (!used[v] && (best == 0 || cost(static_cast<Eigen::Index>(at), static_cast<Eigen::Index>(v)) <
                                        cost(static_cast<Eigen::Index>(at), static_cast<Eigen::Index>(best))))
        best = v;
    used[best] = true;
    order.push_back(best);
    at = best;
  }
  return order;
}

// 2-opt and Or-opt, first improvement, until a sweep finds nothing or the pass cap.
void improve(const Eigen::MatrixXd& cost, const std::vector<double>& share, double w,
             std::size_t max_passes, std::vector<std::size_t>& order) {
  const std::size_t n = order.size();
  double current = evaluate(cost, share, order, w);
  auto better = [&](double v) {
    return v < current && (current == kInf || v < current - 1e-12 * std::max(1.0, current));
  };
  std::vector<std::size_t> candidate;
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (std::size_t k = i + 1; k < n; ++k) {
        candidate = order;
        std::reverse(candidate.begin() + static_cast<std::ptrdiff_t>(i),
                     candidate.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        const double v = evaluate(cost, share, candidate, w);
        if (better(v)) {
          order.swap(candidate);
          current = v;
          improved = true;
        }
      }
    for (std::size_t len = 1; len <= 3 && len < n; ++len)
      for (std::size_t i = 0; i + len <= n; ++i)
        for (std::size_t to = 0; to + len <= n; ++to) {
          if (to == i) continue;
          candidate = order;
          std::vector<std::size_t> run(candidate.begin() + static_cast<std::ptrdiff_t>(i),
                                       candidate.begin() + static_cast<std::ptrdiff_t>(i + len));
          candidate.erase(candidate.begin() + static_cast<std::ptrdiff_t>(i),
                          candidate.begin() + static_cast<std::ptrdiff_t>(i + len));
          candidate.insert(candidate.begin() + static_cast<std::ptrdiff_t>(to), run.begin(), run.end());
          const double v = evaluate(cost, share, candidate, w);
          if (better(v)) {
            order.swap(candidate);
            current = v;
            improved = true;
          }
        }
    if (!improved) break;
  }
}

}  // namespace

double legCost(double length_m, double yaw_a, double depart_yaw, double arrive_yaw, double yaw_b,
               double turn_weight_m_per_rad) {
  return length_m +
         turn_weight_m_per_rad * (wrappedAbs(depart_yaw - yaw_a) + wrappedAbs(yaw_b - arrive_yaw));
}

double tourObjective(const TspProblem& problem, const std::vector<std::size_t>& order,
                     double utility_weight) {
  checkProblem(problem);
  const std::size_t n = static_cast<std::size_t>(problem.cost.rows()) - 1;
  std::vector<bool> seen(n + 1, false);
  if (order.size() != n) throw InputError("tsp: order does not list every viewpoint once");
  for (std::size_t v : order) {
    if (v == 0 || v > n || seen[v]) throw InputError("tsp: order does not list every viewpoint once");
    seen[v] = true;
  }
  return evaluate(problem.cost, shares(problem), order, utility_weight);
}

TspSolution solveTour(const TspProblem& problem, const TspConfig& config) {
  config::validateConfig(config, "tsp");
  checkProblem(problem);
  const std::size_t n = static_cast<std::size_t>(problem.cost.rows()) - 1;
  const std::vector<double> share = shares(problem);
  const double w = config.utility_weight;
  if (n <= 1) {
    std::vector<std::size_t> order;
    if (n == 1) order.push_back(1);
    return finish(problem, share, order, w, true);
  }
  if (n <= config.exact_max_nodes) return finish(problem, share, heldKarp(problem, share, w), w, true);

  std::mt19937_64 rng(config.seed);
  std::vector<std::size_t> best;
  double best_j = kInf;
  for (std::size_t r = 0; r < config.restarts; ++r) {
    std::vector<std::size_t> order;
    if (r == 0) {
      order = nearestNeighbour(problem.cost);
    } else {
      order.resize(n);
      std::iota(order.begin(), order.end(), std::size_t{1});
      // Fisher-Yates with the seeded engine (std::shuffle's algorithm is unspecified).
      for (std::size_t i = n - 1; i > 0; --i) {
        const std::size_t k = static_cast<std::size_t>(rng() % (i + 1));
        std::swap(order[i], order[k]);
      }
    }
    improve(problem.cost, share, w, config.max_improvement_passes, order);
    const double j = evaluate(problem.cost, share, order, w);
    if (best.empty() || j < best_j) {
      best = order;
      best_j = j;
    }
  }
  return finish(problem, share, best, w, false);
}

TspSolution solveTourBruteForce(const TspProblem& problem, double utility_weight) {
  checkProblem(problem);
  const std::size_t n = static_cast<std::size_t>(problem.cost.rows()) - 1;
  if (n > 10) throw InputError("tsp: brute force is limited to 10 viewpoints");
  const std::vector<double> share = shares(problem);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{1});
  std::vector<std::size_t> best = order;
  double best_j = evaluate(problem.cost, share, order, utility_weight);
  while (std::next_permutation(order.begin(), order.end())) {
    const double j = evaluate(problem.cost, share, order, utility_weight);
    if (j < best_j) {
      best_j = j;
      best = order;
    }
  }
  return finish(problem, share, best, utility_weight, true);
}

}  // namespace dsgx::planner
