// Low-rank D-opt of candidate branches against refactorising the augmented Laplacian, against
// spanning-tree counts by hand, and against the existing Laplacian estimator on the
// materialised graph.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "agent_test_util.h"
#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/hallucination.h"
#include "dsgx/spectral/laplacian.h"
#include "dsgx/spectral/low_rank_dopt.h"

namespace dsgx::spectral {
namespace {

using test::Driver;
using test::kHalfPi;

struct RandomCase {
  std::size_t n = 0;
  EdgeEnds ends;
  std::vector<double> weights;
  std::size_t extra = 0;
  std::vector<WeightedEdge> edges;
};

// A connected graph (chain + random chords) and a branch: a chain of `extra` new nodes hanging
// from a random existing node, random closures to existing nodes (node 0 included), chords
// among new nodes and, sometimes, edges between existing nodes only.
RandomCase randomCase(std::uint64_t seed, std::size_t n, std::size_t extra) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> w(0.1, 50.0);
  RandomCase c;
  c.n = n;
  c.extra = extra;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    c.ends.emplace_back(i, i + 1);
    c.weights.push_back(w(rng));
  }
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (std::size_t l = 0; l < n / 4; ++l) {
    const std::size_t i = pick(rng), k = pick(rng);
    if (i == k) continue;
    c.ends.emplace_back(i, k);
    c.weights.push_back(w(rng));
  }
  std::size_t prev = pick(rng);
  for (std::size_t a = 0; a < extra; ++a) {
    c.edges.push_back({prev, n + a, w(rng)});
    prev = n + a;
  }
  std::uniform_int_distribution<std::size_t> new_node(n, n + std::max<std::size_t>(extra, 1) - 1);
  for (int l = 0; l < 4 && extra > 0; ++l) c.edges.push_back({pick(rng), new_node(rng), w(rng)});
  if (extra > 0) c.edges.push_back({0, new_node(rng), w(rng)});
  if (extra > 2) c.edges.push_back({n, n + extra - 1, w(rng)});
  if (seed % 2 == 0) c.edges.push_back({pick(rng), (pick(rng) + 1) % n, w(rng)});
  if (!c.edges.empty() && c.edges.back().from == c.edges.back().to) c.edges.pop_back();
  return c;
}

TEST(LowRankDOpt, EqualsRefactorisationOnRandomBranches) {
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const std::size_t n = 50 + 17 * seed, extra = seed % 21;  // 0..20 new nodes
    const RandomCase c = randomCase(seed, n, extra);
    DOptEvaluator ev(c.n, c.ends, c.weights);
    const DOptUpdate u = ev.evaluate(c.extra, c.edges);
    const double ref = refactorizedLogDetReduced(c.n, c.ends, c.weights, c.extra, c.edges);
    ASSERT_TRUE(std::isfinite(ref)) << seed;
    EXPECT_LE(std::abs(u.log_det_reduced - ref), 1e-9 * std::abs(ref)) << "seed " << seed;
    const double d_ref = std::exp(logDOptFromLogDet(c.n + c.extra, ref));
    EXPECT_LE(std::abs(u.d_opt() - d_ref), 1e-9 * d_ref) << "seed " << seed;
    EXPECT_EQ(u.nodes, c.n + c.extra);
  }
}

TEST(LowRankDOpt, SpanningTreesOfTinyGraphsByHand) {
  // Path 0-1-2 with unit weights: t = 1, det L_r = 1, D = (3·1)^{1/3}.
  DOptEvaluator path(3, {{0, 1}, {1, 2}}, {1.0, 1.0});
  EXPECT_NEAR(path.logDetReduced(), 0.0, 1e-12);
  EXPECT_NEAR(path.dOpt(), std::cbrt(3.0), 1e-12);
  // Closing the triangle: t = 3.
  EXPECT_NEAR(path.evaluate(0, {{0, 2, 1.0}}).log_det_reduced, std::log(3.0), 1e-12);
  // A new node joined to all three (K4 minus nothing... = K4): t(K4) = 16, D = (4·16)^{1/4}.
  const DOptUpdate k4 = path.evaluate(1, {{0, 2, 1.0}, {0, 3, 1.0}, {1, 3, 1.0}, {2, 3, 1.0}});
  EXPECT_NEAR(k4.log_det_reduced, std::log(16.0), 1e-12);
  EXPECT_NEAR(k4.d_opt(), std::pow(64.0, 0.25), 1e-12);
  // Weighted: a pendant edge of weight w multiplies t by w.
  EXPECT_NEAR(path.evaluate(1, {{1, 3, 7.0}}).log_det_reduced, std::log(7.0), 1e-12);
  // One existing node: L_r is empty; a chain of two new nodes with weights 2, 5 has t = 10.
  DOptEvaluator single(1, {}, {});
  EXPECT_DOUBLE_EQ(single.dOpt(), 1.0);
  EXPECT_NEAR(single.evaluate(2, {{0, 1, 2.0}, {1, 2, 5.0}}).log_det_reduced, std::log(10.0),
              1e-12);
  // An unconnected new node: the augmented graph is disconnected.
  EXPECT_EQ(path.evaluate(2, {{0, 3, 1.0}}).log_det_reduced,
            -std::numeric_limits<double>::infinity());
}

