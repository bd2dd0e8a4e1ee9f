// RoomFinder on hand-built place graphs with known rooms.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/rooms/room_finder.h"
#include "place_fixtures.h"

namespace dsgx::rooms {
namespace {

using dsg::NodeId;
using test::Box;

// Two 4 m x 4 m rooms, 2 m apart, joined at y = 1.5 by a doorway corridor one place wide with
// clearance 0.2 m (narrower than any room place): the analytic answer is two rooms.
struct TwoRooms {
  dsg::SceneGraph graph;
  std::vector<NodeId> a, b, corridor;
};

TwoRooms twoRooms() {
  TwoRooms t;
  t.a = test::addBoxPlaces(t.graph, Box{-0.25, -0.25, 3.75, 3.75}, 0.5, 0.25, 0);
  t.b = test::addBoxPlaces(t.graph, Box{5.25, -0.25, 9.25, 3.75}, 0.5, 0.25, 100);
  for (int k = 0; k < 3; ++k)
    t.corridor.push_back(test::addPlace(t.graph, 200 + k, {4.0 + 0.5 * k, 1.5, 1.0}, 0.2));
  // a's row y = 1.5 is row 3 of 8, last column; b's first column.
  test::connectPlaces(t.graph, t.a[3 * 8 + 7], t.corridor[0]);
  test::connectPlaces(t.graph, t.corridor[0], t.corridor[1]);
  test::connectPlaces(t.graph, t.corridor[1], t.corridor[2]);
  test::connectPlaces(t.graph, t.corridor[2], t.b[3 * 8 + 0]);
  return t;
}

std::set<NodeId> childrenOf(const dsg::SceneGraph& g, NodeId room) {
  const auto c = g.children(room);
  return {c.begin(), c.end()};
}

TEST(RoomFinder, TwoRoomsJoinedByADoorway) {
  TwoRooms t = twoRooms();
  RoomFinder finder;
  const RoomUpdateStats stats = finder.update(t.graph);
  EXPECT_TRUE(stats.resegmented);
  ASSERT_EQ(t.graph.numNodes(dsg::layout::kRoomLayer), 2u);
  EXPECT_EQ(stats.unassigned_places, 0u);
  ASSERT_TRUE(stats.threshold_m);
  // The default rule (persistence) cuts both rooms at the doorway: its clearance is the level
  // of the seeds (their places lie above it).
  EXPECT_DOUBLE_EQ(*stats.threshold_m, 0.2);
  const NodeId ra = *finder.findRoomOf(t.a[0]);
  const NodeId rb = *finder.findRoomOf(t.b[0]);
  ASSERT_NE(ra, rb);
  for (NodeId p : t.a) EXPECT_EQ(finder.findRoomOf(p), ra);
  for (NodeId p : t.b) EXPECT_EQ(finder.findRoomOf(p), rb);
  // Corridor places join the room they are nearer along the graph (the middle one: a tie,
  // to the lower seed).
  EXPECT_EQ(finder.findRoomOf(t.corridor[0]), ra);
  EXPECT_EQ(finder.findRoomOf(t.corridor[1]), ra);
  EXPECT_EQ(finder.findRoomOf(t.corridor[2]), rb);
  EXPECT_EQ(childrenOf(t.graph, ra).size(), 64u + 2u);
  EXPECT_EQ(childrenOf(t.graph, rb).size(), 64u + 1u);
  // Exactly one room-room edge, and the building parents both rooms.
  EXPECT_EQ(t.graph.intraLayerEdges(dsg::layout::kRoomLayer).size(), 1u);
  EXPECT_TRUE(t.graph.hasEdge(ra, rb));
  ASSERT_TRUE(t.graph.hasNode(RoomFinder::buildingId()));
  EXPECT_EQ(t.graph.parent(ra), RoomFinder::buildingId());
  EXPECT_EQ(t.graph.parent(rb), RoomFinder::buildingId());
  for (NodeId p : t.a) EXPECT_EQ(t.graph.parent(p), ra);
  // Room position: the child place nearest the centroid (in free space, inside the room).
  const auto& pa = t.graph.getNode(ra).attributes().position;
  EXPECT_TRUE(std::any_of(t.a.begin(), t.a.end(), [&](NodeId p) {
    return t.graph.getNode(p).attributes().position == pa;
  }));
  EXPECT_NEAR(pa.x(), 1.5, 0.51);
  EXPECT_NEAR(pa.y(), 1.5, 0.51);
  // Rooms without objects: label "unknown".
  EXPECT_EQ(t.graph.getNode(ra).as<dsg::RoomNodeAttributes>()->name, "unknown");
  // The sweep: one component at no threshold (the doorway is the narrowest place), two rooms
  // on the whole sweep up to where the rooms' cores fall under min_room_places.
  const auto& sweep = finder.lastSegmentation()->sweep;
  ASSERT_FALSE(sweep.empty());
  EXPECT_EQ(sweep.front().num_components, 2u);
}

TEST(RoomFinder, SingleRoomGivesOneRoom) {
  dsg::SceneGraph g;
  const auto ids = test::addBoxPlaces(g, Box{0, 0, 5, 4}, 0.5, 0.25, 0);
  RoomFinder finder;
  const auto stats = finder.update(g);
  EXPECT_EQ(stats.num_rooms, 1u);
  const auto rooms = g.nodeIds(dsg::layout::kRoomLayer);
  ASSERT_EQ(rooms.size(), 1u);
  EXPECT_EQ(g.children(rooms[0]).size(), ids.size());
  EXPECT_TRUE(g.intraLayerEdges(dsg::layout::kRoomLayer).empty());
}

// A hall of three 4 m x 4 m bays joined by wide passages (clearance 0.8 m: furniture, not
// doors) and a 2.5 m x 3 m bathroom behind a doorway of clearance 0.4 m. The bays peak at
// 1.75 m, the bathroom at 1.25 m (but only two places above 0.75 m): the sweep counts 2 for
// t in (0.4, 0.8] and 3 (the bays) for t in (0.8, 1.5], so a plateau rule picks the three
// bays and the bathroom grows into one of them. The answer is two rooms: hall and bathroom.
struct HallAndBathroom {
  dsg::SceneGraph graph;
  std::vector<NodeId> hall, bathroom;
};

HallAndBathroom hallAndBathroom() {
  HallAndBathroom t;
  std::vector<std::vector<NodeId>> bays;
  for (int k = 0; k < 3; ++k) {
    const double x0 = 4.8 * k;
    bays.push_back(test::addBoxPlaces(t.graph, Box{x0, 0, x0 + 4, 4}, 0.5, 0.25, 100 * k));
    t.hall.insert(t.hall.end(), bays.back().begin(), bays.back().end());
  }
  // Row y = 1.75 is row 3 of 8; column 5 (x0 + 2.75, clearance 1.25) and column 2.
  for (int k = 0; k < 2; ++k) {
    const NodeId gap = test::addPlace(t.graph, 400 + k, {4.8 * k + 4.4, 1.75, 1.0}, 0.8);
    t.hall.push_back(gap);
    test::connectPlaces(t.graph, bays[k][3 * 8 + 5], gap);
    test::connectPlaces(t.graph, gap, bays[k + 1][3 * 8 + 2]);
  }
  t.bathroom = test::addBoxPlaces(t.graph, Box{4.8 * 2 + 5, 0, 4.8 * 2 + 7.5, 3}, 0.5, 0.25, 500);
  const NodeId door = test::addPlace(t.graph, 600, {4.8 * 2 + 4.5, 0.75, 1.0}, 0.4);
  test::connectPlaces(t.graph, bays[2][1 * 8 + 5], door);  // (x0 + 2.75, 0.75): clearance 0.75
  test::connectPlaces(t.graph, door, t.bathroom[1 * 5 + 1]);  // (x0 + 5.75, 0.75): 0.75
  return t;
}

TEST(RoomFinder, PersistenceCutsEachRoomAtItsOwnDoorway) {
  HallAndBathroom t = hallAndBathroom();
  RoomsConfig config;
  config.plateau_rule = "persistence";
  RoomFinder finder(config);
  EXPECT_EQ(finder.update(t.graph).num_rooms, 2u);
  const NodeId hall = *finder.findRoomOf(t.hall[0]);
  const NodeId bath = *finder.findRoomOf(t.bathroom[0]);
  EXPECT_NE(hall, bath);
  for (NodeId p : t.hall) EXPECT_EQ(finder.findRoomOf(p), hall);
  for (NodeId p : t.bathroom) EXPECT_EQ(finder.findRoomOf(p), bath);
  // One threshold for the whole map cannot do it: the plateau rules split the hall's bays.
  RoomsConfig single;
  single.plateau_rule = "longest_plateau";
  RoomFinder plateau(single);
  HallAndBathroom t2 = hallAndBathroom();
  EXPECT_NE(plateau.update(t2.graph).num_rooms, 2u);
}

TEST(RoomFinder, EdgeClearanceCutsRoomsAtADoorwayTheEndsDoNotShow) {
  // Two rooms whose only link is a straight edge between two wide places through a doorway:
  // the edge's weight (0.35 m, the least clearance along it) is the passage, not its ends.
  dsg::SceneGraph g;
  const auto a = test::addBoxPlaces(g, Box{0, 0, 4, 4}, 0.5, 0.25, 0);
  const auto b = test::addBoxPlaces(g, Box{4.5, 0, 8.5, 4}, 0.5, 0.25, 100);
  dsg::EdgeAttributes e;
  e.weighted = true;
  e.weight = 0.35;
  g.addEdge(a[3 * 8 + 6], b[3 * 8 + 1], e);  // (3.25, 1.75) - (5.25, 1.75), ends 0.75 m
  RoomsConfig config;
  config.plateau_rule = "persistence";
  RoomFinder finder(config);
  EXPECT_EQ(finder.update(g).num_rooms, 2u);
  EXPECT_NE(finder.findRoomOf(a[0]), finder.findRoomOf(b[0]));
}

// A 4 m x 4 m hall and, beside it, a strip of free space 0.2 m apart in x whose middle column
// has clearance `peak_m`, joined to the hall by one edge of clearance 0.25 m (narrower than
// any threshold of the sweep, which starts at 0.30 m).
struct HallAndStrip {
  dsg::SceneGraph graph;
  std::vector<NodeId> hall, strip;
};

HallAndStrip hallAndStrip(double width_m) {
  HallAndStrip t;
  t.hall = test::addBoxPlaces(t.graph, Box{0, 0, 4, 4}, 0.5, 0.25, 0);
  t.strip = test::addBoxPlaces(t.graph, Box{4.5, 0, 4.5 + width_m, 4}, 0.2, 0.2, 100);
  dsg::EdgeAttributes e;
  e.weighted = true;
  e.weight = 0.25;
  // From (3.75, 1.75) to the strip's place nearest (middle, 2.0), on its widest column.
  const Eigen::Vector3d target(4.5 + 0.5 * width_m, 2.0, 1.0);
  const NodeId mid = *std::min_element(t.strip.begin(), t.strip.end(), [&](NodeId x, NodeId y) {
    return (t.graph.getNode(x).attributes().position - target).norm() <
           (t.graph.getNode(y).attributes().position - target).norm();
  });
  t.graph.addEdge(t.hall[3 * 8 + 7], mid, e);
  return t;
}

TEST(RoomFinder, PersistenceJudgesPassagesNarrowerThanTheSweep) {
  // A nook 0.8 m wide (peak 0.4 m) rises 0.15 m above its 0.25 m passage: furniture, part of
  // the hall, although the passage is below min_dilation_m. A room 1.2 m wide (peak 0.6 m)
  // behind the same passage rises 0.35 m: a room behind a narrow door.
  for (const auto& [width, rooms] : {std::pair{0.8, 1u}, std::pair{1.2, 2u}}) {
    SCOPED_TRACE("width " + std::to_string(width));
    HallAndStrip t = hallAndStrip(width);
    RoomFinder finder;
    const RoomUpdateStats stats = finder.update(t.graph);
    EXPECT_EQ(stats.num_rooms, rooms);
    EXPECT_EQ(stats.unassigned_places, 0u);
    const auto hall = finder.findRoomOf(t.hall[0]);
    for (NodeId p : t.strip) EXPECT_EQ(finder.findRoomOf(p) == hall, rooms == 1u);
  }
}

TEST(RoomFinder, PersistenceGivesNoRoomToTheFewPlacesARoomDiesInto) {
  // A bathroom opens (0.4 m) onto a vestibule of two wide places that opens (0.3 m) onto a
  // hall. The bathroom dies into the vestibule first; two places are no room: two rooms.
  dsg::SceneGraph g;
  const auto hall = test::addBoxPlaces(g, Box{0, 0, 4, 4}, 0.5, 0.25, 0);
  const auto bath = test::addBoxPlaces(g, Box{7, 0, 9.5, 3}, 0.5, 0.25, 100);
  const NodeId v0 = test::addPlace(g, 200, {5.0, 1.75, 1.0}, 1.0);
  const NodeId v1 = test::addPlace(g, 201, {6.0, 1.75, 1.0}, 1.0);
  test::connectPlaces(g, v0, v1);
  auto link = [&](NodeId a, NodeId b, double clearance) {
    dsg::EdgeAttributes e;
    e.weighted = true;
    e.weight = clearance;
    g.addEdge(a, b, e);
  };
  link(hall[3 * 8 + 7], v0, 0.3);
  link(v1, bath[1 * 5 + 1], 0.4);  // (7.75, 1.25), clearance 0.75
  RoomFinder finder;
  EXPECT_EQ(finder.update(g).num_rooms, 2u);
  EXPECT_NE(finder.findRoomOf(hall[0]), finder.findRoomOf(bath[0]));
  for (NodeId v : {v0, v1}) {
    ASSERT_TRUE(finder.findRoomOf(v));
    EXPECT_TRUE(finder.findRoomOf(v) == finder.findRoomOf(hall[0]) ||
                finder.findRoomOf(v) == finder.findRoomOf(bath[0]));
  }
}

TEST(RoomFinder, PersistenceLeavesSmallPlacesFragmentsWithoutARoom) {
  // A hall, a 3 x 4 patch of 12 places and a 6 x 6 room of 36 places, none linked: the patch
  // is below min_isolated_room_places (30) and keeps no room, the room is one on its own.
  dsg::SceneGraph g;
  const auto hall = test::addBoxPlaces(g, Box{0, 0, 4, 4}, 0.5, 0.25, 0);
  const auto patch = test::addBoxPlaces(g, Box{6, 0, 7.5, 2}, 0.5, 0.25, 100);
  const auto room = test::addBoxPlaces(g, Box{10, 0, 13, 3}, 0.5, 0.25, 200);
  ASSERT_EQ(patch.size(), 12u);
  ASSERT_EQ(room.size(), 36u);
  RoomFinder finder;
  const RoomUpdateStats stats = finder.update(g);
  EXPECT_EQ(stats.num_rooms, 2u);
  EXPECT_EQ(stats.unassigned_places, patch.size());
  for (NodeId p : patch) EXPECT_FALSE(finder.findRoomOf(p));
  ASSERT_TRUE(finder.findRoomOf(room[0]));
  EXPECT_NE(finder.findRoomOf(room[0]), finder.findRoomOf(hall[0]));
}

TEST(RoomFinder, DeterministicWhateverTheInsertionOrder) {
  TwoRooms t1 = twoRooms();
  // The same graph built in reverse node order.
  dsg::SceneGraph g2;
  const auto& nodes = t1.graph.nodes();
  for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
    g2.addNode(dsg::layout::kPlaceLayer, it->first, it->second.attributes().clone());
  const auto& edges = t1.graph.edges();
  for (auto it = edges.rbegin(); it != edges.rend(); ++it)
    g2.addEdge(it->second.target, it->second.source, it->second.attributes);
  RoomFinder f1, f2;
  f1.update(t1.graph);
  f2.update(g2);
  ASSERT_EQ(f1.roomIds(), f2.roomIds());
  for (NodeId room : f1.roomIds()) {
    EXPECT_EQ(childrenOf(t1.graph, room), childrenOf(g2, room));
    EXPECT_EQ(t1.graph.getNode(room).attributes().position, g2.getNode(room).attributes().position);
  }
}

TEST(RoomFinder, IncrementalUpdatesAttachNewPlacesAndKeepIds) {
  RoomsConfig config;
  config.resegment_every_n_updates = 1000;
  RoomFinder finder(config);
  TwoRooms full = twoRooms();
  // First only room a: one room.
  dsg::SceneGraph g;
  for (NodeId p : full.a) g.addNode(dsg::layout::kPlaceLayer, p, full.graph.getNode(p).attributes().clone());
  for (const auto& key : full.graph.intraLayerEdges(dsg::layout::kPlaceLayer))
    if (g.hasNode(key.lo) && g.hasNode(key.hi)) g.addEdge(key.lo, key.hi, full.graph.getEdge(key.lo, key.hi).attributes);
  auto stats = finder.update(g);
  ASSERT_EQ(stats.num_rooms, 1u);
  const NodeId ra = *finder.findRoomOf(full.a[0]);

  // Then the corridor and room b arrive: between resegmentations they join room a.
  for (const auto& [id, node] : full.graph.nodes())
    if (!g.hasNode(id)) g.addNode(dsg::layout::kPlaceLayer, id, node.attributes().clone());
  for (const auto& key : full.graph.intraLayerEdges(dsg::layout::kPlaceLayer))
    if (!g.hasEdge(key.lo, key.hi)) g.addEdge(key.lo, key.hi, full.graph.getEdge(key.lo, key.hi).attributes);
  stats = finder.update(g);
  EXPECT_FALSE(stats.resegmented);
  EXPECT_EQ(stats.new_places, 64u + 3u);
  EXPECT_EQ(stats.touched_rooms, 1u);
  EXPECT_EQ(stats.num_rooms, 1u);
  for (NodeId p : full.b) EXPECT_EQ(finder.findRoomOf(p), ra);

  // A full resegmentation splits them again; room a keeps its id.
  finder.requestResegmentation();
  stats = finder.update(g);
  EXPECT_TRUE(stats.resegmented);
  EXPECT_EQ(stats.num_rooms, 2u);
  EXPECT_EQ(finder.findRoomOf(full.a[0]), ra);
  const NodeId rb = *finder.findRoomOf(full.b[0]);
  EXPECT_NE(rb, ra);
  EXPECT_TRUE(g.hasEdge(ra, rb));

  // Removing room b's places (and the corridor place it holds) removes room b and the room-room edge.
  for (NodeId p : full.b) g.removeNode(p);
  g.removeNode(full.corridor[2]);
  stats = finder.update(g);
  EXPECT_FALSE(stats.resegmented);
  EXPECT_EQ(stats.removed_places, 65u);
  EXPECT_EQ(stats.num_rooms, 1u);
  EXPECT_FALSE(g.hasNode(rb));
  EXPECT_TRUE(g.intraLayerEdges(dsg::layout::kRoomLayer).empty());
  EXPECT_EQ(g.children(RoomFinder::buildingId()), std::vector<NodeId>{ra});
}

TEST(RoomFinder, ConfigErrorsNameTheKey) {
  auto message = [](const RoomsConfig& c) {
    try {
      RoomFinder f(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RoomsConfig c;
  c.min_dilation_m = 2.0;
  c.max_dilation_m = 1.0;
  EXPECT_NE(message(c).find("rooms.min_dilation_m"), std::string::npos);
  c = {};
  c.plateau_rule = "median";
  EXPECT_NE(message(c).find("rooms.plateau_rule"), std::string::npos);
  c = {};
  c.object_room_table["kitchen"]["spoon"] = 1.0;
  const std::string m = message(c);
  EXPECT_NE(m.find("rooms.object_room_table"), std::string::npos);
  EXPECT_NE(m.find("spoon"), std::string::npos);
  c = {};
  c.object_room_table["kitchen"]["bed"] = -1.0;
  EXPECT_NE(message(c).find("rooms.object_room_table.kitchen.bed"), std::string::npos);
  c = {};
  c.label_prior["cellar"] = 1.0;
  EXPECT_NE(message(c).find("rooms.label_prior.cellar"), std::string::npos);
  // The nested table is read from JSON like any field.
  c = {};
  config::loadConfig(c, nlohmann::json::parse(R"({"object_room_table": {"kitchen": {"stove": 2}}})"),
                     "rooms");
  EXPECT_EQ(c.object_room_table.size(), 1u);
  EXPECT_THROW(config::loadConfig(c, nlohmann::json::parse(R"({"object_room_table": {"kitchen": 3}})"),
                                  "rooms"),
               InputError);
}

}  // namespace
}  // namespace dsgx::rooms
