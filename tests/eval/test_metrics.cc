// Every metric on hand-made DSGs and ground truth whose answers are known.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include <unistd.h>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/eval/metrics.h"
#include "eval_fixtures.h"

namespace dsgx::eval {
namespace {

using namespace dsgx::eval::testing;

// GT: A kitchen [0,4]x[0,4] (1), B bedroom [4,8]x[0,4] (2), C uncounted (3), D bathroom
// [0,4]x[4,8] (4), E office [4,8]x[4,8] (5). Passable A-B, A-D, B-E; B-C (uncounted) and D-E
// (impassable) are not GT edges.
mesh::GroundTruth fiveRooms() {
  mesh::GroundTruth gt;
  gt.rooms = {boxRoom(1, "kitchen", 0, 0, 4, 4), boxRoom(2, "bedroom", 4, 0, 8, 4),
              boxRoom(3, "garden", 8, 0, 10, 4, false), boxRoom(4, "bathroom", 0, 4, 4, 8),
              boxRoom(5, "office", 4, 4, 8, 8)};
  gt.adjacency = {adjacency(1, 2), adjacency(1, 4), adjacency(2, 5), adjacency(2, 3),
                  adjacency(4, 5, false)};
  return gt;
}

// Observed: A 0.8, B exactly 0.5 (explored), D 0.9, E 0.1 (not explored).
ObservedFloor observedABD() {
  ObservedFloor f;
  f.fraction_by_room = {{1, 0.8}, {2, 0.5}, {4, 0.9}, {5, 0.1}};
  return f;
}

// Places of radius 0.5 m at height 1 m over the (x, y) points, ids n, n + 1, ...; advances n.
std::vector<std::size_t> addPlacesAt(dsg::SceneGraph& g, std::size_t& n,
                                     const std::vector<Eigen::Vector2d>& xy) {
  std::vector<std::size_t> ids;
  for (const auto& p : xy) {
    addPlace(g, n, {p.x(), p.y(), 1.0}, 0.5);
    ids.push_back(n++);
  }
  return ids;
}

// R0: 4 places in A ("kitchen"); R1: 3 in B + 1 in A ("living_room", wrong label); R2: 2 in
// A + 2 in B (straddles: 50 % in each, loses both to R0/R1); R3: 3 in D ("Bathroom"); R4: no
// places. Edges R0-R1 (A-B, true), R1-R3 (B-D, false), R0-R2 (unmatched end: not judged).
dsg::SceneGraph roomGraph() {
  dsg::SceneGraph g;
  std::size_t n = 0;
  auto places = [&](const std::vector<Eigen::Vector2d>& xy) { return addPlacesAt(g, n, xy); };
  addRoom(g, 0, "kitchen", places({{1, 1}, {2, 1}, {1, 2}, {2, 2}}));
  addRoom(g, 1, "living_room", places({{5, 1}, {6, 1}, {5, 2}, {3, 3}}));
  addRoom(g, 2, "kitchen", places({{3, 1}, {3, 2}, {5, 3}, {6, 3}}));
  addRoom(g, 3, "Bathroom", places({{1, 5}, {2, 5}, {3, 6}}));
  addRoom(g, 4, "office", {});
  g.addEdge(roomId(0), roomId(1));
  g.addEdge(roomId(1), roomId(3));
  g.addEdge(roomId(0), roomId(2));
  return g;
}

TEST(RoomMetrics, StraddlingRoomWrongLabelAndEdges) {
  const RoomMetrics m = evaluateRooms(roomGraph(), fiveRooms(), observedABD(), EvalConfig{});
  EXPECT_EQ(m.count, 5u);
  EXPECT_EQ(m.gt_count, 4u);  // C is not counted
  EXPECT_EQ(m.explored_gt_count, 3u);
  EXPECT_EQ(m.matched, 3u);                 // R0-A, R1-B, R3-D
  EXPECT_DOUBLE_EQ(m.precision, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.coverage, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);          // A, B, D explored and matched
  EXPECT_DOUBLE_EQ(m.label_accuracy, 2.0 / 3.0);
  EXPECT_EQ(m.edges, 3u);
  EXPECT_EQ(m.gt_edges, 3u);                // A-B, A-D, B-E
  EXPECT_DOUBLE_EQ(m.connectivity_precision, 0.5);  // R0-R1 right, R1-R3 wrong
  EXPECT_DOUBLE_EQ(m.connectivity_recall, 0.5);     // explored GT edges A-B (found), A-D
}

// A DSG room in the uncounted garden C is neither right nor wrong: it leaves precision's
// denominator. One with a quarter of its places in the garden and its majority in bedroom B,
// which only one DSG room can match, still counts against precision when unmatched.
TEST(RoomMetrics, RoomsInUncountedRoomsAreNeutral) {
  dsg::SceneGraph g = roomGraph();
  std::size_t n = 100;
  auto places = [&](const std::vector<Eigen::Vector2d>& xy) { return addPlacesAt(g, n, xy); };
  addRoom(g, 5, "terrace", places({{9, 1}, {9, 2}, {9, 3}}));       // all in C
  addRoom(g, 6, "storage", places({{7.5, 1}, {8.5, 1}, {7.5, 2}, {7.5, 3}}));  // 3 of 4 in B
  const RoomMetrics m = evaluateRooms(g, fiveRooms(), observedABD(), EvalConfig{});
  EXPECT_EQ(m.count, 7u);
  EXPECT_EQ(m.matched, 3u);       // R1 and R6 tie for B; one of them stays unmatched
  EXPECT_EQ(m.in_uncounted, 1u);  // R5 only
  EXPECT_DOUBLE_EQ(m.precision, 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.coverage, 3.0 / 4.0);
}

TEST(RoomMetrics, ThresholdsAndExploredRegion) {
  // B observed just under half: out of the explored region, so recall = 2 / 2.
  ObservedFloor f = observedABD();
  f.fraction_by_room[2] = 0.499;
  const RoomMetrics m = evaluateRooms(roomGraph(), fiveRooms(), f, EvalConfig{});
  EXPECT_EQ(m.explored_gt_count, 2u);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.connectivity_recall, 0.0);  // only A-D is between explored rooms
  // Demanding 80 % of a room's places: R1 (75 % in B) no longer matches.
  EvalConfig strict;
  strict.room_match_min_fraction = 0.8;
  const RoomMetrics s = evaluateRooms(roomGraph(), fiveRooms(), observedABD(), strict);
  EXPECT_EQ(s.matched, 2u);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.label_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.connectivity_precision, 0.0);  // no edge between two matched rooms
  // The straddling room alone takes one of its two rooms.
  dsg::SceneGraph g;
  for (std::size_t i = 0; i < 4; ++i) addPlace(g, i, {i < 2 ? 3.0 : 5.0, 1.0 + i % 2, 1.0}, 0.5);
  addRoom(g, 0, "kitchen", {0, 1, 2, 3});
  EXPECT_EQ(evaluateRooms(g, fiveRooms(), observedABD(), EvalConfig{}).matched, 1u);
}

