// Passage probes on analytic geometry: a doorway in a wall vs a gap between two tables, the
// same gap for the places graph (clearance only cannot tell them apart), and the probes' rays
// against exact distances (a triangle mesh; a voxel map integrated from analytic frames).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "../places/synthetic_frames.h"
#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/camera.h"
#include "dsgx/rooms/passage_probe.h"
#include "dsgx/rooms/room_finder.h"
#include "place_fixtures.h"

namespace dsgx::rooms {
namespace {

// Triangle soup of axis-aligned solid boxes.
struct BoxMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;

  void add(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (int k = 0; k < 8; ++k)
      vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    // Two triangles per face (corner bits: x = 1, y = 2, z = 4).
    static constexpr std::array<std::array<std::uint32_t, 4>, 6> kQuads = {
        {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}};
    for (const auto& q : kQuads) {
      faces.push_back({base + q[0], base + q[1], base + q[2]});
      faces.push_back({base + q[0], base + q[2], base + q[3]});
    }
  }
  MeshPassageProbe probe() const { return MeshPassageProbe(vertices, faces, 0.05, 0.0, 2.6); }
};

// An 8.2 m x 4 m room, 2.5 m high, walls 0.1 m thick outside it.
BoxMesh roomShell() {
  BoxMesh m;
  m.add({-0.1, -0.1, 0.0}, {0.0, 4.1, 2.5});
  m.add({8.2, -0.1, 0.0}, {8.3, 4.1, 2.5});
  m.add({0.0, -0.1, 0.0}, {8.2, 0.0, 2.5});
  m.add({0.0, 4.0, 0.0}, {8.2, 4.1, 2.5});
  m.add({-0.1, -0.1, 2.5}, {8.3, 4.1, 2.6});  // ceiling
  return m;
}

// A wall at x in [4.0, 4.2] across the room with a 0.8 m doorway (y in [1.6, 2.4]) 2.0 m high.
// Without the lintel the opening reaches the ceiling: walls at jamb height but no doorway's top
// (as where a narrow corridor meets another).
BoxMesh doorScene(bool lintel = true) {
  BoxMesh m = roomShell();
  m.add({4.0, 0.0, 0.0}, {4.2, 1.6, 2.5});
  m.add({4.0, 2.4, 0.0}, {4.2, 4.0, 2.5});
  if (lintel) m.add({4.0, 1.6, 2.0}, {4.2, 2.4, 2.5});
  return m;
}

// The same footprint as two tables 0.75 m high: the 0.8 m gap between them is open above.
BoxMesh tablesScene() {
  BoxMesh m = roomShell();
  m.add({3.6, 0.0, 0.0}, {4.6, 1.6, 0.75});
  m.add({3.6, 2.4, 0.0}, {4.6, 4.0, 0.75});
  return m;
}

// The places both scenes give (the tables are as wide as the wall, so the graph is the same):
// lattices at z = 1 m either side of x = 4.1, clearance min(distance to the box sides, 1 m to
// the floor), and one place in the gap (clearance 0.4 m: half its width). The clearance alone
// makes two rooms of it (persistence 0.6 m above a 0.4 m passage).
struct GapPlaces {
  dsg::SceneGraph graph;
  std::vector<dsg::NodeId> west, east;
  dsg::NodeId gap = 0;
};

std::vector<dsg::NodeId> lattice(dsg::SceneGraph& g, const test::Box& box, std::uint64_t first,
                                 double max_clearance_m = 1.0) {
  std::vector<dsg::NodeId> ids;
  const int n = 8;  // 0.5 m spacing, 0.25 m margin over 4 m
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const Eigen::Vector2d p(box.x0 + 0.25 + 0.5 * ix, box.y0 + 0.25 + 0.5 * iy);
      ids.push_back(test::addPlace(g, first + ids.size(), {p.x(), p.y(), 1.0},
                                   std::min(box.clearance(p), max_clearance_m)));
    }
  auto at = [&](int ix, int iy) { return ids[static_cast<std::size_t>(iy * n + ix)]; };
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      if (ix + 1 < n) test::connectPlaces(g, at(ix, iy), at(ix + 1, iy));
      if (iy + 1 < n) test::connectPlaces(g, at(ix, iy), at(ix, iy + 1));
    }
  return ids;
}

