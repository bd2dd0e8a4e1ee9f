// Paths: the places graph (Dijkstra / A* against Floyd-Warshall, clearance filter, incremental
// cache against a fresh graph), ESDF clearance, and the Navigator in both modes on an analytic
// room with a partition (clearance kept, unreachable reported, determinism).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dsgx/mesh/ground_truth.h"
#include "dsgx/planner/navigator.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/traversability.h"
#include "navigation_fixtures.h"

namespace dsgx::planner {
namespace {

using testing::AnalyticRoom;
using testing::gridPlaces;
using testing::horizontalClearance;

constexpr double kInf = std::numeric_limits<double>::infinity();

// All-pairs reference over the same traversable edges.
std::map<std::pair<dsg::NodeId, dsg::NodeId>, double> floydWarshall(const dsg::SceneGraph& g,
                                                                    double robot_radius) {
  const auto ids = g.nodeIds(dsg::layout::kPlaceLayer);
  const std::size_t n = ids.size();
  std::vector<double> d(n * n, kInf);
  std::map<dsg::NodeId, std::size_t> idx;
  for (std::size_t i = 0; i < n; ++i) idx[ids[i]] = i, d[i * n + i] = 0.0;
  for (const auto& key : g.intraLayerEdges(dsg::layout::kPlaceLayer)) {
    const auto& e = g.getEdge(key.lo, key.hi);
    if (e.attributes.weight < robot_radius) continue;
    const double len = (g.getNode(key.lo).attributes().position.head<2>() -
                        g.getNode(key.hi).attributes().position.head<2>())
                           .norm();
    const std::size_t a = idx[key.lo], b = idx[key.hi];
    d[a * n + b] = d[b * n + a] = std::min(d[a * n + b], len);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  std::map<std::pair<dsg::NodeId, dsg::NodeId>, double> out;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) out[{ids[i], ids[j]}] = d[i * n + j];
  return out;
}

void expectMatchesReference(PlaceGraphPaths& paths, const dsg::SceneGraph& g, double radius) {
  for (const auto& [ab, ref] : floydWarshall(g, radius)) {
    const auto d = paths.distance(ab.first, ab.second);
    if (ref == kInf) {
      EXPECT_FALSE(d.has_value());
    } else {
      ASSERT_TRUE(d.has_value());
      EXPECT_NEAR(*d, ref, 1e-9);
    }
  }
}

TEST(PlaceGraphPaths, DijkstraAndAStarMatchFloydWarshall) {
  const dsg::SceneGraph g = gridPlaces(true);
  PlaceGraphPaths paths(PlaceGraphConfig{});
  paths.update(g);
  EXPECT_GT(paths.stats().places, 50u);
  expectMatchesReference(paths, g, 0.2);
  const auto ids = g.nodeIds(dsg::layout::kPlaceLayer);
  for (std::size_t i = 0; i < ids.size(); i += 7)
    for (std::size_t j = 0; j < ids.size(); j += 5) {
      const auto a = paths.aStar(ids[i], ids[j]);
      const auto d = paths.distance(ids[i], ids[j]);
      ASSERT_EQ(a.has_value(), d.has_value());
      if (!a) continue;
      EXPECT_NEAR(a->length_m, *d, 1e-9);
      EXPECT_EQ(a->nodes.front(), ids[i]);
      EXPECT_EQ(a->nodes.back(), ids[j]);
    }
}

TEST(PlaceGraphPaths, EdgesBelowTheRobotRadiusAreNotTraversable) {
  dsg::SceneGraph g;
  testing::addPlace(g, testing::placeId(0), {0, 0, 1}, 0.5);
  testing::addPlace(g, testing::placeId(1), {1, 0, 1}, 0.5);
  testing::addPlace(g, testing::placeId(2), {1, 1, 1}, 0.5);
  testing::addPlaceEdge(g, testing::placeId(0), testing::placeId(1), 0.15);  // too narrow
  testing::addPlaceEdge(g, testing::placeId(0), testing::placeId(2), 0.4);
  testing::addPlaceEdge(g, testing::placeId(2), testing::placeId(1), 0.4);
  PlaceGraphPaths paths(PlaceGraphConfig{});
  paths.update(g);
  const auto p = paths.path(testing::placeId(0), testing::placeId(1));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->nodes.size(), 3u);
  EXPECT_NEAR(p->length_m, std::sqrt(2.0) + 1.0, 1e-12);
  g.removeEdge(testing::placeId(2), testing::placeId(1));
  paths.update(g);
  EXPECT_FALSE(paths.distance(testing::placeId(0), testing::placeId(1)));
}

TEST(PlaceGraphPaths, IncrementalCacheEqualsAFreshGraph) {
  dsg::SceneGraph g = gridPlaces(true);
  PlaceGraphPaths cached(PlaceGraphConfig{});
  cached.update(g);
  const auto ids = g.nodeIds(dsg::layout::kPlaceLayer);
  for (dsg::NodeId id : ids) cached.distance(id, ids.front());  // fill every tree
  const std::size_t computed = cached.stats().trees_computed;

  // A change that shortens nothing and removes no tree edge keeps every tree.
  testing::addPlace(g, testing::placeId(999), {5.8, 3.8, 1.0}, 0.2);
  EXPECT_EQ(cached.update(g), 0u);
  expectMatchesReference(cached, g, 0.2);
  EXPECT_EQ(cached.stats().trees_computed, computed + 1);  // only the new place's own tree

  std::mt19937_64 rng(3);
  std::size_t dropped = 0;
  for (int round = 0; round < 6; ++round) {
    auto edges = g.intraLayerEdges(dsg::layout::kPlaceLayer);
    for (int k = 0; k < 4; ++k) {  // remove, narrow, add or move
      const dsg::EdgeKey e = edges[rng() % edges.size()];
      if (!g.hasEdge(e.lo, e.hi)) continue;
      switch (rng() % 4) {
        case 0: g.removeEdge(e.lo, e.hi); break;
        case 1: {
          dsg::EdgeAttributes a = g.getEdge(e.lo, e.hi).attributes;
          a.weight = 0.1;
          g.removeEdge(e.lo, e.hi);
          g.addEdge(e.lo, e.hi, a);
          break;
        }
        case 2: {
          const dsg::NodeId a = ids[rng() % ids.size()], b = ids[rng() % ids.size()];
          if (a != b && g.hasNode(a) && g.hasNode(b) && !g.hasEdge(a, b)) testing::addPlaceEdge(g, a, b, 0.5);
          break;
        }
        default: {
          if (auto* n = g.findNode(e.lo)) n->attributes().position.x() += 0.2;
          break;
        }
      }
    }
    dropped += cached.update(g);
    PlaceGraphPaths fresh(PlaceGraphConfig{});
    fresh.update(g);
    for (std::size_t i = 0; i < ids.size(); i += 3)
      for (std::size_t j = 0; j < ids.size(); j += 4) {
        const auto a = cached.distance(ids[i], ids[j]);
        const auto b = fresh.distance(ids[i], ids[j]);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (a) {
          ASSERT_NEAR(*a, *b, 1e-9);
        }
      }
  }
  EXPECT_GT(dropped, 0u);
  EXPECT_GT(cached.stats().trees_reused, 0u);
}

TEST(PlaceGraphPaths, AttachAndTourProblem) {
  const dsg::SceneGraph g = gridPlaces(true);
  PlaceGraphPaths paths(PlaceGraphConfig{});
  paths.update(g);
  EXPECT_TRUE(paths.attach({1.1, 1.2}).has_value());
  EXPECT_TRUE(paths.inFreeSpace({1.1, 1.2}));
  EXPECT_FALSE(paths.attach({30.0, 30.0}).has_value());
  // Two viewpoints on either side of the partition: the leg must go around it (> 1 m straight).
  Pose2 robot{{1.0, 1.0}, 0.0};
  std::vector<Viewpoint> vps{{{{5.0, 1.0}, M_PI}, 1, 2.0}, {{{1.5, 1.0}, 0.0}, 2, 1.0}};
  const TspProblem p = tourProblem(paths, robot, vps, 0.0);
  ASSERT_EQ(p.cost.rows(), 3);
  EXPECT_GT(p.cost(0, 1), 5.5);  // around the partition
  EXPECT_NEAR(p.cost(0, 2), 0.5, 1e-9);  // both inside one sphere: straight
  EXPECT_DOUBLE_EQ(p.utility[1], 2.0);
}

// The grid-indexed point queries against a scan of every place (ties and far points included),
// before and after places move, vanish and appear.
TEST(PlaceGraphPaths, GridQueriesEqualAScanOfEveryPlace) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-2.0, 14.0), radius(0.0, 2.5);
  dsg::SceneGraph g;
  for (std::size_t i = 0; i < 300; ++i) {
    // Every 10th place on a 0.5 m lattice with radius 0.5: equal distances, ties by slot.
    const bool lattice = i % 10 == 0;
    const Eigen::Vector3d p = lattice ? Eigen::Vector3d(0.5 * (i % 7), 0.5 * (i % 5), 1.0)
                                      : Eigen::Vector3d(coord(rng), coord(rng), 1.0);
    testing::addPlace(g, testing::placeId(i), p, lattice ? 0.5 : radius(rng));
  }
  PlaceGraphConfig config;
  config.max_attach_distance_m = 1.5;
  PlaceGraphPaths paths(config);
  std::uniform_real_distribution<double> query(-8.0, 20.0);
  std::size_t inside = 0, attached = 0;
  for (int round = 0; round < 3; ++round) {
    paths.update(g);
    for (int q = 0; q < 3000; ++q) {
      const Eigen::Vector2d xy = q % 5 == 0 ? Eigen::Vector2d(0.25 * (q % 9), 0.25 * (q % 11))
                                            : Eigen::Vector2d(query(rng), query(rng));
      const dsg::NodeId exclude = q % 3 == 0 ? testing::placeId(static_cast<std::size_t>(q) % 300) : 0;
      ASSERT_EQ(paths.attach(xy), paths.scanAttach(xy)) << xy.transpose();
      ASSERT_EQ(paths.inFreeSpace(xy, exclude), paths.scanInFreeSpace(xy, exclude)) << xy.transpose();
      ASSERT_EQ(paths.freeSpaceGap(xy), paths.scanFreeSpaceGap(xy)) << xy.transpose();
      inside += paths.scanInFreeSpace(xy) ? 1 : 0;
      attached += paths.scanAttach(xy) ? 1 : 0;
    }
    for (std::size_t i = round; i < 300; i += 4) {  // move, remove, add
      if (i % 3 == 0) {
        g.removeNode(testing::placeId(i));
      } else if (auto* n = g.findNode(testing::placeId(i))) {
        n->attributes().position.x() += 3.0;
      }
      testing::addPlace(g, testing::placeId(1000 + i + 300 * static_cast<std::size_t>(round)),
                        {coord(rng), coord(rng), 1.0}, radius(rng));
    }
  }
  EXPECT_GT(inside, 1000u);            // the queries meet both answers
  EXPECT_GT(attached, inside + 500u);  // and the attach distance matters
  EXPECT_LT(attached, 9000u);
  PlaceGraphPaths empty(config);
  EXPECT_EQ(empty.freeSpaceGap({0, 0}), kInf);
  EXPECT_FALSE(empty.attach({0, 0}));
}

