// Procedural office generator: designed properties of the floor plan, the furniture and the
// ground truth, determinism and config errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "dsgx/core/error.h"
#include "dsgx/mesh/ground_truth_builder.h"
#include "dsgx/mesh/office_generator.h"

namespace dsgx::mesh {
namespace {

struct Case {
  double area_m2;
  std::uint64_t seed;
  const char* shape = "auto";
};

std::string caseName(const testing::TestParamInfo<Case>& info) {
  return "a" + std::to_string(static_cast<int>(info.param.area_m2)) + "_s" +
         std::to_string(info.param.seed) + "_" + info.param.shape;
}

// Each generated office once per test binary.
const Scene& office(double area_m2, std::uint64_t seed, const std::string& shape = "auto") {
  static std::map<std::tuple<int, std::uint64_t, std::string>, std::unique_ptr<Scene>> cache;
  auto& slot = cache[{static_cast<int>(area_m2), seed, shape}];
  if (!slot) {
    OfficeConfig cfg;
    cfg.area_m2 = area_m2;
    cfg.seed = seed;
    cfg.shape = shape;
    slot = std::make_unique<Scene>(generateOffice(cfg));
  }
  return *slot;
}

Eigen::AlignedBox2d roomBox(const GtRoom& room) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : room.polygon) box.extend(p);
  return box;
}

double signedArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2.0;
}

class OfficeGeneratorTest : public testing::TestWithParam<Case> {
 protected:
  const Scene& scene() const {
    return office(GetParam().area_m2, GetParam().seed, GetParam().shape);
  }
  const GroundTruth& gt() const { return scene().ground_truth; }
};

TEST_P(OfficeGeneratorTest, NameAndTotalAreaMatchTheRequest) {
  const Case c = GetParam();
  EXPECT_EQ(scene().name, "office_" + std::to_string(static_cast<int>(c.area_m2)) + "_s" +
                              std::to_string(c.seed));
  double total = 0.0;
  for (const GtRoom& room : gt().rooms) total += room.area_m2;
  EXPECT_NEAR(total, c.area_m2, 0.15 * c.area_m2);
  if (std::string(c.shape) == "l_shape") {
    // An L-shaped plate does not fill its bounding box.
    Eigen::AlignedBox2d box;
    for (const GtRoom& room : gt().rooms) box.extend(roomBox(room));
    EXPECT_LT(total, 0.95 * box.volume());
  }
}

TEST_P(OfficeGeneratorTest, RoomsAreCounterClockwiseAndDoNotOverlap) {
  const auto& rooms = gt().rooms;
  ASSERT_GE(rooms.size(), GetParam().area_m2 < 80 ? 3u : 5u);
  for (const GtRoom& room : rooms) {
    EXPECT_GT(signedArea(room.polygon), 0.0) << room.name;
    EXPECT_NEAR(room.area_m2, polygonArea(room.polygon), 1e-6) << room.name;
    EXPECT_EQ(room.counted, room.area_m2 >= 3.0) << room.name;
    EXPECT_DOUBLE_EQ(room.z_min_m, 0.0);
    EXPECT_DOUBLE_EQ(room.z_max_m, 2.7);
  }
  for (std::size_t i = 0; i < rooms.size(); ++i)
    for (std::size_t j = i + 1; j < rooms.size(); ++j) {
      // The rooms are axis-aligned rectangles, so their boxes are the polygons.
      const Eigen::AlignedBox2d overlap = roomBox(rooms[i]).intersection(roomBox(rooms[j]));
      const double area = overlap.isEmpty() ? 0.0 : overlap.volume();
      EXPECT_LT(area, 1e-6) << rooms[i].name << " / " << rooms[j].name;
    }
}

TEST_P(OfficeGeneratorTest, EveryObjectLiesInExactlyOneRoom) {
  ASSERT_FALSE(gt().objects.empty());
  for (const GtObject& obj : gt().objects) {
    int inside = 0;
    for (const GtRoom& room : gt().rooms)
      if (pointInPolygon(room.polygon, obj.centroid.head<2>())) ++inside;
    EXPECT_EQ(inside, 1) << obj.name;
    EXPECT_NE(obj.room, -1) << obj.name;
  }
}

TEST_P(OfficeGeneratorTest, ObjectsDoNotOverlap) {
  struct Item {
    Eigen::AlignedBox3f box;
    const std::string* name;
  };
  std::vector<Item> items;
  for (const Instance& inst : scene().instances())
    if (!isStructure(inst.class_id)) items.push_back({inst.bounds(), &inst.name});
  std::sort(items.begin(), items.end(),
            [](const Item& a, const Item& b) { return a.box.min().x() < b.box.min().x(); });
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = i + 1; j < items.size(); ++j) {
      if (items[j].box.min().x() >= items[i].box.max().x()) break;
      const Eigen::AlignedBox3f overlap = items[i].box.intersection(items[j].box);
      if (overlap.isEmpty()) continue;
      const float smaller = std::min(items[i].box.volume(), items[j].box.volume());
      EXPECT_LT(overlap.volume(), 0.02f * smaller + 1e-6f)
          << *items[i].name << " / " << *items[j].name;
    }
}