// `west_peak_m`: the west lattice's clearance is capped there (furniture all over it): 0.42 m
// makes it rise 0.17 m above its border places (0.25 m, the passage it dies at), below
// min_room_persistence_m (0.2) but above min_doorway_persistence_m (0.15).
GapPlaces gapPlaces(double west_peak_m = 1.0) {
  GapPlaces t;
  t.west = lattice(t.graph, test::Box{0.0, 0.0, 4.0, 4.0}, 0, west_peak_m);
  t.east = lattice(t.graph, test::Box{4.2, 0.0, 8.2, 4.0}, 100);
  t.gap = test::addPlace(t.graph, 200, {4.1, 2.0, 1.0}, 0.4);
  // Row y = 1.75 and 2.25 (rows 3 and 4): the west lattice's last column, the east's first.
  for (int row : {3, 4}) {
    test::connectPlaces(t.graph, t.west[static_cast<std::size_t>(row * 8 + 7)], t.gap);
    test::connectPlaces(t.graph, t.gap, t.east[static_cast<std::size_t>(row * 8)]);
  }
  return t;
}

TEST(MeshPassageProbe, RaysStopAtTheMeshWithinACell) {
  const BoxMesh m = doorScene();
  const MeshPassageProbe probe = m.probe();
  // From (1, 1, 1.7): the west wall is 1 m away, the partition 3 m, the south wall 1 m.
  const Eigen::Vector3d o(1.0, 1.0, 1.7);
  EXPECT_NEAR(probe.castHorizontal(o, {-1.0, 0.0}, 5.0), 1.0, 0.05);
  EXPECT_NEAR(probe.castHorizontal(o, {1.0, 0.0}, 5.0), 3.0, 0.05);
  EXPECT_NEAR(probe.castHorizontal(o, {0.0, -1.0}, 5.0), 1.0, 0.05);
  EXPECT_DOUBLE_EQ(probe.castHorizontal(o, {1.0, 0.0}, 2.0), 2.0);  // capped at the range
  // Through the doorway at jamb height: nothing until the east wall (8.2 - 1 m).
  EXPECT_NEAR(probe.castHorizontal({1.0, 2.0, 1.7}, {1.0, 0.0}, 10.0), 7.2, 0.05);
  // At 2.2 m the lintel closes it.
  EXPECT_NEAR(probe.castHorizontal({1.0, 2.0, 2.2}, {1.0, 0.0}, 10.0), 3.0, 0.05);
}

TEST(MeshPassageProbe, RaysSayWhatStoppedThem) {
  const MeshPassageProbe probe = doorScene().probe();
  const Eigen::Vector3d o(1.0, 1.0, 1.7);
  EXPECT_EQ(probe.cast(o, -Eigen::Vector3d::UnitX(), 5.0).stop, RayStop::kSurface);
  EXPECT_EQ(probe.cast(o, Eigen::Vector3d::UnitX(), 2.0).stop, RayStop::kRange);
  // Straight up: the ceiling at 2.5 m, the lintel at 2.0 m.
  EXPECT_NEAR(probe.cast(o, Eigen::Vector3d::UnitZ(), 5.0).distance_m, 0.8, 0.05);
  EXPECT_NEAR(probe.cast({4.1, 2.0, 1.7}, Eigen::Vector3d::UnitZ(), 5.0).distance_m, 0.3, 0.05);
}

