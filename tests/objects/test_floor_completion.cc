// Box completion down to the floor (floor_completion.h) on analytic rooms whose answers are
// known: the true box of each object is the primitive it was ray-cast from.
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <vector>

#include "../places/map_test_util.h"
#include "../places/synthetic_frames.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/objects/floor_completion.h"
#include "dsgx/objects/object_extractor.h"

namespace dsgx::objects {
namespace {

using places::testing::lookAround;
using places::testing::lookAt;
using places::testing::SyntheticScene;

std::uint16_t cls(const char* name) { return mesh::classFromName(name).value; }

places::VoxelMap mapOf(const SyntheticScene& scene, const std::vector<Eigen::Isometry3d>& poses) {
  places::VoxelMap map;
  const auto k = places::testing::intrinsics(240, 180);
  for (const auto& T : poses) map.integrate(scene.render(k, T));
  return map;
}

// The centre of the bounding box of the node of class `c` nearest `p` (what eval/ scores),
// after a batch extraction with `config`.
std::optional<Eigen::Vector3d> centreOf(const places::VoxelMap& map, const ObjectsConfig& config,
                                        std::uint16_t c, const Eigen::Vector3d& p) {
  dsg::SceneGraph graph;
  ObjectExtractor extractor(config);
  extractor.updateAll(map, graph);
  std::optional<Eigen::Vector3d> best;
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kObjectLayer)) {
    const auto* a = graph.getNode(id).as<dsg::ObjectNodeAttributes>();
    if (!a || a->semantic_label != c) continue;
    const Eigen::Vector3d centre = a->bounding_box.center;
    if (!best || (centre - p).norm() < (*best - p).norm()) best = centre;
  }
  return best;
}

ObjectsConfig withCompletion(bool on) {
  ObjectsConfig c;
  c.floor_completion_max_m = on ? 1.0 : 0.0;
  return c;
}

// A sideboard (cabinet, 1.0 x 0.6 x 1.2 m) behind a table (0.75 m high) in a 5 x 4 m room,
// seen from the front over the table: its lower 0.7 m are hidden.
SyntheticScene tableBeforeSideboard() {
  SyntheticScene s;
  s.addRoom({0, 0, 0}, {5, 4, 2.6});
  s.addBox({1.5, 1.6, 0}, {3.5, 2.4, 0.75}, cls("table"), 10);
  s.addBox({2.0, 2.6, 0}, {3.0, 3.2, 1.2}, cls("cabinet"), 11);
  return s;
}
std::vector<Eigen::Isometry3d> frontViews() {
  std::vector<Eigen::Isometry3d> poses = lookAround({2.5, 0.6, 1.0}, 8, {20.0, 45.0});
  for (const double x : {1.8, 2.5, 3.2}) poses.push_back(lookAt({x, 0.4, 1.0}, {2.5, 2.9, 0.9}));
  return poses;
}

TEST(FloorCompletion, FloorHeightIsTheObservedFloorAroundTheBox) {
  const places::VoxelMap map = mapOf(tableBeforeSideboard(), frontViews());
  mesh::OrientedBox box;
  box.center = {2.5, 2.65, 0.95};
  box.half_extents_m = {0.5, 0.1, 0.25};
  const auto floor = floorHeightBelow(box, map, 1.0, 1.0);
  ASSERT_TRUE(floor.has_value());
  EXPECT_NEAR(*floor, 0.0, 0.05);
  // Nothing observed within the margin: no floor.
  EXPECT_FALSE(floorHeightBelow(box, places::VoxelMap{}, 1.0, 1.0).has_value());
}

TEST(FloorCompletion, HiddenLowerPartReachesTheFloor) {
  const places::VoxelMap map = mapOf(tableBeforeSideboard(), frontViews());
  const Eigen::Vector3d truth(2.5, 2.9, 0.6);
  const auto seen = centreOf(map, withCompletion(false), cls("cabinet"), truth);
  const auto completed = centreOf(map, withCompletion(true), cls("cabinet"), truth);
  ASSERT_TRUE(seen && completed);
  std::printf("sideboard seen z %.3f, completed z %.3f\n", seen->z(), completed->z());
  EXPECT_GT(seen->z() - truth.z(), 0.2);  // only the part above the table was seen
  EXPECT_NEAR(completed->z(), truth.z(), 0.08);
  EXPECT_NEAR(completed->x(), seen->x(), 1e-9);  // only the bottom face moves
  // The table itself stands on the floor, fully seen: unchanged.
  const auto table_seen = centreOf(map, withCompletion(false), cls("table"), {2.5, 2.0, 0.375});
  const auto table_completed = centreOf(map, withCompletion(true), cls("table"), {2.5, 2.0, 0.375});
  ASSERT_TRUE(table_seen && table_completed);
  EXPECT_LT((*table_seen - *table_completed).norm(), 1e-9);
}