// Counted rooms joined only through uncounted ones (a hall, two corridors in a row) are GT
// neighbours: A -H- B and B -H2-H3- C; an impassable door (C-D) and a dead-end uncounted
// garden (G off A) add nothing. A DSG that absorbed the halls joins A-B and B-C.
TEST(RoomMetrics, EdgesThroughUncountedRooms) {
  mesh::GroundTruth gt;
  gt.rooms = {boxRoom(1, "kitchen", 0, 0, 4, 4),   boxRoom(2, "hall", 4, 0, 6, 4, false),
              boxRoom(3, "bedroom", 6, 0, 10, 4),  boxRoom(4, "corridor", 10, 0, 11, 4, false),
              boxRoom(5, "corridor", 11, 0, 12, 4, false), boxRoom(6, "office", 12, 0, 16, 4),
              boxRoom(7, "bathroom", 16, 0, 20, 4), boxRoom(8, "garden", 0, -4, 4, 0, false)};
  gt.adjacency = {adjacency(1, 2), adjacency(2, 3), adjacency(3, 4), adjacency(4, 5),
                  adjacency(5, 6), adjacency(6, 7, false), adjacency(1, 8)};
  ObservedFloor f;
  f.fraction_by_room = {{1, 1.0}, {3, 1.0}, {6, 1.0}, {7, 1.0}};
  dsg::SceneGraph g;
  std::size_t n = 0;
  auto places = [&](double x0) {
    std::vector<std::size_t> ids;
    for (int k = 0; k < 3; ++k) addPlace(g, n, {x0 + 1.0 + k, 2.0, 1.0}, 0.5), ids.push_back(n++);
    return ids;
  };
  addRoom(g, 0, "kitchen", places(0));
  addRoom(g, 1, "bedroom", places(6));
  addRoom(g, 2, "office", places(12));
  addRoom(g, 3, "bathroom", places(16));
  g.addEdge(roomId(0), roomId(1));  // through the hall: right
  g.addEdge(roomId(1), roomId(2));  // through two corridors: right
  g.addEdge(roomId(2), roomId(3));  // through a closed door: wrong
  g.addEdge(roomId(0), roomId(2));  // not neighbours: wrong
  const RoomMetrics m = evaluateRooms(g, gt, f, EvalConfig{});
  EXPECT_EQ(m.matched, 4u);
  EXPECT_EQ(m.gt_edges, 2u);  // A-B, B-C
  EXPECT_DOUBLE_EQ(m.connectivity_precision, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.connectivity_recall, 1.0);
}