TEST(PassageProbe, ASeenDoorwayHasJambsAcrossThePassageAndALintel) {
  const RoomsConfig config;
  const Eigen::Vector3d a(3.75, 1.75, 1.0), b(4.1, 2.0, 1.0);
  EXPECT_TRUE(isConfirmedDoorway(doorScene().probe(), a, b, 0.0, config));
  // Walls at jamb height but open to the ceiling: narrow (no open passage), no doorway seen.
  EXPECT_FALSE(isOpenPassage(doorScene(false).probe(), a, b, 0.0, config));
  EXPECT_FALSE(isConfirmedDoorway(doorScene(false).probe(), a, b, 0.0, config));
  EXPECT_FALSE(isConfirmedDoorway(tablesScene().probe(), a, b, 0.0, config));
  // With a door height above the ceiling, the ceiling over the opening reads as its lintel.
  RoomsConfig tall = config;
  tall.max_door_height_m = 2.6;
  EXPECT_TRUE(isConfirmedDoorway(doorScene(false).probe(), a, b, 0.0, tall));
  // An edge along the wall, 0.5 m west of it: the doorway is within the search radius but its
  // chord runs along the edge (the door of a neighbouring room), not across it.
  EXPECT_FALSE(isConfirmedDoorway(doorScene().probe(), {3.6, 1.0, 1.0}, {3.6, 3.0, 1.0}, 0.0,
                                  config));
  // No edge (both ends at one point): no passage to cross.
  EXPECT_FALSE(isConfirmedDoorway(doorScene().probe(), b, b, 0.0, config));
}

TEST(PassageProbe, ADoorwayHasWallsOnBothSidesAndAFurnitureGapDoesNot) {
  const RoomsConfig config;
  const Eigen::Vector3d a(3.75, 1.75, 1.0), b(4.1, 2.0, 1.0);
  EXPECT_FALSE(isOpenPassage(doorScene().probe(), a, b, 0.0, config));
  EXPECT_TRUE(isOpenPassage(tablesScene().probe(), a, b, 0.0, config));
  // Probed below the table tops, the gap between the tables is as narrow as the doorway.
  RoomsConfig low = config;
  low.door_probe_min_height_m = 0.5;
  low.door_probe_max_height_m = 0.5;
  EXPECT_FALSE(isOpenPassage(tablesScene().probe(), a, b, 0.0, low));
  // A floor estimate 1 m too low probes 0.7 m (within the tables' height) and 0.9 m.
  EXPECT_FALSE(isOpenPassage(tablesScene().probe(), a, b, -1.0, config));
}

TEST(PassageProbe, APassageNoPointOfWhichIsClearOfItsWallsIsNotOpen) {
  // A 0.45 m doorway under a ceiling-high opening, probed only on the segment through it (no
  // search radius): every point lies within door_probe_clearance_m (0.25) of a jamb, so no
  // chord is tested. No evidence of an open passage: not open (the clearance-only rule
  // stands). A point 0.1 m before the wall is clear of it and sees chords along it, as long as
  // the room: a passage tested there is open.
  BoxMesh m = roomShell();
  m.add({4.0, 0.0, 0.0}, {4.2, 1.775, 2.5});
  m.add({4.0, 2.225, 0.0}, {4.2, 4.0, 2.5});
  RoomsConfig config;
  config.door_search_radius_m = 0.0;
  EXPECT_FALSE(isOpenPassage(m.probe(), {4.05, 2.0, 1.0}, {4.15, 2.0, 1.0}, 0.0, config));
  EXPECT_TRUE(isOpenPassage(m.probe(), {3.9, 2.0, 1.0}, {3.9, 2.0, 1.0}, 0.0, config));
}

std::size_t numRooms(const dsg::SceneGraph& g) { return g.numNodes(dsg::layout::kRoomLayer); }

