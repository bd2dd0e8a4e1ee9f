// PlaceLocator tests. Oracle: the brute-force scan of place_queries.h (findNearestPlace,
// placeContaining) on random place sets built to tie: centres on a 0.5 m lattice (equal
// distances), duplicate centres under other ids, queries at centres, on lattice points, exactly
// on sphere boundaries and far outside the places' box.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_locator.h"
#include "dsgx/places/place_queries.h"

namespace dsgx::places {
namespace {

using dsg::NodeId;
using Eigen::Vector3d;

void addPlace(dsg::SceneGraph& g, std::uint64_t index, const Vector3d& p, double r) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = r;
  g.addNode(dsg::layout::kPlaceLayer, dsg::NodeSymbol('p', index), a);
}

std::optional<NodeId> idOf(const PlaceLocator::Place* q) {
  return q ? std::optional<NodeId>(q->id) : std::nullopt;
}

// One random place set and the queries to ask it.
struct RandomCase {
  dsg::SceneGraph graph;
  std::vector<Vector3d> queries;
};

RandomCase randomCase(std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto lattice = [&](double extent) { return 0.5 * std::floor(uniform(0.0, extent) / 0.5); };
  RandomCase c;
  const int n = 1 + static_cast<int>(rng() % 400);
  const double extent_xy = uniform(2.0, 25.0), extent_z = uniform(0.0, 3.0);
  std::vector<Vector3d> centres;
  std::set<std::uint64_t> used;
  for (int i = 0; i < n; ++i) {
    Vector3d p(lattice(extent_xy), lattice(extent_xy), lattice(extent_z + 0.01));
    if (!centres.empty() && rng() % 5 == 0) p = centres[rng() % centres.size()];  // duplicate
    std::uint64_t index = rng() % 100000;
    while (!used.insert(index).second) index = rng() % 100000;
    double r = rng() % 10 == 0 ? 0.0 : uniform(0.0, 2.5);
    Vector3d q;
    if (rng() % 4 == 0) {
      // A query exactly on this sphere's boundary: the radius is the scan's own distance.
      q = p + Vector3d(uniform(-2, 2), uniform(-2, 2), uniform(-1, 1));
      r = (p - q).norm();
      c.queries.push_back(q);
    }
    addPlace(c.graph, index, p, r);
    centres.push_back(p);
    if (rng() % 5 == 0 && used.insert(index + 1).second) {
      // A node of another layer between place ids: the locator's walk over the graph's nodes
      // must step past it.
      dsg::ObjectNodeAttributes o;
      o.position = p;
      c.graph.addNode(dsg::layout::kObjectLayer, dsg::NodeSymbol('p', index + 1), o);
    }
  }
  for (int i = 0; i < 300; ++i) {
    switch (rng() % 4) {
      case 0: c.queries.push_back(centres[rng() % centres.size()]); break;
      case 1: c.queries.emplace_back(lattice(extent_xy), lattice(extent_xy), lattice(extent_z + 0.01)); break;
      case 2: c.queries.emplace_back(uniform(-5, extent_xy + 5), uniform(-5, extent_xy + 5), uniform(-2, 5)); break;
      default: c.queries.emplace_back(uniform(-200, 200), uniform(-200, 200), uniform(-50, 50));
    }
  }
  return c;
}

TEST(PlaceLocatorTest, MatchesTheScanOnRandomPlaceSets) {
  std::size_t asked = 0, contained = 0;
  for (std::uint32_t seed = 0; seed < 60; ++seed) {
    const RandomCase c = randomCase(seed);
    NearestPlaceBatch batch(c.graph, c.queries.size());  // through its locator
    for (const Vector3d& q : c.queries) {
      const auto place = batch.nearest(q);
      ASSERT_EQ(place->id, NearestPlaceBatch(c.graph, 1).nearest(q)->id);  // through the scan
      ASSERT_EQ(place ? std::optional<NodeId>(place->id) : std::nullopt, findNearestPlace(c.graph, q));
      const auto& attrs = *c.graph.getNode(place->id).as<dsg::PlaceNodeAttributes>();
      ASSERT_EQ(place->position_m, attrs.position);
      ASSERT_EQ(place->radius_m, attrs.distance);
    }
    for (const double cell : {0.3, 1.0, 4.0}) {
      const PlaceLocator locator(c.graph, cell);
      for (const Vector3d& q : c.queries) {
        ASSERT_EQ(idOf(locator.nearest(q)), findNearestPlace(c.graph, q))
            << "seed " << seed << " cell " << cell << " at " << q.transpose();
        const auto inside = placeContaining(c.graph, q);
        ASSERT_EQ(idOf(locator.containing(q)), inside)
            << "seed " << seed << " cell " << cell << " at " << q.transpose();
        ++asked;
        contained += inside ? 1 : 0;
      }
    }
  }
  // Both branches of the rule are exercised.
  EXPECT_GT(asked, 50000u);
  EXPECT_GT(contained, asked / 10);
  EXPECT_LT(contained, asked - asked / 10);
}

TEST(PlaceLocatorTest, TiesGoToTheSmallerId) {
  dsg::SceneGraph g;
  addPlace(g, 7, {1, 0, 0}, 0.1);
  addPlace(g, 3, {-1, 0, 0}, 0.1);
  addPlace(g, 5, {0, 1, 0}, 2.0);
  addPlace(g, 4, {0, -1, 0}, 1.0);  // boundary: contains the origin at distance 1
  addPlace(g, 9, {0, -1, 0}, 1.0);  // the same sphere under a larger id
  const PlaceLocator locator(g);
  // The origin: 4, 5 and 9 contain it at distance 1; 4 is the smallest.
  EXPECT_EQ(locator.nearest({0, 0, 0})->id, NodeId(dsg::NodeSymbol('p', 4)));
  // Far to the left: nothing contains it; 3 is nearest.
  EXPECT_EQ(locator.nearest({-10, 0, 0})->id, NodeId(dsg::NodeSymbol('p', 3)));
  EXPECT_EQ(locator.containing({-10, 0, 0}), nullptr);
  // Right of 7's sphere, inside 5's: the containing sphere wins over the nearer centre.
  EXPECT_EQ(locator.nearest({1.15, 0.2, 0})->id, NodeId(dsg::NodeSymbol('p', 5)));
  EXPECT_EQ(locator.nearest({1.15, 0.2, 0})->position_m, Vector3d(0, 1, 0));
}

TEST(PlaceLocatorTest, SkipsOtherAttributesAndIsASnapshot) {
  dsg::SceneGraph g;
  EXPECT_EQ(PlaceLocator(g).nearest({0, 0, 0}), nullptr);
  EXPECT_FALSE(NearestPlaceBatch(g, 1).nearest({0, 0, 0}));  // the scan's answer
  EXPECT_FALSE(NearestPlaceBatch(g, 2).nearest({0, 0, 0}));  // the locator's
  dsg::SemanticNodeAttributes other;  // in the place layer but not a place: the scan skips it
  other.position = {0, 0, 0};
  g.addNode(dsg::layout::kPlaceLayer, dsg::NodeSymbol('p', 0), other);
  addPlace(g, 1, {5, 0, 0}, 0.5);
  const PlaceLocator locator(g);
  EXPECT_EQ(locator.size(), 1u);
  EXPECT_EQ(locator.nearest({0, 0, 0})->id, NodeId(dsg::NodeSymbol('p', 1)));
  addPlace(g, 2, {0.5, 0, 0}, 0.5);  // after the snapshot: not seen until rebuilt
  EXPECT_EQ(locator.nearest({0, 0, 0})->id, NodeId(dsg::NodeSymbol('p', 1)));
  EXPECT_EQ(PlaceLocator(g).nearest({0, 0, 0})->id, NodeId(dsg::NodeSymbol('p', 2)));
  EXPECT_THROW(PlaceLocator(g, 0.0), InputError);
}

TEST(PlaceLocatorTest, WideSparseSetsGrowTheCell) {
  dsg::SceneGraph g;
  addPlace(g, 0, {0, 0, 0}, 0.5);
  addPlace(g, 1, {1000, 1000, 100}, 0.5);
  const PlaceLocator locator(g, 0.1);
  EXPECT_GT(locator.cellSizeM(), 10.0);  // 8 cells a place (+64) at most, not 10^11 cells
  EXPECT_EQ(locator.nearest({900, 900, 90})->id, NodeId(dsg::NodeSymbol('p', 1)));
  EXPECT_EQ(locator.nearest({1, 1, 1})->id, NodeId(dsg::NodeSymbol('p', 0)));
}

}  // namespace
}  // namespace dsgx::places