TEST_P(OfficeGeneratorTest, EveryCountedRoomIsReachable) {
  const NavigableFootprint& fp = gt().footprint;
  ASSERT_FALSE(fp.empty());
  ASSERT_TRUE(gt().start.has_value());
  EXPECT_TRUE(fp.navigable(gt().start->position.head<2>()));
  const GtRoom* start_room = gt().roomAt(gt().start->position + Eigen::Vector3d(0, 0, 0.1));
  ASSERT_NE(start_room, nullptr);
  EXPECT_EQ(start_room->label, "corridor");
  for (const GtRoom& room : gt().rooms) {
    if (!room.counted) continue;
    const Eigen::AlignedBox2d box = roomBox(room);
    const int x0 = std::max(0, static_cast<int>((box.min().x() - fp.origin.x()) / fp.resolution_m));
    const int x1 = std::min(fp.width - 1,
                            static_cast<int>((box.max().x() - fp.origin.x()) / fp.resolution_m));
    const int y0 = std::max(0, static_cast<int>((box.min().y() - fp.origin.y()) / fp.resolution_m));
    const int y1 = std::min(fp.height - 1,
                            static_cast<int>((box.max().y() - fp.origin.y()) / fp.resolution_m));
    int cells = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p =
            fp.origin + Eigen::Vector2d((x + 0.5) * fp.resolution_m, (y + 0.5) * fp.resolution_m);
        if (fp.cells[static_cast<std::size_t>(y) * fp.width + x] && box.contains(p)) ++cells;
      }
    // A robot reaches well into the room, not just the door threshold.
    const double reachable_m2 = cells * fp.resolution_m * fp.resolution_m;
    EXPECT_GT(reachable_m2, std::min(1.0, 0.1 * room.area_m2)) << room.name;
  }
}

TEST_P(OfficeGeneratorTest, DoorsMatchAdjacencyAndConnectEveryRoom) {
  std::size_t door_instances = 0;
  const ClassId door = classFromName("door");
  for (const Instance& inst : scene().instances())
    if (inst.class_id == door) ++door_instances;
  std::size_t via_door = 0;
  std::map<int, int> doors_per_room;
  for (const GtAdjacency& adj : gt().adjacency) {
    EXPECT_TRUE(adj.via == "door" || adj.via == "opening") << adj.via;
    EXPECT_TRUE(adj.passable);
    ASSERT_NE(gt().findRoom(adj.room_a), nullptr);
    ASSERT_NE(gt().findRoom(adj.room_b), nullptr);
    if (adj.via != "door") continue;
    ++via_door;
    ++doors_per_room[adj.room_a];
    EXPECT_EQ(gt().findRoom(adj.room_b)->label, "corridor");
  }
  EXPECT_EQ(door_instances, via_door);
  for (const GtRoom& room : gt().rooms) {
    if (room.label != "corridor") {
      EXPECT_GE(doors_per_room[room.id], 1) << room.name;
    }
  }
}

TEST_P(OfficeGeneratorTest, ProgrammeHasTheUsualRooms) {
  std::map<std::string, int> labels;
  for (const GtRoom& room : gt().rooms) ++labels[room.label];
  EXPECT_GE(labels["corridor"], 1);
  EXPECT_GE(labels["office"], 1);
  EXPECT_GE(labels["bathroom"], 1);
  if (GetParam().area_m2 < 200) return;  // small floors: SmallFloorIsACorridorWithTwoToFourRooms
  EXPECT_GE(labels["kitchen"], 1);
  EXPECT_GE(labels["meeting_room"], 1);
  if (GetParam().area_m2 >= 1500) {
    EXPECT_GE(labels["open_office"], 1);
    EXPECT_GE(labels["storage"], 1);
  }
  std::map<std::string, int> classes;
  for (const auto& [name, count] : scene().instancesPerClass()) classes[name] = static_cast<int>(count);
  for (const char* cls : {"wall", "floor", "ceiling", "door", "desk", "chair", "monitor", "toilet",
                          "sink", "refrigerator", "counter"})
    EXPECT_GE(classes[cls], 1) << cls;
}

INSTANTIATE_TEST_SUITE_P(Areas, OfficeGeneratorTest,
                         testing::Values(Case{60, 1}, Case{80, 1}, Case{80, 2}, Case{100, 3},
                                         Case{200, 1}, Case{200, 7}, Case{600, 1}, Case{600, 7},
                                         Case{1500, 3, "l_shape"}, Case{3000, 1}),
                         caseName);