TEST(RoomFinder, TwoTablesFormingANarrowGapStayOneRoom) {
  GapPlaces t = gapPlaces();
  // Clearance alone: two rooms cut at the gap.
  RoomFinder blind;
  blind.update(t.graph);
  EXPECT_EQ(numRooms(t.graph), 2u);
  EXPECT_TRUE(blind.lastSegmentation()->open_passages.empty());
  ASSERT_EQ(blind.lastSegmentation()->doorways.size(), 1u);

  GapPlaces u = gapPlaces();
  const MeshPassageProbe probe = tablesScene().probe();
  RoomFinder finder;
  finder.update(u.graph, &probe);
  ASSERT_EQ(numRooms(u.graph), 1u);
  const auto room = finder.findRoomOf(u.west[0]);
  ASSERT_TRUE(room);
  EXPECT_EQ(finder.findRoomOf(u.east[63]), room);
  EXPECT_EQ(finder.findRoomOf(u.gap), room);
  EXPECT_EQ(finder.lastSegmentation()->open_passages.size(), 1u);
  EXPECT_TRUE(finder.lastSegmentation()->doorways.empty());
}

TEST(RoomFinder, TwoRoomsJoinedByADoorStayTwoWithTheProbe) {
  GapPlaces t = gapPlaces();
  const MeshPassageProbe probe = doorScene().probe();
  RoomFinder finder;
  finder.update(t.graph, &probe);
  ASSERT_EQ(numRooms(t.graph), 2u);
  EXPECT_NE(finder.findRoomOf(t.west[0]), finder.findRoomOf(t.east[0]));
  EXPECT_TRUE(finder.lastSegmentation()->open_passages.empty());
  // The floor of the places: every lattice place at 1 m with 1 m clearance touches it.
  EXPECT_DOUBLE_EQ(PlaceGraph::fromSceneGraph(t.graph).floorHeight(), 0.0);
}

// A west room rising only 0.17 m above its passage: a room at a doorway the probe has
// seen (jambs and lintel), no room behind a furniture gap or an opening up to the ceiling, and
// none on clearance alone (min_room_persistence_m 0.2 m).
TEST(RoomFinder, ALowRoomIsCutOnlyAtASeenDoorway) {
  auto rooms = [](const PassageProbe* probe) {
    GapPlaces t = gapPlaces(0.42);
    RoomFinder finder;
    finder.update(t.graph, probe);
    return std::make_pair(numRooms(t.graph), *finder.lastSegmentation());
  };
  const MeshPassageProbe door = doorScene().probe();
  const auto [with_door, door_seg] = rooms(&door);
  EXPECT_EQ(with_door, 2u);
  EXPECT_EQ(door_seg.confirmed_doorways.size(), 1u);
  EXPECT_EQ(door_seg.doorways.size(), 1u);

  const MeshPassageProbe tables = tablesScene().probe();
  const auto [with_tables, tables_seg] = rooms(&tables);
  EXPECT_EQ(with_tables, 1u);
  EXPECT_TRUE(tables_seg.confirmed_doorways.empty());
  EXPECT_EQ(tables_seg.unconfirmed_passages.size(), 1u);

  const MeshPassageProbe opening = doorScene(false).probe();
  EXPECT_EQ(rooms(&opening).first, 1u);
  EXPECT_EQ(rooms(nullptr).first, 1u);

  // The same opening under a room rising 0.6 m: walls at jamb height suffice there.
  GapPlaces high = gapPlaces();
  RoomFinder finder;
  finder.update(high.graph, &opening);
  EXPECT_EQ(numRooms(high.graph), 2u);
  EXPECT_TRUE(finder.lastSegmentation()->confirmed_doorways.empty());
}

TEST(RoomsConfig, DoorwayPersistenceAboveRoomPersistenceIsRejected) {
  RoomsConfig config;
  config.min_doorway_persistence_m = 0.25;
  EXPECT_THROW(validateRoomsConfig(config), InputError);
  config.min_doorway_persistence_m = 0.2;
  EXPECT_NO_THROW(validateRoomsConfig(config));
}