TEST(EsdfClearance, MatchesTheAnalyticRoom) {
  const AnalyticRoom room(true);
  const EsdfClearance clear(room.esdf->layer(), ClearanceConfig{});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0.05, 5.95), uy(0.05, 3.95);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double truth = horizontalClearance(p, true);
    if (std::abs(truth - 0.25) < 0.12) continue;  // within a voxel of the threshold
    EXPECT_EQ(clear.isFree(p, 0.0), truth > 0.25) << p.transpose() << " truth " << truth;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_FALSE(clear.isFree({20.0, 20.0}, 0.0));  // unknown space is never free
}

struct NavFixture : ::testing::Test {
  AnalyticRoom room{true};
  dsg::SceneGraph graph = gridPlaces(true);
  PlaceGraphPaths paths{PlaceGraphConfig{}};
  EsdfClearance clear{room.esdf->layer(), ClearanceConfig{}};
  NavigationMaps maps;
  void SetUp() override {
    paths.update(graph);
    maps.places = &paths;
    maps.clearance = &clear;
  }
};

TEST_F(NavFixture, MapModeGoesAroundThePartitionWithClearance) {
  Navigator nav(NavigationConfig{});
  const Eigen::Vector2d from(1.0, 1.0), to(5.0, 1.0);
  const NavigationResult r = nav.plan(from, to, maps);
  ASSERT_TRUE(r.ok()) << r.message;
  // The straight line is blocked: the path comes from the places corridor (shortcut) or, when
  // a leg of it is not clear, from RRT-Connect.
  EXPECT_GT(r.waypoints.size(), 2u);
  EXPECT_EQ(r.waypoints.front(), from);
  EXPECT_EQ(r.waypoints.back(), to);
  // Lower bound: around the partition's corners inflated by the radius (0.20 m; margin 0).
  const Eigen::Vector2d c1(2.30, 3.00), c2(3.70, 3.00);
  const double bound = (c1 - from).norm() + (c2 - c1).norm() + (to - c2).norm();
  EXPECT_GE(r.length_m, bound - 0.15);
  EXPECT_LE(r.length_m, 1.35 * bound);
  double min_clearance = kInf;
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    for (int k = 0; k <= 50; ++k)
      min_clearance = std::min(
          min_clearance, horizontalClearance(r.waypoints[i] + (r.waypoints[i + 1] - r.waypoints[i]) * (k / 50.0), true));
  EXPECT_GE(min_clearance, 0.20 - 0.1);  // the ESDF's voxel resolution
  std::printf("around the partition: %.2f m (bound %.2f m), %zu waypoints, min clearance %.3f m\n",
              r.length_m, bound, r.waypoints.size(), min_clearance);
}

