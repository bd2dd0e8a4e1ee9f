// The semantic octree's updates against hand-computed log-odds: the inverse model's increments,
// hits, pass-throughs, the top-k / rest bookkeeping, clamping, OctoMap-style pruning, and the
// batched frame integration.
#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/ssmi/semantic_octree.h"

namespace dsgx::ssmi {
namespace {

SemanticOctreeConfig smallConfig() {
  SemanticOctreeConfig c;
  c.num_classes = 4;
  c.top_k = 2;
  c.label_accuracy = 0.7;
  return c;
}

TEST(SemanticModel, IncrementsFromTheInverseModel) {
  const SemanticModel m = SemanticModel::fromConfig({}, "t");  // K = 52
  const double h0 = std::log(1.0 / 52.0);
  EXPECT_NEAR(m.prior, h0, 1e-6);
  EXPECT_NEAR(m.miss, std::log(0.4 / 0.6), 1e-6);
  EXPECT_NEAR(m.hit, std::log(0.63 / 0.3) - h0, 1e-5);
  EXPECT_NEAR(m.hit_other, std::log(0.07 / 51.0 / 0.3) - h0, 1e-5);
  EXPECT_NEAR(m.clamp_min, std::log(0.1192 / (52.0 * 0.8808)), 1e-5);
  EXPECT_NEAR(m.clamp_max, std::log(0.971 / 0.029), 1e-5);
}

TEST(SemanticModel, FirstHitAndFirstMissMatchOctoMap) {
  const SemanticModel m = SemanticModel::fromConfig({}, "t");
  const CellBelief prior = CellBelief::prior(m);
  EXPECT_NEAR(prior.occupancyProbability(), 0.5, 1e-6);
  CellBelief hit = prior;
  applyHit(m, 7, hit);
  EXPECT_NEAR(hit.occupancyProbability(), 0.7, 1e-5);
  EXPECT_NEAR(hit.classProbability(m, 7), 0.63, 1e-5);
  EXPECT_NEAR(hit.classProbability(m, 8), 0.07 / 51.0, 1e-6);
  ASSERT_EQ(hit.count, 1);
  EXPECT_EQ(*hit.topClass(), 7);
  CellBelief miss = prior;
  applyMiss(m, miss);
  EXPECT_NEAR(miss.occupancyProbability(), 0.4, 1e-5);
  EXPECT_EQ(miss.count, 0);
}

TEST(SemanticModel, RejectsALabelAccuracyBelowChance) {
  SemanticOctreeConfig c;
  c.label_accuracy = 0.01;
  EXPECT_THROW(SemanticModel::fromConfig(c, "ssmi.octree"), InputError);
  c = {};
  c.top_k = 9;
  EXPECT_THROW(SemanticModel::fromConfig(c, "ssmi.octree"), InputError);
}

// K = 4, top_k = 2: a third class evicts the smallest into the rest, keeping its mass.
TEST(SemanticOctree, TopKAndRestByHand) {
  const SemanticModel m = SemanticModel::fromConfig(smallConfig(), "t");
  const double h0 = std::log(0.25), hit = std::log(0.49 / 0.3) - h0, o = std::log(0.07 / 0.3) - h0;
  CellBelief c = CellBelief::prior(m);
  applyHit(m, 2, c);
  ASSERT_EQ(c.count, 1);
  EXPECT_NEAR(c.logOdds(2), h0 + hit, 1e-5);
  EXPECT_NEAR(c.rest_log_odds, h0 + o, 1e-5);
  applyHit(m, 1, c);  // class 1 from the rest: h0 + o + hit; class 2: h0 + hit + o (a tie)
  ASSERT_EQ(c.count, 2);
  EXPECT_EQ(c.class_id[0], 1);  // ties by class id
  EXPECT_NEAR(c.logOdds(1), h0 + hit + o, 1e-5);
  EXPECT_NEAR(c.logOdds(2), h0 + hit + o, 1e-5);
  EXPECT_NEAR(c.rest_log_odds, h0 + 2 * o, 1e-5);
  applyHit(m, 3, c);  // three equal entries, h0 + hit + 2o; class 3 (largest id) is evicted
  ASSERT_EQ(c.count, 2);
  EXPECT_EQ(c.class_id[0], 1);
  EXPECT_EQ(c.class_id[1], 2);
  const double evicted = h0 + hit + 2 * o, rest_before = h0 + 3 * o;
  EXPECT_NEAR(c.rest_log_odds, std::log((std::exp(rest_before) + std::exp(evicted)) / 2.0), 1e-5);
  // Occupancy = log(sum over the 4 classes of e^h) with the rest counted twice.
  const double occ = std::log(2 * std::exp(evicted) + 2 * std::exp(c.rest_log_odds));
  EXPECT_NEAR(c.occupancy_log_odds, occ, 1e-5);
  // A pass-through moves every entry by log(0.4 / 0.6).
  const CellBelief before = c;
  applyMiss(m, c);
  EXPECT_NEAR(c.logOdds(1), before.logOdds(1) + std::log(0.4 / 0.6), 1e-5);
  EXPECT_NEAR(c.rest_log_odds, before.rest_log_odds + std::log(0.4 / 0.6), 1e-5);
}

TEST(SemanticOctree, ClampsAtBothEnds) {
  const SemanticModel m = SemanticModel::fromConfig({}, "t");
  CellBelief c = CellBelief::prior(m);
  for (int i = 0; i < 20; ++i) applyHit(m, 3, c);
  EXPECT_FLOAT_EQ(c.logOdds(3), m.clamp_max);
  EXPECT_FLOAT_EQ(c.rest_log_odds, m.clamp_min);
  for (int i = 0; i < 40; ++i) applyMiss(m, c);
  // Every entry at the lower clamp: the top-k empties into the rest, occupancy 0.1192.
  EXPECT_EQ(c.count, 0);
  EXPECT_FLOAT_EQ(c.rest_log_odds, m.clamp_min);
  EXPECT_NEAR(c.occupancyProbability(), 0.1192, 1e-5);
  CellBelief fresh = CellBelief::prior(m);
  for (int i = 0; i < 40; ++i) applyMiss(m, fresh);
  EXPECT_EQ(c, fresh);  // same belief, whatever the history: prunable
}

TEST(SemanticOctree, PrunesEqualChildrenAndExpandsOnUpdate) {
  SemanticOctree tree({});
  const double r = 0.1;
  // The 4 x 4 x 4 block of cells [0, 0.4)^3: one node at depth 14 once all are equal.
  auto block = [&](auto&& fn) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) fn(Eigen::Vector3d((i + 0.5) * r, (j + 0.5) * r, (k + 0.5) * r));
  };
  block([&](const Eigen::Vector3d& p) { tree.updateCell(p, std::nullopt); });
  EXPECT_NEAR(*tree.findLeafSizeM({0.05, 0.05, 0.05}), 0.4, 1e-9);
  const OctreeStats pruned = tree.stats();
  EXPECT_NEAR(tree.findCell({0.35, 0.15, 0.25})->occupancyProbability(), 0.4, 1e-5);
  EXPECT_FALSE(tree.findCell({0.45, 0.05, 0.05}).has_value());
  // One hit expands the path down to its cell; its siblings keep the pruned belief.
  tree.updateCell({0.05, 0.05, 0.05}, std::uint16_t{4});
  EXPECT_NEAR(*tree.findLeafSizeM({0.05, 0.05, 0.05}), 0.1, 1e-9);
  EXPECT_NEAR(*tree.findLeafSizeM({0.35, 0.35, 0.35}), 0.2, 1e-9);
  EXPECT_NEAR(tree.findCell({0.15, 0.05, 0.05})->occupancyProbability(), 0.4, 1e-5);
  EXPECT_GT(tree.stats().leaves, pruned.leaves);
  EXPECT_EQ(*tree.findCell({0.05, 0.05, 0.05})->topClass(), 4);
}