TEST(FloorCompletion, ObjectsOnAnotherSurfaceOrOverSeenFreeSpaceStayAsSeen) {
  // A lamp (0.2 x 0.2 x 0.4 m) on a dresser (its top under the lamp and its inside are never
  // seen), a wall cabinet 1.4-2.2 m high and a box floating 0.45-0.9 m high over observed
  // free space. Every class is completed here.
  SyntheticScene s;
  s.addRoom({0, 0, 0}, {5, 4, 2.6});
  s.addBox({0.6, 2.9, 0}, {1.5, 3.6, 0.5}, cls("dresser"), 10);
  s.addBox({0.95, 3.15, 0.5}, {1.15, 3.35, 0.9}, cls("lamp"), 11);
  s.addBox({2.5, 3.6, 1.4}, {3.7, 4.0, 2.2}, cls("cabinet"), 12);
  s.addBox({3.6, 1.0, 0.45}, {4.1, 1.5, 0.9}, cls("box"), 13);
  const places::VoxelMap map = mapOf(s, lookAround({2.5, 1.8, 1.3}, 10, {-20.0, 25.0, 50.0}));
  for (const auto& [c, truth] : std::vector<std::pair<const char*, Eigen::Vector3d>>{
           {"lamp", {1.05, 3.25, 0.7}}, {"cabinet", {3.1, 3.8, 1.8}}, {"box", {3.85, 1.25, 0.675}}}) {
    ObjectsConfig every_class = withCompletion(true);
    every_class.floor_completion_classes.clear();
    const auto seen = centreOf(map, withCompletion(false), cls(c), truth);
    const auto completed = centreOf(map, every_class, cls(c), truth);
    ASSERT_TRUE(seen && completed) << c;
    EXPECT_LT((*seen - *completed).norm(), 1e-9) << c;
    EXPECT_NEAR(completed->z(), truth.z(), 0.1) << c;
  }
}

TEST(FloorCompletion, ClassesOnLegsReachTheFloorOverSeenFreeSpace) {
  // A chair's seat and back (0.45-0.9 m) whose legs are thinner than a voxel (not modelled):
  // the free space under it is seen, yet a chair stands on the floor; the same box of a class
  // without legs stays as seen (previous test).
  SyntheticScene s;
  s.addRoom({0, 0, 0}, {5, 4, 2.6});
  s.addBox({3.6, 1.0, 0.45}, {4.1, 1.5, 0.9}, cls("chair"), 13);
  const places::VoxelMap map = mapOf(s, lookAround({2.5, 1.8, 1.3}, 10, {25.0, 50.0}));
  const Eigen::Vector3d truth(3.85, 1.25, 0.45);  // the chair with its legs: 0-0.9 m
  const auto completed = centreOf(map, withCompletion(true), cls("chair"), truth);
  ASSERT_TRUE(completed);
  EXPECT_NEAR(completed->z(), truth.z(), 0.08);
  ObjectsConfig no_legs = withCompletion(true);
  no_legs.floor_completion_on_legs_classes.clear();
  const auto strict = centreOf(map, no_legs, cls("chair"), truth);
  ASSERT_TRUE(strict);
  EXPECT_NEAR(strict->z(), 0.675, 0.08);
}

TEST(FloorCompletion, ClassListAndConfigErrors) {
  const places::VoxelMap map = mapOf(tableBeforeSideboard(), frontViews());
  ObjectsConfig only_tables = withCompletion(true);
  only_tables.floor_completion_classes = {"table"};
  const auto seen = centreOf(map, withCompletion(false), cls("cabinet"), {2.5, 2.9, 0.6});
  const auto listed = centreOf(map, only_tables, cls("cabinet"), {2.5, 2.9, 0.6});
  ASSERT_TRUE(seen && listed);
  EXPECT_LT((*seen - *listed).norm(), 1e-9);
  ObjectsConfig bad;
  bad.floor_completion_on_legs_classes = {"unicorn"};
  try {
    ObjectExtractor extractor(bad);
    FAIL() << "accepted an unknown class";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("objects.floor_completion_on_legs_classes"), std::string::npos);
  }
}

}  // namespace
}  // namespace dsgx::objects