TEST_F(NavFixture, StraightSegmentWhenFree) {
  Navigator nav(NavigationConfig{});
  const NavigationResult r = nav.plan({1.0, 3.5}, {5.0, 3.5}, maps);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.used_sampling);
  EXPECT_EQ(r.waypoints.size(), 2u);
  EXPECT_NEAR(r.length_m, 4.0, 1e-12);
}

// A start 0.1 m from two walls (clearance 0.25 m needed): the path escapes along a straight
// line that only moves away from the walls, to a clear point, then goes on as usual.
TEST_F(NavFixture, StartTooCloseToAWallEscapes) {
  Navigator nav(NavigationConfig{});
  const Eigen::Vector2d start(0.1, 0.1);
  const NavigationResult r = nav.plan(start, {1.0, 1.0}, maps);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.waypoints.size(), 2u);
  EXPECT_EQ(r.waypoints.front(), start);
  const Eigen::Vector2d escape = r.waypoints[1];
  EXPECT_LE((escape - start).norm(), NavigationConfig{}.start_escape_radius_m + 1e-9);
  EXPECT_TRUE(clear.isFree(escape, 0.0) || clear.isFreeOrUnknown(escape, 0.0));
  for (int k = 1; k <= 20; ++k)  // never closer to the walls than the start (0.1 m), less a voxel
    EXPECT_GE(horizontalClearance(start + (escape - start) * (k / 20.0), true), 0.1 - 0.05);
  EXPECT_NE(r.message.find("escape"), std::string::npos) << r.message;
  EXPECT_NEAR(r.length_m, polylineLength(r.waypoints), 1e-9);
}

