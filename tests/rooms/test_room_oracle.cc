// The oracle: room segmentation of a generated office (and of a bundled apartment)
// against its ground-truth rooms, on places sampled from the GT navigable footprint.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth.h"
#include "dsgx/mesh/office_generator.h"
#include "dsgx/rooms/room_finder.h"
#include "dsgx/version.h"
#include "place_fixtures.h"

namespace dsgx::rooms {
namespace {

using dsg::NodeId;

struct Score {
  std::size_t dsg_rooms = 0;
  std::size_t matched = 0;  // one-to-one matches
  std::size_t gt_rooms = 0;  // counted GT rooms
  double precision() const { return dsg_rooms ? double(matched) / double(dsg_rooms) : 0.0; }
  double recall() const { return gt_rooms ? double(matched) / double(gt_rooms) : 0.0; }
};

// A DSG room is a candidate for the GT room holding most of its child places when that is at
// least half of them; candidates are matched one-to-one, largest share first.
Score scoreRooms(const dsg::SceneGraph& g, const mesh::GroundTruth& gt) {
  Score s;
  s.gt_rooms = gt.countedRooms();
  std::vector<std::tuple<std::size_t, NodeId, int>> candidates;  // places in GT room, room, gt id
  for (NodeId room : g.nodeIds(dsg::layout::kRoomLayer)) {
    ++s.dsg_rooms;
    const auto children = g.children(room);
    std::map<int, std::size_t> in_room;
    for (NodeId p : children) {
      const Eigen::Vector3d& x = g.getNode(p).attributes().position;
      for (const auto& r : gt.rooms)
        if (r.counted && mesh::pointInPolygon(r.polygon, x.head<2>())) {
          ++in_room[r.id];
          break;
        }
    }
    const auto best = std::max_element(in_room.begin(), in_room.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    if (best != in_room.end() && 2 * best->second >= children.size())
      candidates.emplace_back(best->second, room, best->first);
    const auto* gt_room = best == in_room.end() ? nullptr : gt.findRoom(best->first);
    std::printf("  %s: %zu places, %zu in GT room %d (%s)\n", dsg::symbolName(room).c_str(),
                children.size(), best == in_room.end() ? 0 : best->second,
                gt_room ? gt_room->id : -1, gt_room ? gt_room->label.c_str() : "-");
  }
  std::sort(candidates.rbegin(), candidates.rend());
  std::set<NodeId> used_room;
  std::set<int> used_gt;
  for (const auto& [count, room, gt_id] : candidates)
    if (!used_room.count(room) && !used_gt.count(gt_id)) {
      used_room.insert(room);
      used_gt.insert(gt_id);
      ++s.matched;
    }
  return s;
}

struct OracleRun {
  Score score;
  std::size_t places = 0;
  double update_ms = 0.0;
  std::optional<double> threshold_m;
};

OracleRun segment(const mesh::GroundTruth& gt) {
  auto fixture = test::placesFromFootprint(gt.footprint, gt.robot.radius_m, 0.3, 1.0);
  RoomFinder finder;
  const auto t0 = std::chrono::steady_clock::now();
  const RoomUpdateStats stats = finder.update(fixture.graph);
  const auto t1 = std::chrono::steady_clock::now();
  OracleRun run;
  run.places = fixture.num_places;
  run.update_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  run.threshold_m = stats.threshold_m;
  run.score = scoreRooms(fixture.graph, gt);
  std::printf("places %zu, rooms %zu, GT rooms %zu, matched %zu (precision %.2f, recall %.2f), "
              "threshold %.2f m, update %.1f ms\n",
              run.places, run.score.dsg_rooms, run.score.gt_rooms, run.score.matched,
              run.score.precision(), run.score.recall(), stats.threshold_m.value_or(-1.0),
              run.update_ms);
  for (const auto& step : finder.lastSegmentation()->sweep)
    std::printf("  t %.2f: %zu\n", step.threshold_m, step.num_components);
  return run;
}

TEST(RoomOracle, GeneratedOfficeAgainstGroundTruth) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    mesh::OfficeConfig config;
    config.area_m2 = 300.0;
    config.seed = seed;
    const mesh::Scene scene = mesh::generateOffice(config);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const OracleRun run = segment(scene.ground_truth);
    EXPECT_GE(run.score.precision(), 0.9);
    EXPECT_GE(run.score.recall(), 0.75);
  }
}

TEST(RoomOracle, BundledApartmentAgainstGroundTruth) {
  const auto path = std::filesystem::path(kSourceDir) / "scenes" / "apartment_2bed.gt.json";
  const mesh::GroundTruth gt = mesh::readGroundTruth(path);
  const OracleRun run = segment(gt);
  EXPECT_GE(run.score.precision(), 0.9);
  EXPECT_GE(run.score.recall(), 0.75);
}

}  // namespace
}  // namespace dsgx::rooms