TEST(LowRankDOpt, CachesTheColumnsOfSharedNodes) {
  const RandomCase c = randomCase(7, 300, 10);
  DOptEvaluator ev(c.n, c.ends, c.weights);
  const std::vector<WeightedEdge> a = {{5, c.n, 3.0}, {9, c.n, 2.0}};
  const std::vector<WeightedEdge> b = {{5, c.n, 1.0}, {5, c.n + 1, 4.0}, {c.n, c.n + 1, 1.0}};
  EXPECT_EQ(ev.evaluate(1, a).new_solves, 2u);
  EXPECT_EQ(ev.evaluate(2, b).new_solves, 0u);  // node 5 is cached
  EXPECT_EQ(ev.cachedColumns(), 2u);
  EXPECT_NEAR(ev.evaluate(2, b).log_det_reduced,
              refactorizedLogDetReduced(c.n, c.ends, c.weights, 2, b), 1e-9 * 300);
}

TEST(LowRankDOpt, AgentBranchMatchesTheLaplacianEstimatorOfTheMaterialisedGraph) {
  // A 4 m square without its last leg, and the path that closes it.
  Driver d({});
  d.drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi).drive(4.0).turn(kHalfPi);
  AgentGraph g;
  test::feed(g, d.poses());
  const std::vector<Pose2> path = {Pose2{{0, 4}, -kHalfPi}, Pose2{{0, 0}, -kHalfPi},
                                   Pose2{{0, 0}, 0.0}, Pose2{{1.5, 0}, 0.0}};
  const Branch b = hallucinate(g, path, {}, [](const Pose2& p) { return p.xy.x() > 0.7 ? 0.4 : 0.0; });
  ASSERT_GT(b.numLoopClosures(), 0u);
  DOptEvaluator ev = DOptEvaluator::fromAgentGraph(g);
  const DOptUpdate u = ev.evaluate(b);
  // The estimator of laplacian.h on the full graph, world-frame Φ (eq. 4.20) and γ = ‖Φ‖₀.
  const PoseGraph full = b.materialize(g);
  LaplacianEstimator est(full.numNodes(), edgeEnds(full));
  const Criteria crit = est.estimate(EdgeWeights::fromInformation(worldInformations(full)));
  EXPECT_LE(std::abs(u.d_opt() - crit.d), 1e-9 * crit.d);
  // And before the branch.
  LaplacianEstimator before(g.numKeyframes(), edgeEnds(g.poseGraph()));
  const Criteria c0 =
      before.estimate(EdgeWeights::fromInformation(worldInformations(g.poseGraph())));
  EXPECT_LE(std::abs(ev.dOpt() - c0.d), 1e-9 * c0.d);
}