TEST(RoomMetrics, EmptyGraphGivesZeros) {
  const RoomMetrics m = evaluateRooms(dsg::SceneGraph{}, fiveRooms(), ObservedFloor{}, EvalConfig{});
  EXPECT_EQ(m.count, 0u);
  EXPECT_EQ(m.explored_gt_count, 0u);
  EXPECT_EQ(m.precision, 0.0);
  EXPECT_EQ(m.coverage, 0.0);
  EXPECT_EQ(m.recall, 0.0);
}

// Components: a chain of 10, a chain of 6, a chain of 5, two isolated places (23 places, 18
// edges). Places 21 and 22 stand outside every counted room and off the footprint.
dsg::SceneGraph componentGraph() {
  dsg::SceneGraph g;
  std::size_t n = 0;
  auto chain = [&](std::size_t len, double y) {
    for (std::size_t k = 0; k < len; ++k, ++n) {
      addPlace(g, n, {0.3 + 0.35 * k, y, 1.0}, 0.3);
      if (k) addPlaceEdge(g, n - 1, n);
    }
  };
  chain(10, 0.5);
  chain(6, 1.5);
  chain(5, 2.5);
  addPlace(g, n++, {9.0, 9.0, 1.0}, 0.3);  // outside (no room, no footprint)
  addPlace(g, n++, {9.0, 1.0, 1.0}, 0.3);  // in the uncounted garden: outside
  // A frontier placeholder is not a place of the graph.
  dsg::PlaceNodeAttributes frontier;
  frontier.real_place = false;
  g.addNode(dsg::layout::kPlaceLayer, placeId(100), frontier);
  g.addEdge(placeId(100), placeId(0));
  return g;
}

TEST(PlaceMetrics, ComponentsDegreeOutside) {
  mesh::GroundTruth gt = fiveRooms();
  const PlaceMetrics m = evaluatePlaces(componentGraph(), gt, EvalConfig{});
  EXPECT_EQ(m.count, 23u);
  EXPECT_EQ(m.edges, 18u);
  EXPECT_DOUBLE_EQ(m.avg_degree, 36.0 / 23.0);
  EXPECT_EQ(m.components, 5u);
  EXPECT_DOUBLE_EQ(m.disconnected_fraction, 13.0 / 23.0);
  EXPECT_EQ(m.clusters_gt5, 1u);  // the 6-chain; the 5-chain is not more than 5
  EXPECT_DOUBLE_EQ(m.outside_fraction, 2.0 / 23.0);
  // On the footprint counts as inside even where no counted room is.
  gt.footprint = emptyFootprint(10, 10);
  markFootprint(gt.footprint, 8.5, 0.5, 9.5, 1.5);
  EXPECT_DOUBLE_EQ(evaluatePlaces(componentGraph(), gt, EvalConfig{}).outside_fraction, 1.0 / 23.0);
}

