// TSP ordering of viewpoints: Held-Karp against exhaustive search, the heuristic against the
// exact optimum, the objective's meaning (utility first, turning), determinism and input errors.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dsgx/core/error.h"
#include "dsgx/planner/tsp.h"

namespace dsgx::planner {
namespace {

// Random points in a 10 m square with random headings: Euclidean legs plus turning, so the
// matrix is asymmetric as in the planner.
TspProblem randomProblem(std::size_t n, std::uint64_t seed, double turn_weight = 0.3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 10.0), ang(-M_PI, M_PI), util(0.0, 5.0);
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> yaw;
  TspProblem p;
  for (std::size_t i = 0; i <= n; ++i) {
    xy.emplace_back(pos(rng), pos(rng));
    yaw.push_back(ang(rng));
    p.utility.push_back(i == 0 ? 0.0 : util(rng));
  }
  const auto m = static_cast<Eigen::Index>(n + 1);
  p.cost = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      if (i == j) continue;
      const Eigen::Vector2d d = xy[static_cast<std::size_t>(j)] - xy[static_cast<std::size_t>(i)];
      const double b = std::atan2(d.y(), d.x());
      p.cost(i, j) = legCost(d.norm(), yaw[static_cast<std::size_t>(i)], b, b,
                             yaw[static_cast<std::size_t>(j)], turn_weight);
    }
  return p;
}

TEST(Tsp, HeldKarpEqualsBruteForce) {
  TspConfig config;
  for (std::size_t n = 1; n <= 8; ++n)
    for (std::uint64_t seed = 1; seed <= 6; ++seed)
      for (double w : {0.0, 1.0, 5.0}) {
        config.utility_weight = w;
        const TspProblem p = randomProblem(n, seed * 100 + n);
        const TspSolution exact = solveTour(p, config);
        const TspSolution brute = solveTourBruteForce(p, w);
        ASSERT_TRUE(exact.exact);
        EXPECT_NEAR(exact.objective, brute.objective, 1e-9 * brute.objective)
            << "n=" << n << " seed=" << seed << " w=" << w;
        EXPECT_NEAR(tourObjective(p, exact.order, w), exact.objective, 1e-12);
      }
}

TEST(Tsp, HeuristicWithinTenPercentOfExact) {
  TspConfig exact_cfg;
  TspConfig heur_cfg;
  heur_cfg.exact_max_nodes = 0;  // force the heuristic
  double worst = 1.0, sum = 0.0;
  int count = 0;
  for (std::size_t n = 10; n <= 12; ++n)
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const TspProblem p = randomProblem(n, 7000 + seed * 13 + n);
      const TspSolution exact = solveTour(p, exact_cfg);
      const TspSolution heur = solveTour(p, heur_cfg);
      ASSERT_TRUE(exact.exact);
      ASSERT_FALSE(heur.exact);
      const double ratio = heur.objective / exact.objective;
      EXPECT_GE(ratio, 1.0 - 1e-9);
      EXPECT_LE(ratio, 1.10) << "n=" << n << " seed=" << seed;
      worst = std::max(worst, ratio);
      sum += ratio;
      ++count;
    }
  std::printf("heuristic / exact: mean %.4f, worst %.4f over %d instances\n", sum / count, worst,
              count);
}

TEST(Tsp, LineVisitsInOrderWithoutUtilityWeight) {
  // Start at 0, viewpoints at x = 3, 1, 2 on a line: the shortest open path is 1, 2, 3.
  const std::vector<double> x{0.0, 3.0, 1.0, 2.0};
  TspProblem p;
  p.cost = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p.cost(i, j) = std::abs(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]);
  p.utility = {0.0, 1.0, 1.0, 1.0};
  TspConfig config;
  config.utility_weight = 0.0;
  const TspSolution s = solveTour(p, config);
  EXPECT_EQ(s.order, (std::vector<std::size_t>{2, 3, 1}));
  EXPECT_DOUBLE_EQ(s.travel_cost, 3.0);
}

TEST(Tsp, UtilityWeightPullsHighUtilityFirst) {
  // Start between a low-utility viewpoint at x = -1 and a high-utility one at x = +2.
  const std::vector<double> x{0.0, -1.0, 2.0};
  TspProblem p;
  p.cost = Eigen::MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.cost(i, j) = std::abs(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]);
  p.utility = {0.0, 0.1, 10.0};
  TspConfig config;
  config.utility_weight = 0.0;
  EXPECT_EQ(solveTour(p, config).order, (std::vector<std::size_t>{1, 2}));  // 1 + 3 = 4 m
  config.utility_weight = 10.0;
  // J(1,2) = 1*(1+10) + 3*(1+10*10/10.1) = 11 + 32.7; J(2,1) = 2*11 + 3*(1+10*0.1/10.1) = 25.3.
  EXPECT_EQ(solveTour(p, config).order, (std::vector<std::size_t>{2, 1}));
}

TEST(Tsp, LegCostAddsWrappedTurning) {
  // A leg straight ahead costs its length; one that departs backwards adds a half turn (pi).
  const double ahead = legCost(2.0, 0.0, 0.0, 0.0, 0.0, 1.0);
  const double behind = legCost(2.0, 0.0, M_PI, M_PI, M_PI, 1.0);
  EXPECT_DOUBLE_EQ(ahead, 2.0);
  EXPECT_NEAR(behind, 2.0 + M_PI, 1e-12);
  EXPECT_NEAR(legCost(0.0, 3.0, -3.0, 0.0, 0.0, 1.0), 2 * M_PI - 6.0, 1e-12);  // wraps
}

TEST(Tsp, HeuristicIsDeterministicForASeed) {
  const TspProblem p = randomProblem(40, 99);
  TspConfig config;
  config.seed = 5;
  const TspSolution a = solveTour(p, config);
  const TspSolution b = solveTour(p, config);
  EXPECT_EQ(a.order, b.order);
  EXPECT_DOUBLE_EQ(a.objective, b.objective);
  EXPECT_FALSE(a.exact);
  // Every viewpoint exactly once.
  std::vector<std::size_t> sorted = a.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i + 1);
}

TEST(Tsp, MissingLegsAreAvoidedAndReported) {
  TspProblem p = randomProblem(5, 3);
  p.cost(0, 1) = std::numeric_limits<double>::infinity();  // 1 cannot be the first
  const TspSolution s = solveTour(p, TspConfig{});
  EXPECT_NE(s.order.front(), 1u);
  EXPECT_TRUE(std::isfinite(s.objective));
  for (Eigen::Index j = 1; j < 6; ++j) p.cost(0, j) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isinf(solveTour(p, TspConfig{}).objective));
}

TEST(Tsp, BadInputIsAnInputError) {
  TspProblem p = randomProblem(3, 1);
  p.utility.pop_back();
  EXPECT_THROW(solveTour(p, TspConfig{}), InputError);
  p = randomProblem(3, 1);
  p.cost(1, 2) = -1.0;
  EXPECT_THROW(solveTour(p, TspConfig{}), InputError);
  TspConfig bad;
  bad.exact_max_nodes = 40;
  try {
    solveTour(randomProblem(3, 1), bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tsp.exact_max_nodes"), std::string::npos);
  }
  EXPECT_THROW(tourObjective(randomProblem(3, 1), {1, 1, 2}, 1.0), InputError);
}

}  // namespace
}  // namespace dsgx::planner