TEST(LowRankDOpt, MarginalInformationIsTheInverseResistanceToTheAnchor) {
  const RandomCase c = randomCase(7, 40, 0);
  DOptEvaluator ev(c.n, c.ends, c.weights);
  // Dense reference: L (weighted Laplacian), reduced by removing node 0, inverted.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(c.n), static_cast<Eigen::Index>(c.n));
  double anchor_degree = 0.0;
  for (std::size_t j = 0; j < c.ends.size(); ++j) {
    const auto [u, v] = c.ends[j];
    const auto a = static_cast<Eigen::Index>(u), b = static_cast<Eigen::Index>(v);
    L(a, a) += c.weights[j];
    L(b, b) += c.weights[j];
    L(a, b) -= c.weights[j];
    L(b, a) -= c.weights[j];
    if ((u == 0) != (v == 0)) anchor_degree += c.weights[j];
  }
  const Eigen::Index m = static_cast<Eigen::Index>(c.n) - 1;
  const Eigen::MatrixXd inv = L.bottomRightCorner(m, m).inverse();
  for (std::size_t i = 1; i < c.n; ++i) {
    const double expected = 1.0 / inv(static_cast<Eigen::Index>(i) - 1, static_cast<Eigen::Index>(i) - 1);
    EXPECT_NEAR(ev.marginalInformation(i), expected, 1e-9 * expected) << i;
    // J_i never exceeds the node's weighted degree, the anchor's value.
    EXPECT_LE(ev.marginalInformation(i), L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) * (1 + 1e-12));
  }
  EXPECT_NEAR(ev.marginalInformation(0), anchor_degree, 1e-12 * anchor_degree);
  EXPECT_THROW(ev.marginalInformation(c.n), PoseGraphError);
}

// Dense weighted Laplacian of n nodes with the given edges.
Eigen::MatrixXd denseLaplacian(std::size_t n, const EdgeEnds& ends, const std::vector<double>& w) {
  const auto dim = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(dim, dim);
  for (std::size_t j = 0; j < ends.size(); ++j) {
    const auto a = static_cast<Eigen::Index>(ends[j].first);
    const auto b = static_cast<Eigen::Index>(ends[j].second);
    l(a, a) += w[j];
    l(b, b) += w[j];
    l(a, b) -= w[j];
    l(b, a) -= w[j];
  }
  return l;
}

TEST(LowRankDOpt, NewNodeMarginalsAreTheAugmentedInverseDiagonal) {
  // Branches with closures to existing nodes, to the anchor, chords among new nodes and edges
  // among existing nodes: S⁻¹ equals the new nodes' block of the dense (L'_r)⁻¹.
  for (std::uint64_t seed = 3; seed <= 8; ++seed) {
    const RandomCase c = randomCase(seed, 30 + seed, 2 + seed);
    EdgeEnds all = c.ends;
    std::vector<double> w = c.weights;
    for (const WeightedEdge& e : c.edges) {
      all.emplace_back(e.from, e.to);
      w.push_back(e.weight);
    }
    const std::size_t total = c.n + c.extra;
    const auto m = static_cast<Eigen::Index>(total) - 1;
    const Eigen::MatrixXd inv = denseLaplacian(total, all, w).bottomRightCorner(m, m).inverse();
    DOptEvaluator ev(c.n, c.ends, c.weights);
    std::vector<double> marginals;
    const DOptUpdate u = ev.evaluate(c.extra, c.edges, &marginals);
    ASSERT_EQ(marginals.size(), c.extra);
    for (std::size_t a = 0; a < c.extra; ++a) {
      const auto r = static_cast<Eigen::Index>(c.n + a) - 1;
      EXPECT_NEAR(marginals[a], 1.0 / inv(r, r), 1e-9 / inv(r, r)) << seed << " node " << a;
    }
    const double ref = refactorizedLogDetReduced(c.n, c.ends, c.weights, c.extra, c.edges);
    EXPECT_LE(std::abs(u.log_det_reduced - ref), 1e-9 * std::abs(ref)) << seed;
  }
}

TEST(LowRankDOpt, RejectsBadInput) {
  EXPECT_THROW(DOptEvaluator(3, {{0, 1}}, {1.0}), PoseGraphError);  // disconnected
  EXPECT_THROW(DOptEvaluator(3, {{0, 1}, {1, 2}}, {1.0}), PoseGraphError);
  DOptEvaluator ev(3, {{0, 1}, {1, 2}}, {1.0, 1.0});
  EXPECT_THROW(ev.evaluate(1, {{0, 9, 1.0}}), PoseGraphError);
  EXPECT_THROW(ev.evaluate(1, {{0, 3, -1.0}}), PoseGraphError);
  Branch other;
  other.base_nodes = 5;
  EXPECT_THROW(ev.evaluate(other), PoseGraphError);
}

}  // namespace
}  // namespace dsgx::spectral