// A strip [0,4]x[0,1] navigable except the gap [1.5, 2.5); left places at x = 0.25, 0.75,
// 1.25 and right ones at 2.75, 3.25, 3.75 (y 0.5, radius 0.6: each side's spheres cover its
// part of the strip and nothing of the other's), chained within a side, no edge across.
struct GapScene {
  mesh::GroundTruth gt;
  dsg::SceneGraph graph;
  std::vector<Eigen::Vector3d> centres;
};

GapScene gapScene() {
  GapScene s;
  s.gt.footprint = emptyFootprint(4, 1);
  markFootprint(s.gt.footprint, 0, 0, 1.5, 1);
  markFootprint(s.gt.footprint, 2.5, 0, 4, 1);
  const double xs[6] = {0.25, 0.75, 1.25, 2.75, 3.25, 3.75};
  for (std::size_t i = 0; i < 6; ++i) {
    s.centres.emplace_back(xs[i], 0.5, 1.0);
    addPlace(s.graph, i, s.centres.back(), 0.6);
    if (i % 3) addPlaceEdge(s.graph, i - 1, i);
  }
  return s;
}

// Brute force: the best a -> p_i ~> p_j -> b over places containing a and b on one side
// (along a side's chain the graph distance is |x_i - x_j|).
std::optional<double> referencePath(const GapScene& s, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  std::optional<double> best;
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j) {
      const double da = (s.centres[i].head<2>() - a).norm(), db = (s.centres[j].head<2>() - b).norm();
      if (da > 0.6 || db > 0.6 || (i < 3) != (j < 3)) continue;
      const double len = da + std::abs(s.centres[i].x() - s.centres[j].x()) + db;
      if (!best || len < *best) best = len;
    }
  return best;
}

TEST(PlaceMetrics, PathsAcrossAGap) {
  const GapScene s = gapScene();
  EvalConfig cfg;
  cfg.path_pairs = 300;
  cfg.seed = 42;
  const PlaceMetrics m = evaluatePlaces(s.graph, s.gt, cfg);
  const auto pts = samplePathPoints(s.gt.footprint, 600, 42);
  ASSERT_EQ(pts.size(), 600u);
  std::size_t found = 0, same_side = 0;
  double total = 0.0;
  for (std::size_t k = 0; k < 300; ++k) {
    const auto& a = pts[2 * k];
    const auto& b = pts[2 * k + 1];
    ASSERT_TRUE(s.gt.footprint.navigable(a));
    same_side += (a.x() < 2.0) == (b.x() < 2.0);
    if (const auto len = referencePath(s, a, b)) {
      ++found;
      total += *len;
    }
  }
  EXPECT_EQ(found, same_side);  // every point is covered by its own side only
  EXPECT_EQ(m.path_pairs, 300u);
  EXPECT_DOUBLE_EQ(m.paths_found, double(found) / 300.0);
  EXPECT_NEAR(m.mean_shortest_path_m, total / double(found), 1e-9);
  EXPECT_GT(m.paths_found, 0.35);
  EXPECT_LT(m.paths_found, 0.65);
  // Bridging the gap joins every pair.
  GapScene bridged = gapScene();
  addPlaceEdge(bridged.graph, 2, 3);
  EXPECT_DOUBLE_EQ(evaluatePlaces(bridged.graph, bridged.gt, cfg).paths_found, 1.0);
  // Seeded: the same seed gives the same points, another seed others.
  EXPECT_EQ(samplePathPoints(s.gt.footprint, 10, 42), samplePathPoints(s.gt.footprint, 10, 42));
  EXPECT_NE(samplePathPoints(s.gt.footprint, 10, 42), samplePathPoints(s.gt.footprint, 10, 43));
  // No footprint: no pairs.
  EXPECT_EQ(evaluatePlaces(s.graph, mesh::GroundTruth{}, cfg).path_pairs, 0u);
}