TEST(SemanticOctree, BatchUpdatesEachCellOnceAndHitsWin) {
  SemanticOctree tree({});
  const Eigen::Vector3d o(0.05, 0.05, 0.05);
  std::vector<RayObservation> rays;
  rays.push_back({o, {1.05, 0.05, 0.05}, true, 5});
  rays.push_back({o, {1.05, 0.05, 0.05}, true, 6});  // same end cell: one update, first class
  rays.push_back({o, {2.05, 0.05, 0.05}, true, 7});  // passes through the first end cell
  tree.insertRays(rays);
  EXPECT_NEAR(tree.findCell({0.55, 0.05, 0.05})->occupancyProbability(), 0.4, 1e-5);
  EXPECT_NEAR(tree.findCell(o)->occupancyProbability(), 0.4, 1e-5);
  const CellBelief end = *tree.findCell({1.05, 0.05, 0.05});
  EXPECT_NEAR(end.occupancyProbability(), 0.7, 1e-5);
  EXPECT_EQ(*end.topClass(), 5);
  EXPECT_NEAR(tree.findCell({1.55, 0.05, 0.05})->occupancyProbability(), 0.4, 1e-5);
  EXPECT_EQ(*tree.findCell({2.05, 0.05, 0.05})->topClass(), 7);
  EXPECT_FALSE(tree.findCell({0.55, 0.25, 0.05}).has_value());
}

// Run-length encoding: expanding the segments gives the per-cell beliefs, with fewer runs.
TEST(SemanticOctree, RaySegmentsExpandToTheCells) {
  SemanticOctree tree({});
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        for (int n = 0; n < 6; ++n) tree.updateCell({(i + 0.5) * 0.1, (j + 0.5) * 0.1, (k + 0.5) * 0.1}, std::nullopt);
  tree.updateCell({0.45, 0.35, 0.35}, std::uint16_t{2});
  const Eigen::Vector3d a(-0.55, 0.35, 0.35), b(1.45, 0.36, 0.34);
  const std::vector<CellBelief> cells = tree.rayCells(a, b);
  const std::vector<RaySegment> segments = tree.raySegments(a, b);
  std::vector<CellBelief> expanded;
  for (const RaySegment& s : segments)
    for (int i = 0; i < s.cells; ++i) expanded.push_back(s.belief);
  ASSERT_EQ(expanded.size(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(expanded[i], cells[i]) << i;
  EXPECT_LT(segments.size(), cells.size() / 2);
  EXPECT_FALSE(segments.front().known);
  EXPECT_FALSE(segments.back().known);
}

}  // namespace
}  // namespace dsgx::ssmi
