// optimalAssignment against a brute-force enumeration of every one-to-one matching.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "dsgx/eval/assignment.h"

namespace dsgx::eval {
namespace {

struct Best {
  std::size_t pairs = 0;
  double cost = 0.0;
};

// Every matching by recursion over the left rows: most pairs, then least total cost.
Best bruteForce(const CostMatrix& c, std::size_t n_right) {
  Best best;
  std::vector<bool> used(n_right, false);
  std::function<void(std::size_t, std::size_t, double)> go = [&](std::size_t i, std::size_t k, double s) {
    if (i == c.size()) {
      if (k > best.pairs || (k == best.pairs && s < best.cost)) best = {k, s};
      return;
    }
    go(i + 1, k, s);
    for (std::size_t j = 0; j < n_right; ++j)
      if (!used[j] && c[i][j]) {
        used[j] = true;
        go(i + 1, k + 1, s + *c[i][j]);
        used[j] = false;
      }
  };
  go(0, 0, 0.0);
  return best;
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + rng() % 6, m = 1 + rng() % 6;
    CostMatrix c(n, std::vector<std::optional<double>>(m));
    for (auto& row : c)
      for (auto& v : row)
        if (u(rng) < 0.6) v = std::round(u(rng) * 1000.0) / 1000.0;
    const auto pairs = optimalAssignment(c);
    const Best ref = bruteForce(c, m);
    double cost = 0.0;
    std::vector<bool> left(n), right(m);
    for (const auto& [i, j] : pairs) {
      ASSERT_TRUE(c[i][j].has_value());
      EXPECT_FALSE(left[i]);
      EXPECT_FALSE(right[j]);
      left[i] = right[j] = true;
      cost += *c[i][j];
    }
    ASSERT_EQ(pairs.size(), ref.pairs) << "trial " << trial;
    EXPECT_NEAR(cost, ref.cost, 1e-9) << "trial " << trial;
    EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  }
}

TEST(Assignment, PrefersMorePairsOverLowerCost) {
  // Greedy nearest-first would take (0, 0) at cost 0 and leave row 1 unmatched.
  const CostMatrix c = {{0.0, 0.4}, {0.3, std::nullopt}};
  const auto pairs = optimalAssignment(c);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t{0}, std::size_t{1}));
  EXPECT_EQ(pairs[1], std::make_pair(std::size_t{1}, std::size_t{0}));
}

TEST(Assignment, EmptyAndInadmissible) {
  EXPECT_TRUE(optimalAssignment({}).empty());
  EXPECT_TRUE(optimalAssignment({{std::nullopt, std::nullopt}}).empty());
  EXPECT_THROW(optimalAssignment({{-1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace dsgx::eval