TEST(PlaceMetrics, PathPointsLieInCountedRoomsOnly) {
  GapScene s = gapScene();
  mesh::GtRoom left, right;
  left.polygon = {{0, 0}, {1.5, 0}, {1.5, 1}, {0, 1}};
  right.polygon = {{2.5, 0}, {4, 0}, {4, 1}, {2.5, 1}};
  right.counted = false;  // e.g. a terrace: not a room of the metrics
  s.gt.rooms = {left, right};
  const auto pts = samplePathPoints(s.gt, 400, 42);
  ASSERT_EQ(pts.size(), 400u);
  for (const auto& p : pts) EXPECT_LT(p.x(), 1.5 + 1e-9);
  EvalConfig cfg;
  cfg.seed = 42;
  // The left chain is connected: every pair of points in the counted room is joined.
  EXPECT_DOUBLE_EQ(evaluatePlaces(s.graph, s.gt, cfg).paths_found, 1.0);
  // With both rooms counted, the gap splits half the pairs again.
  s.gt.rooms[1].counted = true;
  const double both = evaluatePlaces(s.graph, s.gt, cfg).paths_found;
  EXPECT_GT(both, 0.35);
  EXPECT_LT(both, 0.65);
}

// GT: chair, table, sofa in A (explored), bed in B (not explored), lamp in E.
mesh::GroundTruth objectTruth() {
  mesh::GroundTruth gt = fiveRooms();
  gt.objects = {gtObject(1, "chair", {1, 1, 0.5}, 1), gtObject(2, "table", {2, 2, 0.4}, 1),
                gtObject(3, "sofa", {1, 3, 0.4}, 1), gtObject(4, "bed", {5, 1, 0.3}, 2),
                gtObject(5, "lamp", {5, 5, 1.2}, -1)};  // room found from the centroid: E
  return gt;
}

TEST(ObjectMetrics, WrongClassTooFarDuplicate) {
  dsg::SceneGraph g;
  addObject(g, 0, "chair", {1.1, 1, 0.5});   // matches the chair, 0.1 m
  addObject(g, 1, "chair", {1.2, 1, 0.5});   // a duplicate: the chair is taken
  addObject(g, 2, "bed", {2, 2, 0.4});       // wrong class at the table
  addObject(g, 3, "sofa", {1, 3.6, 0.4});    // 0.6 m: too far
  addObject(g, 4, "bed", {5, 1.3, 0.3});     // matches the bed, 0.3 m
  ObservedFloor f;
  f.fraction_by_room = {{1, 1.0}, {2, 0.2}, {5, 0.7}};
  const ObjectMetrics m = evaluateObjects(g, objectTruth(), f, EvalConfig{});
  EXPECT_EQ(m.count, 5u);
  EXPECT_EQ(m.gt_count, 5u);
  EXPECT_EQ(m.explored_gt_count, 4u);  // chair, table, sofa (A) and lamp (E)
  EXPECT_EQ(m.matched, 2u);
  EXPECT_DOUBLE_EQ(m.precision, 0.4);
  EXPECT_DOUBLE_EQ(m.coverage, 0.4);
  EXPECT_DOUBLE_EQ(m.recall, 0.25);    // only the chair among the explored ones
  EXPECT_NEAR(m.mean_error_m, 0.2, 1e-12);
  EXPECT_NEAR(m.max_error_m, 0.3, 1e-12);
}

TEST(ObjectMetrics, ClassFromProbabilitiesAndCentreFromBox) {
  dsg::SceneGraph g;
  dsg::ObjectNodeAttributes a;
  a.name = "object 7";  // not a class: the most probable class decides
  a.metadata[dsg::layout::keys::kClassProbabilities] = {{"sofa", 0.7}, {"chair", 0.2}, {"other", 0.1}};
  a.position = {9, 9, 9};  // the box centre is used, not the position
  a.bounding_box.type = dsg::BoundingBox::Type::kObb;
  a.bounding_box.center = {1, 3.2, 0.4};
  g.addNode(dsg::layout::kObjectLayer, objectId(0), a);
  dsg::ObjectNodeAttributes b;  // no box: the aabb metadata's centre
  b.name = "table";
  b.metadata[dsg::layout::keys::kAabb] = {{"min", {1.5, 1.5, 0.0}}, {"max", {2.5, 2.5, 0.8}}};
  g.addNode(dsg::layout::kObjectLayer, objectId(1), b);
  dsg::AgentNodeAttributes agent;  // agents share layer 2 and are not objects
  g.addNode(dsg::layout::kAgentLayer, dsg::NodeSymbol('a', 0).id(), agent);
  const ObjectMetrics m = evaluateObjects(g, objectTruth(), ObservedFloor{}, EvalConfig{});
  EXPECT_EQ(m.count, 2u);
  EXPECT_EQ(m.matched, 2u);
  EXPECT_NEAR(m.max_error_m, 0.2, 1e-12);
  EXPECT_EQ(m.recall, 0.0);  // nothing explored
}

