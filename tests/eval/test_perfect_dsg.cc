// Oracle: a bundled scene's ground truth turned into a "perfect DSG" (one room per counted GT
// room with places on a grid inside it, its label as name; room edges = the GT's passable
// adjacency, uncounted rooms contracted; objects = the GT objects at their centroids) scores 1 on every matching metric
// and 0 on every error.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "dsgx/eval/metrics.h"
#include "dsgx/mesh/scene_io.h"
#include "eval_fixtures.h"

namespace dsgx::eval {
namespace {

using namespace dsgx::eval::testing;

mesh::GroundTruth bundledTruth(const std::string& name) {
  const auto scene = mesh::findBundledScene(name);
  if (!scene) throw std::runtime_error("no bundled scene " + name);
  return mesh::readGroundTruth(scene->ground_truth);
}

dsg::SceneGraph perfectDsg(const mesh::GroundTruth& gt, double spacing_m) {
  dsg::SceneGraph g;
  std::size_t n = 0;
  std::map<int, std::size_t> room_index;
  for (const auto& r : gt.rooms) {
    if (!r.counted) continue;
    Eigen::Vector2d lo = r.polygon.front(), hi = lo;
    for (const auto& p : r.polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    std::vector<std::size_t> places;
    std::map<std::pair<long, long>, std::size_t> grid;
    for (long i = 0; lo.x() + (i + 0.5) * spacing_m < hi.x(); ++i)
      for (long j = 0; lo.y() + (j + 0.5) * spacing_m < hi.y(); ++j) {
        const Eigen::Vector2d p = lo + Eigen::Vector2d(i + 0.5, j + 0.5) * spacing_m;
        if (!mesh::pointInPolygon(r.polygon, p)) continue;
        addPlace(g, n, {p.x(), p.y(), r.z_min_m + 1.0}, 0.5 * spacing_m);
        if (auto it = grid.find({i - 1, j}); it != grid.end()) addPlaceEdge(g, it->second, n);
        if (auto it = grid.find({i, j - 1}); it != grid.end()) addPlaceEdge(g, it->second, n);
        grid[{i, j}] = n;
        places.push_back(n++);
      }
    room_index[r.id] = room_index.size();
    addRoom(g, room_index[r.id], r.label, places);
  }
  // Room edges: direct passable adjacencies between counted rooms, plus, for each group of
  // uncounted rooms joined by passable openings (a hall), every pair of the counted rooms
  // that open onto the group (the perfect DSG absorbs the hall into its neighbours).
  std::map<int, int> group;  // uncounted room id -> group label (union by relabelling)
  for (const auto& r : gt.rooms)
    if (!r.counted) group[r.id] = r.id;
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& a : gt.adjacency) {
      if (!a.passable || !group.count(a.room_a) || !group.count(a.room_b)) continue;
      const int lo = std::min(group[a.room_a], group[a.room_b]);
      for (const int id : {a.room_a, a.room_b})
        if (group[id] != lo) group[id] = lo, changed = true;
    }
  }
  std::set<std::pair<int, int>> edges;
  std::map<int, std::set<int>> opening_onto;  // group -> counted rooms with a passable opening
  for (const auto& a : gt.adjacency) {
    if (!a.passable || a.room_a == a.room_b) continue;
    const bool ca = room_index.count(a.room_a) > 0, cb = room_index.count(a.room_b) > 0;
    if (ca && cb) edges.insert({std::min(a.room_a, a.room_b), std::max(a.room_a, a.room_b)});
    if (ca && group.count(a.room_b)) opening_onto[group[a.room_b]].insert(a.room_a);
    if (cb && group.count(a.room_a)) opening_onto[group[a.room_a]].insert(a.room_b);
  }
  for (const auto& [g_id, rooms] : opening_onto)
    for (const int x : rooms)
      for (const int y : rooms)
        if (x < y) edges.insert({x, y});
  for (const auto& [x, y] : edges) g.addEdge(roomId(room_index[x]), roomId(room_index[y]));
  for (std::size_t i = 0; i < gt.objects.size(); ++i)
    addObject(g, i, gt.objects[i].class_name, gt.objects[i].centroid);
  return g;
}

TEST(PerfectDsg, BundledSceneScoresOne) {
  for (const std::string name : {"studio", "apartment_2bed"}) {
    const mesh::GroundTruth gt = bundledTruth(name);
    ASSERT_GT(gt.countedRooms(), 0u);
    ObservedFloor seen;
    for (const auto& r : gt.rooms)
      if (r.counted) seen.fraction_by_room[r.id] = 1.0;
    EvalConfig cfg;
    cfg.path_pairs = 100;
    const DsgMetrics m = evaluateDsg(perfectDsg(gt, 0.25), gt, seen, cfg);
    SCOPED_TRACE(name + ": " + m.toJson().dump());
    EXPECT_EQ(m.rooms.matched, gt.countedRooms());
    EXPECT_DOUBLE_EQ(m.rooms.precision, 1.0);
    EXPECT_DOUBLE_EQ(m.rooms.coverage, 1.0);
    EXPECT_DOUBLE_EQ(m.rooms.recall, 1.0);
    EXPECT_DOUBLE_EQ(m.rooms.label_accuracy, 1.0);
    EXPECT_DOUBLE_EQ(m.rooms.connectivity_precision, 1.0);
    if (m.rooms.gt_edges) {
      EXPECT_DOUBLE_EQ(m.rooms.connectivity_recall, 1.0);
    }
    EXPECT_EQ(m.objects.count, gt.objects.size());
    EXPECT_DOUBLE_EQ(m.objects.precision, 1.0);
    EXPECT_DOUBLE_EQ(m.objects.coverage, 1.0);
    EXPECT_DOUBLE_EQ(m.objects.recall, 1.0);
    EXPECT_DOUBLE_EQ(m.objects.mean_error_m, 0.0);
    EXPECT_DOUBLE_EQ(m.objects.max_error_m, 0.0);
    EXPECT_DOUBLE_EQ(m.places.outside_fraction, 0.0);
    EXPECT_GT(m.places.paths_found, 0.0);
  }
}

}  // namespace
}  // namespace dsgx::eval
