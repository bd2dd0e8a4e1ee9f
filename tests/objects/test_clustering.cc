// Euclidean clustering against a brute-force reference (all pairs, union by flooding).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "dsgx/objects/euclidean_clustering.h"

namespace dsgx::objects {
namespace {

using places::GlobalIndex;

std::vector<std::vector<GlobalIndex>> bruteForce(std::vector<GlobalIndex> v, double tol, double vs) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  std::vector<int> label(v.size(), -1);
  std::vector<std::vector<GlobalIndex>> out;
  for (std::size_t s = 0; s < v.size(); ++s) {
    if (label[s] >= 0) continue;
    const int l = static_cast<int>(out.size());
    out.emplace_back();
    std::vector<std::size_t> stack{s};
    label[s] = l;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      out.back().push_back(v[i]);
      for (std::size_t j = 0; j < v.size(); ++j) {
        if (label[j] >= 0) continue;
        const Eigen::Vector3d d = (v[i].vec() - v[j].vec()).cast<double>() * vs;
        if (d.norm() <= tol + 1e-9) label[j] = l, stack.push_back(j);
      }
    }
    std::sort(out.back().begin(), out.back().end());
  }
  return out;  // ordered by smallest member since seeds go in sorted order
}

TEST(EuclideanClustering, OffsetsMatchTheTolerance) {
  EXPECT_EQ(neighbourOffsets(0.10, 0.10).size(), 6u);   // faces
  EXPECT_EQ(neighbourOffsets(0.15, 0.10).size(), 18u);  // + edges
  EXPECT_EQ(neighbourOffsets(0.18, 0.10).size(), 26u);  // + corners
  EXPECT_EQ(neighbourOffsets(0.20, 0.10).size(), 32u);  // + two along an axis
  EXPECT_EQ(neighbourOffsets(0.05, 0.10).size(), 0u);
}

TEST(EuclideanClustering, MatchesBruteForceOnRandomSets) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 12; ++trial) {
    std::uniform_int_distribution<int> coord(-6, 6);
    std::vector<GlobalIndex> v;
    const int n = 40 + 20 * trial;
    for (int i = 0; i < n; ++i) v.emplace_back(coord(rng), coord(rng), coord(rng) / 2);
    for (double tol : {0.1, 0.15, 0.18, 0.25}) {
      const auto expected = bruteForce(v, tol, 0.1);
      EXPECT_EQ(euclideanClusters(v, tol, 0.1), expected) << "trial " << trial << " tol " << tol;
    }
  }
}

TEST(EuclideanClustering, DoesNotDependOnInputOrder) {
  std::vector<GlobalIndex> v;
  for (int i = 0; i < 5; ++i) v.emplace_back(i, 0, 0);          // a line
  for (int i = 0; i < 3; ++i) v.emplace_back(10, i, 0);         // another
  v.emplace_back(2, 0, 0);                                       // duplicate
  auto shuffled = v;
  std::mt19937_64 rng(3);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const auto a = euclideanClusters(v, 0.1, 0.1);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].size(), 5u);
  EXPECT_EQ(a[1].size(), 3u);
  EXPECT_EQ(euclideanClusters(shuffled, 0.1, 0.1), a);
}

}  // namespace
}  // namespace dsgx::objects