TEST(VoxelMapPassageProbe, RaysStopAtObservedWallsAndAtUnobservedSpace) {
  places::testing::SyntheticScene scene;
  scene.addRoom({0.0, 0.0, 0.0}, {4.0, 3.0, 2.5});
  places::VoxelMap map;
  const auto k = places::testing::intrinsics(160, 120, 90.0);
  for (int i = 0; i < 8; ++i)
    for (double pitch : {0.0, 0.4})
      map.integrate(scene.render(k, render::sensorPose({2.0, 1.5, 1.7}, 2 * M_PI * i / 8, pitch)));
  const VoxelMapPassageProbe probe(map);
  // From (2.5, 1.0, 1.7) (0.7 m from the sensor, whose own voxels are never observed) the walls
  // are 1.5 m east, 2.5 m west and 2 m north: within one voxel (0.1 m) and the occupancy's
  // spread around the surface.
  const Eigen::Vector3d o(2.5, 1.0, 1.7);
  EXPECT_NEAR(probe.castHorizontal(o, {1.0, 0.0}, 5.0), 1.5, 0.15);
  EXPECT_NEAR(probe.castHorizontal(o, {-1.0, 0.0}, 5.0), 2.5, 0.15);
  EXPECT_NEAR(probe.castHorizontal(o, {0.0, 1.0}, 5.0), 2.0, 0.15);
  EXPECT_DOUBLE_EQ(probe.castHorizontal(o, {1.0, 0.0}, 1.0), 1.0);
  // Outside the room nothing was observed: the ray stops at once, at no surface.
  EXPECT_DOUBLE_EQ(probe.castHorizontal({6.0, 1.5, 1.7}, {1.0, 0.0}, 5.0), 0.0);
  EXPECT_EQ(probe.cast({6.0, 1.5, 1.7}, Eigen::Vector3d::UnitX(), 5.0).stop, RayStop::kUnobserved);
  EXPECT_EQ(probe.cast(o, Eigen::Vector3d::UnitX(), 5.0).stop, RayStop::kSurface);
  EXPECT_EQ(probe.cast(o, Eigen::Vector3d::UnitX(), 1.0).stop, RayStop::kRange);
}

TEST(VoxelMapPassageProbe, APassageUnobservedAtJambHeightIsNotOpen) {
  // Two tables with a 0.8 m gap: open above them (isOpenPassage is true on their mesh), but a
  // camera 0.5 m up looking 0.7 rad down observed nothing at jamb height (1.7-1.9 m). Every
  // probe point there has unobserved space all round: no evidence of openness, so the passage
  // is not open and the clearance-only rule cuts it (unobserved = wall). Until session 8 such
  // points were skipped as if they grazed a wall, and a passage with no tested point was open.
  places::testing::SyntheticScene scene;
  scene.addRoom({0.0, 0.0, 0.0}, {8.2, 4.0, 2.5});
  scene.addBox({3.6, 0.0, 0.0}, {4.6, 1.6, 0.75}, 10, 2);
  scene.addBox({3.6, 2.4, 0.0}, {4.6, 4.0, 0.75}, 10, 3);
  places::VoxelMap map;
  const auto k = places::testing::intrinsics(160, 120, 90.0);
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(2.0, 2.0, 0.5), Eigen::Vector3d(6.2, 2.0, 0.5)})
    for (int i = 0; i < 8; ++i)
      map.integrate(scene.render(k, render::sensorPose(eye, 2 * M_PI * i / 8, 0.7)));
  const VoxelMapPassageProbe probe(map);
  const Eigen::Vector3d a(3.75, 1.75, 1.0), b(4.1, 2.0, 1.0);
  EXPECT_EQ(probe.cast({4.1, 2.0, 1.7}, Eigen::Vector3d::UnitX(), 1.2).stop, RayStop::kUnobserved);
  EXPECT_TRUE(isOpenPassage(tablesScene().probe(), a, b, 0.0, RoomsConfig{}));
  EXPECT_FALSE(isOpenPassage(probe, a, b, 0.0, RoomsConfig{}));
  EXPECT_FALSE(isConfirmedDoorway(probe, a, b, 0.0, RoomsConfig{}));
}

}  // namespace
}  // namespace dsgx::rooms