TEST_F(NavFixture, DeterministicForASeed) {
  Navigator nav(NavigationConfig{});
  const NavigationResult a = nav.plan({1.0, 1.0}, {5.0, 0.8}, maps);
  const NavigationResult other = nav.plan({0.8, 0.6}, {4.5, 1.5}, maps);  // OMPL used in between
  const NavigationResult b = nav.plan({1.0, 1.0}, {5.0, 0.8}, maps);
  ASSERT_TRUE(a.ok() && b.ok() && other.ok());
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
}

TEST_F(NavFixture, UnreachableIsAStatus) {
  Navigator nav(NavigationConfig{});
  EXPECT_EQ(nav.plan({1.0, 1.0}, {3.0, 1.0}, maps).status, NavigationStatus::kGoalNotFree);
  // Inside the partition (3.0, 1.0): the nearest clear point is 0.75 m away, beyond the escape.
  EXPECT_EQ(nav.plan({3.0, 1.0}, {1.0, 1.0}, maps).status, NavigationStatus::kStartNotFree);
  NavigationConfig no_escape;
  no_escape.start_escape_radius_m = 0.0;
  EXPECT_EQ(Navigator(no_escape).plan({0.1, 0.1}, {1.0, 1.0}, maps).status,
            NavigationStatus::kStartNotFree);
  // Cut the places graph at x = 4: the far side is observed free space but not reachable.
  dsg::SceneGraph cut = graph;
  for (const auto& key : graph.intraLayerEdges(dsg::layout::kPlaceLayer)) {
    const double xa = graph.getNode(key.lo).attributes().position.x();
    const double xb = graph.getNode(key.hi).attributes().position.x();
    if ((xa < 4.25) != (xb < 4.25)) cut.removeEdge(key.lo, key.hi);
  }
  PlaceGraphPaths cut_paths{PlaceGraphConfig{}};
  cut_paths.update(cut);
  NavigationMaps cut_maps = maps;
  cut_maps.places = &cut_paths;
  const NavigationResult r = nav.plan({1.0, 1.0}, {5.0, 1.0}, cut_maps);
  EXPECT_EQ(r.status, NavigationStatus::kNoPlacePath);
  EXPECT_TRUE(r.waypoints.empty());
}

