// The closed-form MI of one ray against a brute-force sum over every map configuration of a
// short ray (each cell free or one of K classes), with the posterior and the KL divergence
// computed here on full K-class probability vectors; and the run-length-encoded evaluation
// against the per-cell one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dsgx/ssmi/mutual_information.h"

namespace dsgx::ssmi {
namespace {

// Full belief: log-odds of every class against free.
std::vector<double> fullLogOdds(const SemanticModel& m, const CellBelief& c) {
  std::vector<double> h(m.num_classes);
  for (int k = 0; k < m.num_classes; ++k) h[k] = c.logOdds(static_cast<std::uint16_t>(k));
  return h;
}

// p over {free, 1..K} from log-odds.
std::vector<double> probabilities(const std::vector<double>& h) {
  double z = 1.0;
  for (double v : h) z += std::exp(v);
  std::vector<double> p{1.0 / z};
  for (double v : h) p.push_back(std::exp(v) / z);
  return p;
}

double kl(const std::vector<double>& post_h, const std::vector<double>& prior_h) {
  const auto q = probabilities(post_h), p = probabilities(prior_h);
  double s = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) s += q[i] * std::log(q[i] / p[i]);
  return s;
}

double clampTo(const SemanticModel& m, double h) {
  return std::min<double>(m.clamp_max, std::max<double>(m.clamp_min, h));
}

struct Brute {
  double hits = 0.0;     // sum over the hit outcomes (the closed form's)
  double no_hit = 0.0;   // the all-free outcome
  double total_probability = 0.0;
};

// Enumerates all (K + 1)^N configurations of the ray's cells.
Brute bruteForce(const SemanticModel& m, const std::vector<CellBelief>& cells) {
  const int n = static_cast<int>(cells.size()), k = m.num_classes;
  std::vector<std::vector<double>> h, p;
  for (const auto& c : cells) {
    h.push_back(fullLogOdds(m, c));
    p.push_back(probabilities(h.back()));
  }
  Brute out;
  std::vector<int> config(n, 0);
  while (true) {
    double prob = 1.0;
    for (int i = 0; i < n; ++i) prob *= p[i][config[i]];
    out.total_probability += prob;
    int first = -1;
    for (int i = 0; i < n && first < 0; ++i)
      if (config[i] != 0) first = i;
    double info = 0.0;
    const int end = first < 0 ? n : first;
    for (int j = 0; j < end; ++j) {  // pass-through cells
      std::vector<double> post = h[j];
      for (double& v : post) v = clampTo(m, v + m.miss);
      info += kl(post, h[j]);
    }
    if (first >= 0) {
      std::vector<double> post = h[first];
      const int cls = config[first] - 1;
      for (int c = 0; c < k; ++c) post[c] = clampTo(m, post[c] + (c == cls ? m.hit : m.hit_other));
      info += kl(post, h[first]);
      out.hits += prob * info;
    } else {
      out.no_hit += prob * info;
    }
    int i = 0;
    while (i < n && ++config[i] > k) config[i++] = 0;
    if (i == n) break;
  }
  return out;
}

// Cells with varied beliefs, reached through the map's own updates.
std::vector<CellBelief> mixedCells(const SemanticModel& m) {
  std::vector<CellBelief> cells(4, CellBelief::prior(m));
  applyMiss(m, cells[0]);                       // mostly free
  applyHit(m, 1, cells[1]);                     // class 1
  applyHit(m, static_cast<std::uint16_t>(2 % m.num_classes), cells[2]);
  applyHit(m, 0, cells[2]);                     // two classes (one with K = 2)
  applyMiss(m, cells[2]);
  // cells[3]: unobserved prior
  return cells;
}

void expectMatchesBruteForce(const SemanticOctreeConfig& config) {
  const SemanticModel m = SemanticModel::fromConfig(config, "t");
  const std::vector<CellBelief> cells = mixedCells(m);
  const Brute b = bruteForce(m, cells);
  EXPECT_NEAR(b.total_probability, 1.0, 1e-12);
  EXPECT_GT(b.hits, 0.05);
  EXPECT_NEAR(rayInformation(m, cells), b.hits, 1e-9 + 1e-6 * b.hits);
  std::vector<RaySegment> segments;
  for (const auto& c : cells) segments.push_back({c, 1, true});
  EXPECT_NEAR(rayInformation(m, segments), b.hits, 1e-9 + 1e-6 * b.hits);
  // The omitted no-return outcome is what makes the closed form a lower bound.
  double reach = 1.0, miss_sum = 0.0;
  for (const auto& c : cells) {
    const CellInformation ci = cellInformation(m, c);
    reach *= ci.free_probability;
    miss_sum += ci.miss_information;
  }
  EXPECT_NEAR(b.no_hit, reach * miss_sum, 1e-9);
}

TEST(MutualInformation, MatchesBruteForceThreeClassesNoRest) {
  SemanticOctreeConfig c;
  c.num_classes = 3;
  c.top_k = 3;
  expectMatchesBruteForce(c);
}

TEST(MutualInformation, MatchesBruteForceWithTheRestBucket) {
  SemanticOctreeConfig c;
  c.num_classes = 3;
  c.top_k = 1;  // the second class of cells[2] lives in the rest
  expectMatchesBruteForce(c);
}

TEST(MutualInformation, MatchesBruteForceTwoClassesFiveCells) {
  SemanticOctreeConfig c;
  c.num_classes = 2;
  c.top_k = 2;
  const SemanticModel m = SemanticModel::fromConfig(c, "t");
  std::vector<CellBelief> cells = mixedCells(m);
  cells.insert(cells.begin(), cells[1]);
  const Brute b = bruteForce(m, cells);
  EXPECT_NEAR(rayInformation(m, cells), b.hits, 1e-9 + 1e-6 * b.hits);
}

TEST(MutualInformation, KlOfTheMapsOwnUpdate) {
  const SemanticModel m = SemanticModel::fromConfig({}, "t");
  const CellBelief prior = CellBelief::prior(m);
  CellBelief post = prior;
  applyHit(m, 3, post);
  EXPECT_NEAR(klDivergence(m, post, prior), kl(fullLogOdds(m, post), fullLogOdds(m, prior)), 1e-6);
  EXPECT_NEAR(klDivergence(m, prior, prior), 0.0, 1e-12);
}

// Long runs with random beliefs and widths: the geometric-series form equals the per-cell sum.
TEST(MutualInformation, RunLengthEncodingEqualsPerCell) {
  const SemanticModel m = SemanticModel::fromConfig({}, "t");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<RaySegment> segments;
    std::vector<CellBelief> cells;
    const int runs = 1 + static_cast<int>(rng() % 6);
    for (int r = 0; r < runs; ++r) {
      CellBelief c = CellBelief::prior(m);
      const int misses = static_cast<int>(rng() % 12);
      for (int i = 0; i < misses; ++i) applyMiss(m, c);
      if (rng() % 4 == 0) applyHit(m, static_cast<std::uint16_t>(rng() % 52), c);
      const int w = 1 + static_cast<int>(rng() % 40);
      segments.push_back({c, w, true});
      cells.insert(cells.end(), w, c);
    }
    const double per_cell = rayInformation(m, cells);
    EXPECT_NEAR(rayInformation(m, segments), per_cell, 1e-9 + 1e-9 * per_cell) << trial;
  }
}

}  // namespace
}  // namespace dsgx::ssmi