// The smallest floors (one spine corridor between two room bands, e.g. for an end-to-end
// exploration that must find every room): one corridor, 2-4 furnished rooms, each with its
// own door to the corridor.
TEST(OfficeGenerator, SmallFloorIsACorridorWithTwoToFourRooms) {
  for (const double area : {50.0, 60.0, 80.0}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const GroundTruth& gt = office(area, seed).ground_truth;
      const std::string where = "area " + std::to_string(area) + " seed " + std::to_string(seed);
      int corridors = 0, rooms = 0;
      std::map<int, int> doors, objects;
      for (const GtAdjacency& adj : gt.adjacency)
        if (adj.via == "door") ++doors[adj.room_a];
      for (const GtObject& obj : gt.objects) ++objects[obj.room];
      for (const GtRoom& room : gt.rooms) {
        EXPECT_TRUE(room.counted) << where << ": " << room.name;
        if (room.label == "corridor") {
          ++corridors;
          continue;
        }
        ++rooms;
        EXPECT_EQ(doors[room.id], 1) << where << ": " << room.name;
        EXPECT_GE(objects[room.id], 1) << where << ": " << room.name << " has no furniture";
        EXPECT_GE(room.area_m2, 3.0 * 2.4) << where << ": " << room.name;
      }
      EXPECT_EQ(corridors, 1) << where;
      EXPECT_GE(rooms, 2) << where;
      EXPECT_LE(rooms, 4) << where;
    }
  }
}

TEST(OfficeGenerator, DefaultOfficeHasTwelveRoomsAndHundredObjects) {
  for (std::uint64_t seed : {1u, 7u}) {
    const GroundTruth& gt = office(600, seed).ground_truth;
    EXPECT_GE(gt.countedRooms(), 12u) << seed;
    EXPECT_GE(gt.objects.size(), 100u) << seed;
  }
}

TEST(OfficeGenerator, SameSeedGivesIdenticalGeometry) {
  OfficeConfig cfg;
  cfg.area_m2 = 200;
  cfg.seed = 7;
  const Scene again = generateOffice(cfg);
  const Scene& first = office(200, 7);
  ASSERT_EQ(again.instances().size(), first.instances().size());
  for (std::size_t i = 0; i < again.instances().size(); ++i) {
    const Instance& a = again.instances()[i];
    const Instance& b = first.instances()[i];
    ASSERT_EQ(a.name, b.name);
    ASSERT_EQ(a.class_id, b.class_id);
    ASSERT_EQ(a.vertices.size(), b.vertices.size()) << a.name;
    ASSERT_EQ(a.triangles, b.triangles) << a.name;
    for (std::size_t k = 0; k < a.vertices.size(); ++k)
      ASSERT_EQ(a.vertices[k], b.vertices[k]) << a.name;
  }
}

TEST(OfficeGenerator, DifferentSeedGivesDifferentGeometry) {
  const Scene& a = office(600, 1);
  const Scene& b = office(600, 7);
  bool differ = a.instances().size() != b.instances().size();
  for (std::size_t i = 0; !differ && i < a.instances().size(); ++i)
    differ = a.instances()[i].vertices != b.instances()[i].vertices;
  EXPECT_TRUE(differ);
}

TEST(OfficeGenerator, DISABLED_Figures) {
  for (double area : {200.0, 600.0, 3000.0, 10000.0}) {
    OfficeConfig cfg;
    cfg.area_m2 = area;
    const auto t0 = std::chrono::steady_clock::now();
    Scene s = generateOffice(cfg);
    const auto t1 = std::chrono::steady_clock::now();
    s.ground_truth.objects.clear();
    s.ground_truth.footprint = {};
    completeGroundTruth(s, GroundTruthConfig{});
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("area %.0f: rooms %zu objects %zu instances %zu triangles %zu total %.3f s gt %.3f s footprint %.1f m2\n",
                area, s.ground_truth.rooms.size(), s.ground_truth.objects.size(), s.instances().size(),
                s.triangleCount(), std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count(), s.ground_truth.footprint.areaM2());
  }
}

// Expects generateOffice (or loading the JSON) to throw InputError naming `key`.
void expectConfigError(const nlohmann::json& j, const std::string& key) {
  try {
    OfficeConfig cfg;
    config::loadConfig(cfg, j, "generator");
    generateOffice(cfg);
    ADD_FAILURE() << "no error for " << j.dump();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(OfficeGenerator, ConfigErrorsNameTheKey) {
  expectConfigError({{"area_m2", 10}}, "area_m2");
  expectConfigError({{"area_m2", 45}}, "area_m2");
  expectConfigError({{"area_m2", 1e6}}, "area_m2");
  expectConfigError({{"seed", -5}}, "seed");
  expectConfigError({{"seed", "abc"}}, "seed");
  expectConfigError({{"shape", "round"}}, "shape");
  expectConfigError({{"door_height_m", 2.9}}, "door_height_m");
  expectConfigError({{"room_depth_min_m", 6.5}, {"room_depth_max_m", 5.0}}, "room_depth_min_m");
  expectConfigError({{"corridor_width_m", 0.5}}, "corridor_width_m");
  expectConfigError({{"area_m2s", 100}}, "area_m2s");

  OfficeConfig cfg;
  cfg.area_m2 = 10;
  try {
    generateOffice(cfg);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("generator.area_m2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dsgx::mesh