dsg::SceneGraph everything() {
  dsg::SceneGraph g = roomGraph();
  addObject(g, 0, "chair", {1.1, 1, 0.5});
  addObject(g, 1, "bed", {5, 1.3, 0.3});
  for (std::size_t i = 0; i + 1 < 15; ++i)
    if (i % 4 != 3) addPlaceEdge(g, i, i + 1);
  return g;
}

mesh::GroundTruth everythingTruth() {
  mesh::GroundTruth gt = objectTruth();
  gt.footprint = emptyFootprint(8, 8);
  markFootprint(gt.footprint, 0.5, 0.5, 7.5, 7.5);
  return gt;
}

void expectFractions(const nlohmann::json& j) {
  for (const char* group : {"rooms", "places", "objects"}) ASSERT_TRUE(j.contains(group)) << group;
  for (const char* k : {"precision", "coverage", "recall", "connectivity_precision",
                        "connectivity_recall", "label_accuracy"}) {
    ASSERT_TRUE(j["rooms"].contains(k)) << k;
    EXPECT_GE(j["rooms"][k].get<double>(), 0.0);
    EXPECT_LE(j["rooms"][k].get<double>(), 1.0);
  }
  for (const char* k : {"disconnected_fraction", "outside_fraction", "paths_found"}) {
    ASSERT_TRUE(j["places"].contains(k)) << k;
    EXPECT_GE(j["places"][k].get<double>(), 0.0);
    EXPECT_LE(j["places"][k].get<double>(), 1.0);
  }
  for (const char* k : {"count", "edges", "avg_degree", "clusters_gt5", "mean_shortest_path_m"})
    EXPECT_TRUE(j["places"].contains(k)) << k;
  for (const char* k : {"precision", "coverage", "recall"}) {
    EXPECT_GE(j["objects"][k].get<double>(), 0.0);
    EXPECT_LE(j["objects"][k].get<double>(), 1.0);
  }
  for (const char* k : {"count", "mean_error_m", "max_error_m"}) EXPECT_TRUE(j["objects"].contains(k)) << k;
}

TEST(DsgMetrics, JsonKeysFractionsAndDeterminism) {
  core::Timings timings;
  const auto a = evaluateDsg(everything(), everythingTruth(), observedABD(), EvalConfig{}, &timings);
  const auto b = evaluateDsg(everything(), everythingTruth(), observedABD(), EvalConfig{});
  expectFractions(a.toJson());
  EXPECT_EQ(a.toJson().dump(), b.toJson().dump());
  EXPECT_EQ(timings.snapshot().count("eval/places"), 1u);
  EXPECT_GT(a.places.paths_found, 0.0);
  EvalConfig bad;
  bad.object_match_max_distance_m = std::numeric_limits<double>::quiet_NaN();
  try {
    evaluateDsg(everything(), everythingTruth(), observedABD(), bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.object_match_max_distance_m"), std::string::npos);
  }
}

TEST(DsgMetrics, SameMetricsAfterWritingAndReadingTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("dsgx_test_eval_" + std::to_string(::getpid()));
  const auto path = dir / "dsg.json";
  writeDsg(everything(), path);
  const dsg::SceneGraph read = dsg::readDsg(path);
  const auto direct = evaluateDsg(everything(), everythingTruth(), observedABD(), EvalConfig{});
  const auto from_file = evaluateDsg(read, everythingTruth(), observedABD(), EvalConfig{});
  EXPECT_EQ(direct.toJson().dump(), from_file.toJson().dump());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dsgx::eval
