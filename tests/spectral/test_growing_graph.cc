// Devices of a growing graph (one node per step, as in a replay or an exploring robot's keyframe
// graph): warm-started Lanczos (criteria.h EigenWarmStart) and reuse of the fill-reducing
// ordering (ordering_reuse.h). Oracles: the same criteria evaluated from scratch (random start,
// CHOLMOD's own ordering) and the dense eigen-decomposition.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/graph_io.h"
#include "dsgx/spectral/laplacian.h"
#include "dsgx/spectral/ordering_reuse.h"
#include "dsgx/spectral/replay.h"
#include "test_support.h"

namespace dsgx::spectral {
namespace {

double relDiff(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Every criterion of both paths of two replays, step by step, to `tol` relative (T exactly up
// to rounding: both sum the same weights).
void expectSameCriteria(const ReplayResult& a, const ReplayResult& b, double tol_lap,
                        double tol_fim) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t s = 0; s < a.steps.size(); ++s) {
    const ReplayStep &x = a.steps[s], &y = b.steps[s];
    EXPECT_LE(relDiff(x.laplacian.t, y.laplacian.t), 1e-14) << s;
    EXPECT_LE(relDiff(x.laplacian.d, y.laplacian.d), tol_lap) << s;
    EXPECT_LE(relDiff(x.laplacian.e, y.laplacian.e), tol_lap) << s;
    EXPECT_LE(relDiff(x.laplacian.e_tilde, y.laplacian.e_tilde), tol_lap) << s;
    EXPECT_LE(relDiff(x.fim_sparse.t, y.fim_sparse.t), 1e-14) << s;
    EXPECT_LE(relDiff(x.fim_sparse.d, y.fim_sparse.d), tol_fim) << s;
    EXPECT_LE(relDiff(x.fim_sparse.e, y.fim_sparse.e), tol_fim) << s;
    EXPECT_LE(relDiff(x.fim_sparse.e_tilde, y.fim_sparse.e_tilde), tol_fim) << s;
  }
}

ReplayConfig scratchConfig() {
  ReplayConfig c;
  c.optimize = false;
  c.warm_start = false;
  c.reuse_ordering = false;
  return c;
}

// Lanczos stops at ‖A u − θ u‖ ≤ tol·θ, and |θ − λ| ≤ ‖A u − θ u‖ (Kahan), so a warm and a cold
// solve of the same eigenvalue agree to 2·tol relative.
constexpr double kLanczosAgreement = 2.0 * LanczosConfig{}.relative_tolerance;

TEST(GrowingGraph, WarmStartEqualsColdSE2AndSE3) {
  for (PoseKind kind : {PoseKind::kSE2, PoseKind::kSE3}) {
    const PoseGraph g = test::randomGraph(kind, 70, 30, kind == PoseKind::kSE2 ? 3 : 4);
    ReplayConfig cold = scratchConfig(), warm = scratchConfig();
    warm.warm_start = true;
    expectSameCriteria(replay(g, warm), replay(g, cold), kLanczosAgreement, kLanczosAgreement);
  }
}

TEST(GrowingGraph, WarmStartFollowsAHeavyNewEdge) {
  // A late loop closure 10⁴ times heavier than the rest moves Ẽ's eigenvector onto it: the warm
  // vector (localised elsewhere) must not hide it. Dense FIM at every step as the oracle.
  PoseGraph g = test::randomGraph(PoseKind::kSE2, 50, 12, 11);
  Edge heavy;
  heavy.from = 7;
  heavy.to = 41;
  heavy.relative = g.nodes()[7].pose.inverse() * g.nodes()[41].pose;
  heavy.information = 1e4 * Eigen::Matrix3d::Identity();
  g.addEdge(heavy);
  ReplayConfig warm = scratchConfig();
  warm.warm_start = true;
  warm.dense_stride = 1;
  const ReplayResult r = replay(g, warm);
  expectSameCriteria(r, replay(g, scratchConfig()), kLanczosAgreement, kLanczosAgreement);
  for (const ReplayStep& s : r.steps) {
    EXPECT_LE(relDiff(s.fim_sparse.e_tilde, s.fim_dense.e_tilde), 1e-8) << s.step;
    EXPECT_LE(relDiff(s.fim_sparse.e, s.fim_dense.e), 1e-6) << s.step;
  }
  EXPECT_GT(r.steps.back().fim_sparse.e_tilde, 1e4);  // the heavy edge's eigenvalue, found
}

TEST(GrowingGraph, WarmVectorIsTheRitzVector) {
  const PoseGraph g = test::randomGraph(PoseKind::kSE2, 40, 10, 5);
  LaplacianEstimator est(g.numNodes(), edgeEnds(g));
  BlockGraphMatrix& l = est.matrix();
  std::vector<double> w(g.numEdges());
  for (std::size_t j = 0; j < w.size(); ++j) w[j] = 1.0 + 0.1 * static_cast<double>(j % 7);
  l.setWeights(w);
  Eigen::VectorXd warmE, warmEt;
  const double e = eOpt(l, {}, &warmE);
  const double et = eTildeOpt(l, {}, &warmEt);
  ASSERT_EQ(warmE.size(), l.fullDim());
  ASSERT_EQ(warmEt.size(), l.fullDim());
  EXPECT_NEAR(warmE.norm(), 1.0, 1e-12);
  Eigen::VectorXd y;
  l.multiplyPseudoInverse(warmE, y);  // M⁺ u = u / E
  EXPECT_LE((y - warmE / e).norm(), 1e-7 / e);
  l.multiply(warmEt, y);  // M u = Ẽ u
  EXPECT_LE((y - et * warmEt).norm(), 1e-7 * et);
  // A second solve from its own vector (no growth) is already converged.
  EXPECT_LE(relDiff(eOpt(l, {}, &warmE), e), kLanczosAgreement);
}

TEST(GrowingGraph, MitPrefixDevicesMatchScratch) {
  DSGX_REQUIRE_SHARED(test::posegraph("MIT.g2o"));
  const PoseGraph g = readPoseGraph(test::posegraph("MIT.g2o"));
  ReplayConfig scratch;
  scratch.max_nodes = 200;
  scratch.warm_start = false;
  scratch.reuse_ordering = false;
  ReplayConfig devices = scratch;
  devices.warm_start = true;
  devices.reuse_ordering = true;
  const ReplayResult a = replay(g, devices), b = replay(g, scratch);
  // The Laplacian is well conditioned: another ordering only changes rounding. Y_r reaches
  // condition numbers ~1e15 on MIT (README), so its factor's rounding depends on the ordering
  // at ~1e-10 (D) and its λ_min at ~1e-7 (E; sparse vs dense differ by more).
  expectSameCriteria(a, b, kLanczosAgreement, 1e-6);
  EXPECT_LT(a.summary.fresh_orderings_laplacian, a.steps.size() / 4);
  EXPECT_LT(a.summary.fresh_orderings_fim, a.steps.size() / 4);
  EXPECT_EQ(b.summary.fresh_orderings_laplacian, b.steps.size());
  // Appended orderings fill comparably to fresh AMD ones (measured ~4 % more on the full MIT).
  EXPECT_LE(a.summary.factor_nnz_laplacian, 1.1 * b.summary.factor_nnz_laplacian);
  EXPECT_LE(a.summary.factor_nnz_fim, 1.1 * b.summary.factor_nnz_fim);
}

// Laplacian of the first n nodes of `g` with unit weights.
BlockGraphMatrix prefixLaplacian(const PoseGraph& g, std::size_t n) {
  EdgeEnds ends;
  for (const Edge& e : g.edges())
    if (std::max(e.from, e.to) < n) ends.emplace_back(e.from, e.to);
  BlockGraphMatrix l(n, 1, ends, SparseCholesky::Mode::kSimplicial);
  l.setWeights(std::vector<double>(ends.size(), 1.0));
  return l;
}

TEST(GrowingGraph, WarmStartAcrossSeveralNewNodes) {
  // Several nodes at once (an exploring robot's keyframes between two evaluations): each new
  // node is padded from its earlier neighbours, new ones included.
  const PoseGraph g = test::randomGraph(PoseKind::kSE2, 60, 15, 9);
  BlockGraphMatrix before = prefixLaplacian(g, 52);
  Eigen::VectorXd warmE, warmEt;
  eOpt(before, {}, &warmE);
  eTildeOpt(before, {}, &warmEt);
  BlockGraphMatrix after = prefixLaplacian(g, 60), cold = prefixLaplacian(g, 60);
  EXPECT_LE(relDiff(eOpt(after, {}, &warmE), eOpt(cold, {})), kLanczosAgreement);
  EXPECT_LE(relDiff(eTildeOpt(after, {}, &warmEt), eTildeOpt(cold, {})), kLanczosAgreement);
  EXPECT_EQ(warmE.size(), after.fullDim());
  // A vector of a larger graph does not fit a smaller one: cold start, same value.
  BlockGraphMatrix smaller = prefixLaplacian(g, 52);
  EXPECT_LE(relDiff(eOpt(smaller, {}, &warmE), eOpt(before, {})), kLanczosAgreement);
}

TEST(OrderingReuse, RefreshesWhenAppendedOrderingFills) {
  // A chain whose later nodes close loops back to the start: appended last, every closure
  // fills the whole path to the old root, so the policy must re-order afresh now and then.
  PoseGraph g = test::randomGraph(PoseKind::kSE2, 160, 0, 2);
  for (std::size_t k = 40; k < 160; k += 8) {
    Edge e = g.edges()[0];
    e.from = k - 37;
    e.to = k;
    g.addEdge(e);
  }
  const double growth = 0.1;
  OrderingReuse reuse(growth);
  for (std::size_t n = 2; n <= g.numNodes(); ++n) {
    BlockGraphMatrix l = prefixLaplacian(g, n), fresh = prefixLaplacian(g, n);
    reuse.apply(l);
    ASSERT_TRUE(l.factorize()) << n;
    ASSERT_TRUE(fresh.factorize()) << n;
    reuse.record(l);
    // log det of a tree's reduced Laplacian is 0 (one spanning tree): compare absolutely.
    EXPECT_NEAR(l.logDetReduced(), fresh.logDetReduced(),
                1e-12 * std::max(1.0, std::abs(fresh.logDetReduced()))) << n;
    // The fill of a reused ordering stays near a fresh one (one step of lag before a refresh).
    EXPECT_LE(l.analysisFactorNonZeros(), 1.6 * fresh.analysisFactorNonZeros()) << n;
    if (l.hasGivenOrdering()) {
      const std::vector<int> order = l.nodeOrdering();
      ASSERT_EQ(order.size(), n - 1);
    }
  }
  EXPECT_GT(reuse.freshOrderings(), 1u);
  EXPECT_LT(reuse.freshOrderings(), g.numNodes() / 4);
}

TEST(OrderingReuse, RejectsANonPermutation) {
  const PoseGraph g = test::randomGraph(PoseKind::kSE2, 5, 0, 1);
  BlockGraphMatrix l = prefixLaplacian(g, 5);
  EXPECT_THROW(l.setNodeOrdering({0, 1, 2}), PoseGraphError);
  EXPECT_THROW(l.setNodeOrdering({0, 1, 1, 3}), PoseGraphError);
  EXPECT_THROW(l.setNodeOrdering({0, 1, 2, 4}), PoseGraphError);
  l.setNodeOrdering({3, 2, 1, 0});
  ASSERT_TRUE(l.factorize());
  EXPECT_EQ(l.nodeOrdering().size(), 4u);
  EXPECT_THROW(OrderingReuse(-0.1), PoseGraphError);
}

}  // namespace
}  // namespace dsgx::spectral