// A stale place edge across the partition (as if the graph had linked the two sides before the
// partition was observed): A* takes it, the corridor along it has no way around the partition
// for RRT-Connect, and the navigator plans again without the edge whose line is blocked.
TEST_F(NavFixture, BlockedPlaceEdgeIsLeftOutAndTheCorridorPlannedAgain) {
  auto placeAt = [this](const Eigen::Vector2d& xy) {
    for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer))
      if ((graph.getNode(id).attributes().position.head<2>() - xy).norm() < 1e-9) return id;
    ADD_FAILURE() << "no place at " << xy.transpose();
    return dsg::NodeId{0};
  };
  const dsg::NodeId west = placeAt({2.0, 1.0}), east = placeAt({4.0, 1.0});
  testing::addPlaceEdge(graph, west, east, 0.5);
  paths.update(graph);
  const Eigen::Vector2d from(1.0, 1.0), to(5.0, 1.0);
  NavigationConfig once;
  once.max_corridor_reroutes = 0;
  const NavigationResult stale = Navigator(once).plan(from, to, maps);
  EXPECT_EQ(stale.status, NavigationStatus::kNoMotionPlan) << stale.message;
  EXPECT_NE(stale.message.find("OMPL found no path"), std::string::npos) << stale.message;
  const NavigationResult r = Navigator(NavigationConfig{}).plan(from, to, maps);
  ASSERT_TRUE(r.ok()) << r.message;
  for (std::size_t i = 0; i + 1 < r.corridor.size(); ++i)
    EXPECT_FALSE((r.corridor[i] == west && r.corridor[i + 1] == east) ||
                 (r.corridor[i] == east && r.corridor[i + 1] == west));
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    for (int k = 0; k <= 50; ++k)
      EXPECT_GE(horizontalClearance(r.waypoints[i] + (r.waypoints[i + 1] - r.waypoints[i]) * (k / 50.0), true),
                0.20 - 0.1);
  // Around the partition's top (y = 2.8 + the robot's radius), not through it.
  double top = 0.0;
  for (const Eigen::Vector2d& w : r.waypoints) top = std::max(top, w.y());
  EXPECT_GT(top, 2.8);
}

TEST_F(NavFixture, WholePathIsCheckedAgainstThePlacesLayer) {
  // Two places far apart joined by one edge: the straight segment is free in the ESDF but
  // crosses space no place covers.
  dsg::SceneGraph sparse;
  testing::addPlace(sparse, testing::placeId(0), {1.0, 3.4, 1.0}, 0.5);
  testing::addPlace(sparse, testing::placeId(1), {5.0, 3.4, 1.0}, 0.5);
  testing::addPlaceEdge(sparse, testing::placeId(0), testing::placeId(1), 0.5);
  PlaceGraphPaths sparse_paths{PlaceGraphConfig{}};
  sparse_paths.update(sparse);
  NavigationMaps m = maps;
  m.places = &sparse_paths;
  Navigator nav(NavigationConfig{});
  EXPECT_EQ(nav.plan({1.0, 3.4}, {5.0, 3.4}, m).status, NavigationStatus::kNotTraversable);
  NavigationConfig unchecked;
  unchecked.check_places_layer = false;
  EXPECT_TRUE(Navigator(unchecked).plan({1.0, 3.4}, {5.0, 3.4}, m).ok());
}

TEST(Navigator, GroundTruthModeFollowsTheFootprint) {
  mesh::GroundTruth gt;
  auto& fp = gt.footprint;
  fp.resolution_m = 0.05;
  fp.width = 120;
  fp.height = 80;
  fp.cells.assign(static_cast<std::size_t>(fp.width * fp.height), 0);
  for (int y = 0; y < fp.height; ++y)
    for (int x = 0; x < fp.width; ++x) {
      const Eigen::Vector2d c((x + 0.5) * 0.05, (y + 0.5) * 0.05);
      fp.cells[static_cast<std::size_t>(y * fp.width + x)] = horizontalClearance(c, true) >= 0.2;
    }
  NavigationConfig config;
  config.mode = "ground_truth";
  Navigator nav(config);
  NavigationMaps maps;
  maps.ground_truth = &gt;
  const NavigationResult r = nav.plan({1.0, 1.0}, {5.0, 1.0}, maps);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.length_m, 6.0);
  for (const auto& w : r.waypoints) EXPECT_TRUE(fp.navigable(w)) << w.transpose();
  EXPECT_EQ(nav.plan({1.0, 1.0}, {3.0, 1.0}, maps).status, NavigationStatus::kNoFootprintPath);
  EXPECT_EQ(nav.plan({1.0, 1.0}, {5.0, 1.0}, NavigationMaps{}).status,
            NavigationStatus::kNoFootprintPath);
}

TEST(Navigator, BadConfigNamesTheKey) {
  NavigationConfig c;
  c.mode = "teleport";
  try {
    Navigator nav(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("navigation.mode"), std::string::npos);
  }
}

}  // namespace
}  // namespace dsgx::planner
