// Places layer tests. Oracles: an analytic two-room scene with a doorway (distances to the
// walls known in closed form) mapped through the front end from synthetic frames; a batch
// extraction of the same GVD for the incremental updates; an analytic box TSDF for removals;
// the studio's ground truth (rooms, navigable footprint) for a run with the real sensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/distance_oracle.h"
#include "dsgx/places/front_end.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/places/place_queries.h"
#include "dsgx/render/sensor.h"
#include "map_test_util.h"
#include "synthetic_frames.h"

namespace dsgx::places {
namespace {

using dsg::NodeId;
using Eigen::Vector3d;

// Two 3.9 x 4 x 2.5 m rooms side by side, split by a 0.2 m wall at x in [3.9, 4.1] with a
// 2.0 m high doorway at y in [door_lo, door_hi] (1.0 m wide by default).
struct TwoRooms {
  static constexpr double kLength = 8.0, kWidth = 4.0, kHeight = 2.5;
  static constexpr double kWallLo = 3.9, kWallHi = 4.1;
  static constexpr double kDoorTop = 2.0;
  double door_lo = 1.5, door_hi = 2.5;

  std::vector<oracle::Box> wallParts() const {
    return {{{kWallLo, 0, 0}, {kWallHi, door_lo, kHeight}},
            {{kWallLo, door_hi, 0}, {kWallHi, kWidth, kHeight}},
            {{kWallLo, door_lo, kDoorTop}, {kWallHi, door_hi, kHeight}}};
  }
  testing::SyntheticScene scene() const {
    testing::SyntheticScene s;
    s.addRoom({0, 0, 0}, {kLength, kWidth, kHeight});
    std::uint32_t instance = 2;
    for (const oracle::Box& b : wallParts())
      s.addBox(b.lo, b.hi, testing::SyntheticScene::cls("wall"), instance++);
    return s;
  }
  // Distance from an interior point to the nearest surface (room faces, wall parts) [m].
  double clearance(const Vector3d& p) const {
    double d = std::min({p.x(), kLength - p.x(), p.y(), kWidth - p.y(), p.z(), kHeight - p.z()});
    for (const oracle::Box& b : wallParts()) {
      const Vector3d q = p.cwiseMax(b.lo).cwiseMin(b.hi);
      d = std::min(d, (q - p).norm());
    }
    return d;
  }
  bool interior(const Vector3d& p) const {
    if (p.x() <= 0 || p.x() >= kLength || p.y() <= 0 || p.y() >= kWidth || p.z() <= 0 ||
        p.z() >= kHeight)
      return false;
    for (const oracle::Box& b : wallParts())
      if (b.contains(p)) return false;
    return true;
  }
  std::vector<Eigen::Isometry3d> poses() const {
    std::vector<Eigen::Isometry3d> out;
    for (const Vector3d& c : {Vector3d(2.0, 2.0, 1.2), Vector3d(4.0, 2.0, 1.2), Vector3d(6.0, 2.0, 1.2)}) {
      const auto p = testing::lookAround(c, 8, {0.0, 35.0, -35.0});
      out.insert(out.end(), p.begin(), p.end());
    }
    return out;
  }
};

FrontEndConfig frontEndConfig() {
  FrontEndConfig c;
  c.map.voxel_size_m = 0.10;
  c.mesh_every_n_frames = 1000;  // the mesh is not under test
  // Floor seen at grazing incidence from far away (the doorway, the other room) gets projective
  // TSDF values beyond the site band, which removes floor sites from the ESDF; keep the range
  // to what each viewpoint sees at a steep enough angle.
  c.map.max_integration_range_m = 3.2;
  return c;
}

struct Mapped {
  std::vector<render::Frame> frames;
  std::vector<Vector3d> sensors;
};

Mapped mapFrames(const TwoRooms& rooms) {
  Mapped out;
  const testing::SyntheticScene scene = rooms.scene();
  const render::Intrinsics k = testing::intrinsics(160, 120, 90.0);
  for (const Eigen::Isometry3d& T : rooms.poses()) {
    out.frames.push_back(scene.render(k, T, 10.0));
    out.sensors.push_back(T.translation());
  }
  return out;
}

const Mapped& twoRoomFrames() {
  static const Mapped m = mapFrames(TwoRooms{});
  return m;
}

// Every place-place edge as (lo, hi, weight), sorted.
std::vector<std::tuple<NodeId, NodeId, double>> placeEdges(const dsg::SceneGraph& g) {
  std::vector<std::tuple<NodeId, NodeId, double>> out;
  for (const dsg::EdgeKey& e : g.intraLayerEdges(dsg::layout::kPlaceLayer))
    out.emplace_back(e.lo, e.hi, g.getEdge(e.lo, e.hi).attributes.weight);
  return out;
}

const dsg::PlaceNodeAttributes& place(const dsg::SceneGraph& g, NodeId id) {
  return *g.getNode(id).as<dsg::PlaceNodeAttributes>();
}

// Connected components of the places layer: place -> component label.
std::map<NodeId, int> components(const dsg::SceneGraph& g) {
  std::map<NodeId, int> label;
  int next = 0;
  for (const NodeId start : g.nodeIds(dsg::layout::kPlaceLayer)) {
    if (label.count(start)) continue;
    std::vector<NodeId> stack{start};
    label[start] = next;
    while (!stack.empty()) {
      const NodeId n = stack.back();
      stack.pop_back();
      for (const NodeId m : g.neighbours(n))
        if (!label.count(m)) label[m] = next, stack.push_back(m);
    }
    ++next;
  }
  return label;
}

// Whether the places satisfying `in` form one connected set through edges among themselves.
template <typename Pred>
bool inducedConnected(const dsg::SceneGraph& g, Pred in) {
  std::vector<NodeId> members;
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer))
    if (in(place(g, id).position)) members.push_back(id);
  if (members.empty()) return false;
  std::set<NodeId> seen{members.front()};
  std::vector<NodeId> stack{members.front()};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    for (const NodeId m : g.neighbours(n))
      if (in(place(g, m).position) && seen.insert(m).second) stack.push_back(m);
  }
  return seen.size() == members.size();
}

// Every place of `a` within `radius` of some place of `b`; returns the worst distance.
double worstCover(const dsg::SceneGraph& a, const dsg::SceneGraph& b) {
  double worst = 0.0;
  for (const NodeId ia : a.nodeIds(dsg::layout::kPlaceLayer)) {
    double best = 1e9;
    for (const NodeId ib : b.nodeIds(dsg::layout::kPlaceLayer))
      best = std::min(best, (place(a, ia).position - place(b, ib).position).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

// Position hysteresis (places.position_hysteresis_basis_points). Oracle: the rule itself, checked
// against the ESDF after every update — a place that stayed has at most `margin` basis points
// fewer than its cluster's best voxel; a place that moved stands at its cluster's best voxel, and
// its old voxel left the cluster or fell more than `margin` below the best — beside an extractor
// without hysteresis fed the same ESDF states. A pillar in an analytic room jitters by a few
// centimetres (a sensor's noise: the best voxels flip) and then moves by 1 m (a real change).
struct HysteresisCount {
  std::size_t moves = 0;      // kept ids whose voxel changed
  std::size_t violations = 0;  // places breaking the rule
};

int basisPoints(const EsdfIntegrator& esdf, const GlobalIndex& v) {
  return esdf.layer().findVoxel(v)->num_basis_points;
}

// The most basis points of any voxel in place `id`'s GVD cluster.
int bestBasisPoints(const PlaceExtractor& ex, const EsdfIntegrator& esdf, NodeId id) {
  int best = 0;
  for (const GlobalIndex& v : ex.placeVoxels(id)) best = std::max(best, basisPoints(esdf, v));
  return best;
}

HysteresisCount checkHysteresis(const PlaceExtractor& ex, const EsdfIntegrator& esdf,
                                const dsg::SceneGraph& g, const std::map<NodeId, GlobalIndex>& before,
                                int margin) {
  const GridGeometry& geo = esdf.geometry();
  auto basis = [&](const GlobalIndex& v) { return basisPoints(esdf, v); };
  HysteresisCount out;
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto old = before.find(id);
    if (old == before.end()) continue;
    const std::vector<GlobalIndex> cluster = ex.placeVoxels(id);
    const int best = bestBasisPoints(ex, esdf, id);
    const GlobalIndex now = geo.globalIndexOf(place(g, id).position);
    if (now == old->second) {
      if (margin >= 0 && basis(now) < best - margin) ++out.violations;
      continue;
    }
    ++out.moves;
    const bool old_in_cluster = std::binary_search(cluster.begin(), cluster.end(), old->second);
    const bool keepable = margin >= 0 && old_in_cluster && basis(old->second) >= best - margin;
    if (basis(now) != best || keepable) ++out.violations;
  }
  return out;
}

std::map<NodeId, GlobalIndex> placeVoxelsById(const dsg::SceneGraph& g, const GridGeometry& geo) {
  std::map<NodeId, GlobalIndex> out;
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer))
    out.emplace(id, geo.globalIndexOf(place(g, id).position));
  return out;
}

TEST(PlaceExtractorTest, PositionHysteresisKeepsPlacesThroughNoiseNotThroughMoves) {
  const GridGeometry geo{0.10, 8};
  const double trunc = 0.3;
  const oracle::BoxScene room = oracle::roomScene({5.0, 4.0, 2.4}, 0.2, true);
  const auto blocks = oracle::blocksOverlapping(geo, room.region);
  Layer<TsdfVoxel> tsdf(geo);
  EsdfIntegrator esdf(geo, EsdfConfig{});
  PlacesConfig off_cfg;
  off_cfg.position_hysteresis_basis_points = -1;
  const PlacesConfig on_cfg;
  ASSERT_GE(on_cfg.position_hysteresis_basis_points, 0);
  PlaceExtractor off(off_cfg), on(on_cfg);
  dsg::SceneGraph g_off, g_on;
  const Vector3d sensor(2.5, 2.0, 1.2);
  auto step = [&](double pillar_x, std::uint64_t stamp) {
    oracle::BoxScene scene = room;
    scene.solids.push_back({{pillar_x, 1.2, 0.0}, {pillar_x + 0.5, 1.7, 2.4}});
    oracle::writeTsdf(scene, trunc, blocks, tsdf);
    esdf.update(tsdf, blocks);
    const auto before_off = placeVoxelsById(g_off, geo), before_on = placeVoxelsById(g_on, geo);
    off.update(esdf, g_off, sensor, stamp);
    on.update(esdf, g_on, sensor, stamp);
    return std::pair{checkHysteresis(off, esdf, g_off, before_off, -1),
                     checkHysteresis(on, esdf, g_on, before_on, on_cfg.position_hysteresis_basis_points)};
  };
  step(1.5, 0);
  ASSERT_GT(g_on.numNodes(dsg::layout::kPlaceLayer), 10u);
  HysteresisCount noise_off, noise_on;
  const double jitter_m[] = {0.03, -0.02, 0.04, 0.0, -0.03, 0.02, 0.05, -0.01, 0.03, 0.0};
  for (std::size_t i = 0; i < std::size(jitter_m); ++i) {
    const auto [a, b] = step(1.5 + jitter_m[i], i + 1);
    noise_off.moves += a.moves, noise_off.violations += a.violations;
    noise_on.moves += b.moves, noise_on.violations += b.violations;
  }
  std::printf("pillar jitter: %zu one-voxel-or-more moves without hysteresis, %zu with "
              "(violations %zu / %zu); %zu places\n", noise_off.moves, noise_on.moves,
              noise_off.violations, noise_on.violations, g_on.numNodes(dsg::layout::kPlaceLayer));
  ASSERT_GT(noise_off.moves, 0u) << "the jitter must flip some best voxels";
  EXPECT_EQ(noise_off.violations, 0u);
  EXPECT_EQ(noise_on.violations, 0u);
  EXPECT_LT(noise_on.moves * 2, noise_off.moves);

  const auto [moved_off, moved_on] = step(2.5, 100);  // the pillar really moves by 1 m
  std::printf("pillar moved 1 m: %zu moves without hysteresis, %zu with (violations %zu)\n",
              moved_off.moves, moved_on.moves, moved_on.violations);
  EXPECT_GT(moved_on.moves, 0u);
  EXPECT_EQ(moved_on.violations, 0u);
  for (const NodeId id : g_on.nodeIds(dsg::layout::kPlaceLayer))
    EXPECT_TRUE(esdf.gvd().contains(geo.globalIndexOf(place(g_on, id).position)));
  dsg::SceneGraph batch;
  PlaceExtractor bx(on_cfg);
  bx.extractAll(esdf, batch);
  EXPECT_LE(worstCover(g_on, batch), on_cfg.compression_distance_m + 0.1);
  EXPECT_LE(worstCover(batch, g_on), on_cfg.compression_distance_m + 0.1);

  // The final re-extraction (extractAll, the session's finish) has no hysteresis: after more
  // jitter has left places kept off their clusters' best voxels, every place stands at its best.
  auto offBest = [&]() {
    std::size_t n = 0;
    for (const NodeId id : g_on.nodeIds(dsg::layout::kPlaceLayer)) {
      const GlobalIndex at = geo.globalIndexOf(place(g_on, id).position);
      n += basisPoints(esdf, at) < bestBasisPoints(on, esdf, id) ? 1 : 0;
    }
    return n;
  };
  for (std::size_t i = 0; i < std::size(jitter_m); ++i) step(2.5 + jitter_m[i], 101 + i);
  EXPECT_GT(offBest(), 0u) << "the jitter must leave some places kept off their best voxels";
  on.extractAll(esdf, g_on, 200);
  EXPECT_EQ(offBest(), 0u);
}

// Constructing an extractor from `c` throws an InputError that names `key`.
void expectRejectedNaming(const PlacesConfig& c, const std::string& key) {
  try {
    PlaceExtractor e(c);
    ADD_FAILURE() << "no throw for " << key;
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find(key), std::string::npos) << err.what();
  }
}

TEST(PlacesConfigTest, RejectsBadValuesNamingTheKey) {
  PlacesConfig c;
  c.compression_distance_m = -1;
  expectRejectedNaming(c, "places.compression_distance_m");
  PlacesConfig m;
  m.min_component_size = 0;
  EXPECT_THROW(PlaceExtractor{m}, InputError);
  PlacesConfig h;
  h.position_hysteresis_basis_points = -2;
  expectRejectedNaming(h, "places.position_hysteresis_basis_points");
}

TEST(PlaceQueriesTest, NearestAndContainingPlace) {
  dsg::SceneGraph g;
  EXPECT_FALSE(findNearestPlace(g, Vector3d::Zero()));
  auto add = [&](std::uint64_t i, Vector3d p, double r) {
    dsg::PlaceNodeAttributes a;
    a.position = p;
    a.distance = r;
    g.addNode(dsg::layout::kPlaceLayer, dsg::NodeSymbol('p', i), a);
  };
  add(0, {0, 0, 0}, 1.0);   // big sphere
  add(1, {1.5, 0, 0}, 0.2); // small sphere, nearer to (1.2, 0, 0) but not containing it
  EXPECT_EQ(*findNearestPlace(g, {0.9, 0, 0}), NodeId(dsg::NodeSymbol('p', 0)));  // contained
  EXPECT_EQ(*findNearestPlace(g, {1.45, 0, 0}), NodeId(dsg::NodeSymbol('p', 1)));
  EXPECT_EQ(*findNearestPlace(g, {3, 0, 0}), NodeId(dsg::NodeSymbol('p', 1)));  // nearest centre
  EXPECT_FALSE(placeContaining(g, {3, 0, 0}));
  EXPECT_EQ(*placeContaining(g, {0.5, 0, 0}), NodeId(dsg::NodeSymbol('p', 0)));
}

// (oracle) The two-room scene mapped from the rooms' centres and the doorway.
class TwoRoomPlacesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Mapped& m = twoRoomFrames();
    fe_ = new FrontEnd(frontEndConfig());
    graph_ = new dsg::SceneGraph();
    graph2_ = new dsg::SceneGraph();
    PlaceExtractor ex, ex2;
    for (std::size_t i = 0; i < m.frames.size(); ++i) {
      esdf_s_ += fe_->processFrame(m.frames[i]).esdf_s;
      const PlaceUpdateStats s = ex.update(fe_->esdf(), *graph_, m.sensors[i], i);
      ex2.update(fe_->esdf(), *graph2_, m.sensors[i], i);  // determinism
      removed_ += s.removed;
      kept_ += s.kept;
      resynced_ = resynced_ || s.resynced;
      consistent_ = consistent_ && s.places == graph_->numNodes(dsg::layout::kPlaceLayer);
      region_cells_ += s.region_cells;
      candidates_ += s.candidate_voxels;
      total_s_ += s.elapsed_s;
      max_s_ = std::max(max_s_, s.elapsed_s);
    }
  }
  static void TearDownTestSuite() {
    delete fe_;
    delete graph_;
    delete graph2_;
  }
  static FrontEnd* fe_;
  static dsg::SceneGraph* graph_;
  static dsg::SceneGraph* graph2_;
  static std::size_t removed_, kept_;
  static bool resynced_, consistent_;
  static double total_s_, max_s_, esdf_s_;
  static std::size_t region_cells_, candidates_;
};
FrontEnd* TwoRoomPlacesTest::fe_ = nullptr;
dsg::SceneGraph* TwoRoomPlacesTest::graph_ = nullptr;
dsg::SceneGraph* TwoRoomPlacesTest::graph2_ = nullptr;
std::size_t TwoRoomPlacesTest::removed_ = 0;
std::size_t TwoRoomPlacesTest::kept_ = 0;
bool TwoRoomPlacesTest::resynced_ = false;
bool TwoRoomPlacesTest::consistent_ = true;
double TwoRoomPlacesTest::total_s_ = 0.0;
double TwoRoomPlacesTest::max_s_ = 0.0;
double TwoRoomPlacesTest::esdf_s_ = 0.0;
std::size_t TwoRoomPlacesTest::region_cells_ = 0;
std::size_t TwoRoomPlacesTest::candidates_ = 0;

TEST_F(TwoRoomPlacesTest, PlacesLieInFreeSpaceWithTheirClearance) {
  const TwoRooms rooms;
  const dsg::SceneGraph& g = *graph_;
  const auto ids = g.nodeIds(dsg::layout::kPlaceLayer);
  const double n = static_cast<double>(twoRoomFrames().frames.size());
  std::printf("two rooms: %zu places, %zu place edges, %zu GVD voxels; update mean %.2f ms, max "
              "%.2f ms (ESDF + GVD mean %.2f ms); mean region %.0f cells, %.0f GVD voxels\n",
              ids.size(), placeEdges(g).size(), fe_->gvd().size(), 1e3 * total_s_ / n,
              1e3 * max_s_, 1e3 * esdf_s_ / n, region_cells_ / n, candidates_ / n);
  ASSERT_GT(ids.size(), 20u);
  // The ESDF's own error (projective TSDF near corners, up to ~2 voxels) bounds the agreement:
  // every place within 0.3 m of its analytic clearance, 98 % within 0.15 m.
  double worst = 0.0;
  std::size_t close = 0;
  for (const NodeId id : ids) {
    const auto& a = place(g, id);
    ASSERT_TRUE(rooms.interior(a.position)) << dsg::symbolName(id) << " at " << a.position.transpose();
    const double truth = rooms.clearance(a.position);
    worst = std::max(worst, std::fabs(truth - a.distance));
    close += std::fabs(truth - a.distance) <= 0.15;
    EXPECT_NEAR(a.distance, truth, 0.3) << dsg::symbolName(id) << " at " << a.position.transpose();
    EXPECT_GE(truth, 0.1) << dsg::symbolName(id) << " at " << a.position.transpose();
    EXPECT_GE(a.num_basis_points, 2u);
    EXPECT_TRUE(fe_->gvd().contains(fe_->esdf().geometry().globalIndexOf(a.position)));
  }
  std::printf("worst |distance - analytic clearance| %.3f m; %zu / %zu within 0.15 m\n", worst,
              close, ids.size());
  EXPECT_GE(close, 0.98 * ids.size());
}

// The places of `rooms` form one graph whose edges keep off the walls (weights = the analytic
// clearance along them within the ESDF's error), each room's places connected among themselves
// and at least one edge through the doorway.
void expectConnectedOnlyThroughTheDoor(const TwoRooms& rooms, const dsg::SceneGraph& g) {
  const double mid = 0.5 * (TwoRooms::kWallLo + TwoRooms::kWallHi);
  EXPECT_TRUE(inducedConnected(g, [&](const Vector3d& p) { return p.x() < mid; }));
  EXPECT_TRUE(inducedConnected(g, [&](const Vector3d& p) { return p.x() >= mid; }));
  std::size_t crossing = 0, close = 0;
  const auto edges = placeEdges(g);
  for (const auto& [a, b, w] : edges) {
    const Vector3d pa = place(g, a).position, pb = place(g, b).position;
    // No edge passes through a wall: every point of it has positive analytic clearance, and
    // its weight is the clearance along it (within the ESDF's error).
    double min_truth = 1e9;
    for (int i = 0; i <= 50; ++i) {
      const Vector3d q = pa + (pb - pa) * (i / 50.0);
      ASSERT_TRUE(rooms.interior(q)) << "edge through a wall at " << q.transpose();
      min_truth = std::min(min_truth, rooms.clearance(q));
    }
    EXPECT_NEAR(w, min_truth, 0.3);
    close += std::fabs(w - min_truth) <= 0.15;
    EXPECT_TRUE(g.getEdge(a, b).attributes.weighted);
    if ((pa.x() < mid) == (pb.x() < mid)) continue;
    ++crossing;
    const Vector3d q = pa + (pb - pa) * ((mid - pa.x()) / (pb.x() - pa.x()));
    EXPECT_GE(q.y(), rooms.door_lo);
    EXPECT_LE(q.y(), rooms.door_hi);
    EXPECT_LE(q.z(), TwoRooms::kDoorTop);
  }
  EXPECT_GE(crossing, 1u);
  EXPECT_GE(close, 0.98 * edges.size());
  std::printf("%zu edges, %zu through the doorway, %zu with weight within 0.15 m of the analytic "
              "clearance along them\n", edges.size(), crossing, close);
  const auto comp = components(g);
  std::set<int> labels;
  for (const auto& [id, c] : comp) labels.insert(c);
  EXPECT_EQ(labels.size(), 1u) << "the places graph is one component";
}

TEST_F(TwoRoomPlacesTest, RoomsConnectedOnlyThroughTheDoor) {
  expectConnectedOnlyThroughTheDoor(TwoRooms{}, *graph_);
}

// (oracle) A 0.8 m doorway (0.4 m clearance at its centre, the office's doors less their
// frames) with the default 0.5 m compression: the places of the two rooms still join through
// it, frame by frame and in one batch.
TEST(PlaceExtractorTest, NarrowDoorJoinsTheRooms) {
  TwoRooms rooms;
  rooms.door_lo = 1.6;
  rooms.door_hi = 2.4;
  const Mapped m = mapFrames(rooms);
  FrontEnd fe(frontEndConfig());
  dsg::SceneGraph inc;
  PlaceExtractor ex;
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    fe.processFrame(m.frames[i]);
    ex.update(fe.esdf(), inc, m.sensors[i], i);
  }
  std::printf("narrow door: incremental %zu places, %zu edges\n", inc.numNodes(dsg::layout::kPlaceLayer),
              placeEdges(inc).size());
  expectConnectedOnlyThroughTheDoor(rooms, inc);
  dsg::SceneGraph batch;
  PlaceExtractor().extractAll(fe.esdf(), batch);
  std::printf("narrow door: batch %zu places, %zu edges\n", batch.numNodes(dsg::layout::kPlaceLayer),
              placeEdges(batch).size());
  expectConnectedOnlyThroughTheDoor(rooms, batch);
}

// Frame-by-frame updates against one batch extraction of the final GVD; a second extractor
// fed the same ESDF states gives the identical graph.
TEST_F(TwoRoomPlacesTest, IncrementalMatchesBatchAndIsDeterministic) {
  const dsg::SceneGraph& inc = *graph_;
  const dsg::SceneGraph& inc2 = *graph2_;
  const FrontEnd& fe = *fe_;
  const std::size_t removed = removed_, kept = kept_;
  EXPECT_FALSE(resynced_);
  EXPECT_TRUE(consistent_);
  // Determinism: the same input gives the same graph.
  ASSERT_EQ(inc.nodeIds(dsg::layout::kPlaceLayer), inc2.nodeIds(dsg::layout::kPlaceLayer));
  for (const NodeId id : inc.nodeIds(dsg::layout::kPlaceLayer)) {
    EXPECT_EQ(place(inc, id).position, place(inc2, id).position);
    EXPECT_EQ(place(inc, id).distance, place(inc2, id).distance);
  }
  EXPECT_EQ(placeEdges(inc), placeEdges(inc2));

  dsg::SceneGraph batch;
  PlaceExtractor bx;
  bx.extractAll(fe.esdf(), batch);
  const std::size_t ni = inc.numNodes(dsg::layout::kPlaceLayer);
  const std::size_t nb = batch.numNodes(dsg::layout::kPlaceLayer);
  const double compression = PlacesConfig{}.compression_distance_m;
  const double w1 = worstCover(inc, batch), w2 = worstCover(batch, inc);
  std::printf("incremental %zu places (%zu kept, %zu removed over the run), batch %zu; worst cover "
              "%.3f / %.3f m\n", ni, kept, removed, nb, w1, w2);
  EXPECT_LE(std::abs(static_cast<double>(ni) - static_cast<double>(nb)), 0.15 * nb + 2);
  EXPECT_LE(w1, compression + 0.1);
  EXPECT_LE(w2, compression + 0.1);
  EXPECT_GT(kept, 0u);
}

// An obstacle appears in a mapped room (analytic TSDF): the places where it stands disappear,
// their children move to surviving places, and the result matches a batch extraction.
TEST(PlaceExtractorTest, PlacesDisappearWithTheirGvdVoxels) {
  const GridGeometry geo{0.10, 8};
  const double trunc = 0.3;
  oracle::BoxScene scene = oracle::roomScene({4.0, 3.0, 2.4}, 0.2, true);
  Layer<TsdfVoxel> tsdf(geo);
  const auto blocks = oracle::blocksOverlapping(geo, scene.region);
  oracle::writeTsdf(scene, trunc, blocks, tsdf);
  EsdfIntegrator esdf(geo, EsdfConfig{});
  esdf.update(tsdf, blocks);
  dsg::SceneGraph g;
  PlacesConfig cfg;
  cfg.active_radius_m = 0.0;  // only what changed is re-extracted
  PlaceExtractor ex(cfg);
  const PlaceUpdateStats first = ex.update(esdf, g, Vector3d(2, 1.5, 1.2), 1);
  ASSERT_GT(first.added, 10u);
  // Objects and an agent hang below the places where the box will stand.
  const oracle::Box box{{1.2, 0.8, 0.0}, {2.8, 2.2, 1.6}};
  std::vector<NodeId> children;
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
    const Vector3d p = place(g, id).position;
    if (!box.contains(p) || children.size() >= 3) continue;
    dsg::ObjectNodeAttributes o;
    o.position = p;
    const NodeId child = dsg::NodeSymbol('O', children.size());
    g.addNode(dsg::layout::kObjectLayer, child, o);
    g.addEdge(id, child);
    children.push_back(child);
  }
  ASSERT_FALSE(children.empty());

  scene.solids.push_back(box);
  oracle::writeTsdf(scene, trunc, blocks, tsdf);
  esdf.update(tsdf, blocks);
  ASSERT_FALSE(esdf.gvd().removed().empty());
  const PlaceUpdateStats s = ex.update(esdf, g, Vector3d(100, 100, 100), 2);
  std::printf("box appears: region %zu cells, %zu removed (%zu merged), %zu added, %zu kept, %zu "
              "re-parented, %zu places\n", s.region_cells, s.removed, s.merged, s.added, s.kept,
              s.reparented, s.places);
  EXPECT_GT(s.removed, 0u);
  EXPECT_EQ(s.reparented, children.size());
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
    const auto& a = place(g, id);
    EXPECT_FALSE(box.contains(a.position)) << dsg::symbolName(id);
    EXPECT_GE(scene.signedDistance(a.position), cfg.min_distance_m - 0.15);
    EXPECT_TRUE(esdf.gvd().contains(geo.globalIndexOf(a.position))) << dsg::symbolName(id);
  }
  for (const NodeId child : children) {
    const auto parent = g.parent(child);
    ASSERT_TRUE(parent.has_value());
    EXPECT_TRUE(dsg::layout::isPlace(*parent));
    EXPECT_TRUE(g.hasNode(*parent));
  }
  dsg::SceneGraph batch;
  PlaceExtractor bx(cfg);
  bx.extractAll(esdf, batch);
  const double w1 = worstCover(g, batch), w2 = worstCover(batch, g);
  std::printf("after the box: %zu places vs batch %zu; worst cover %.3f / %.3f m\n",
              g.numNodes(dsg::layout::kPlaceLayer), batch.numNodes(dsg::layout::kPlaceLayer), w1, w2);
  EXPECT_LE(w1, cfg.compression_distance_m + 0.1);
  EXPECT_LE(w2, cfg.compression_distance_m + 0.1);

  // Removing the box again brings places back where it stood.
  scene.solids.pop_back();
  oracle::writeTsdf(scene, trunc, blocks, tsdf);
  esdf.update(tsdf, blocks);
  const PlaceUpdateStats back = ex.update(esdf, g, Vector3d(100, 100, 100), 3);
  EXPECT_GT(back.added + back.moved, 0u);
  std::size_t inside = 0;
  for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) inside += box.contains(place(g, id).position);
  EXPECT_GT(inside, 0u);
}

// A 4 x 4 x 2.5 m room built of wall slabs, with a 2 x 1.4 m window in its east wall; 1.5 m
// beyond it stands an outer wall (another wing of a building seen across a notch) and there is
// no ground outside. Rays through the window carve a cone of free space out there and the GVD
// grows in it between the outer wall and the window's reveals.
struct WindowRoom {
  static constexpr double kSide = 4.0, kHeight = 2.5, kWall = 0.2;
  static constexpr double kWinLo = 1.0, kWinHi = 3.0, kSill = 0.6, kLintel = 2.0;
  static constexpr double kOuterX = kSide + kWall + 1.5;

  std::vector<oracle::Box> slabs() const {
    const double o = kSide + kWall;
    return {{{-kWall, -kWall, -kWall}, {o, o, 0.0}},            // floor
            {{-kWall, -kWall, kHeight}, {o, o, kHeight + kWall}},  // ceiling
            {{-kWall, -kWall, 0.0}, {0.0, o, kHeight}},          // west
            {{-kWall, -kWall, 0.0}, {o, 0.0, kHeight}},          // south
            {{-kWall, kSide, 0.0}, {o, o, kHeight}},             // north
            {{kSide, 0.0, 0.0}, {o, kWinLo, kHeight}},           // east, around the window
            {{kSide, kWinHi, 0.0}, {o, kSide, kHeight}},
            {{kSide, kWinLo, 0.0}, {o, kWinHi, kSill}},
            {{kSide, kWinLo, kLintel}, {o, kWinHi, kHeight}},
            {{kOuterX, -3.0, 0.0}, {kOuterX + kWall, 7.0, 3.0}}};  // the outer wall
  }
  testing::SyntheticScene scene() const {
    testing::SyntheticScene s;
    std::uint32_t instance = 1;
    for (const oracle::Box& b : slabs()) s.addBox(b.lo, b.hi, testing::SyntheticScene::cls("wall"), instance++);
    return s;
  }
  // The opening through the east wall.
  struct Opening {
    oracle::Box box;
    double distanceTo(const Vector3d& p) const { return (p.cwiseMax(box.lo).cwiseMin(box.hi) - p).norm(); }
  };
  static Opening window() { return {{{kSide, kWinLo, kSill}, {kSide + kWall, kWinHi, kLintel}}}; }
  static bool inRoom(const Vector3d& p) {
    return p.x() > 0 && p.x() < kSide && p.y() > 0 && p.y() < kSide && p.z() > 0 && p.z() < kHeight;
  }
  std::vector<Eigen::Isometry3d> poses() const {
    std::vector<Eigen::Isometry3d> out;
    for (const Vector3d& c : {Vector3d(1.2, 2.0, 1.2), Vector3d(3.2, 2.0, 1.2), Vector3d(3.2, 1.2, 1.0),
                              Vector3d(3.2, 2.8, 1.0)}) {
      const auto p = testing::lookAround(c, 8, {0.0, 30.0, -30.0});
      out.insert(out.end(), p.begin(), p.end());
    }
    return out;
  }
};

// (oracle) Places of the window room with and without the support test: without it the GVD
// outside the window gives places (the fixture shows the failure); with it at most a fifth of
// them remain, all at the window opening (see below), and the room keeps its places.
TEST(PlaceExtractorTest, NoPlacesOutsideAWindow) {
  const WindowRoom room;
  const testing::SyntheticScene scene = room.scene();
  const render::Intrinsics k = testing::intrinsics(160, 120, 90.0);
  FrontEnd fe(frontEndConfig());
  for (const Eigen::Isometry3d& T : room.poses()) fe.processFrame(scene.render(k, T, 10.0));
  auto extract = [&](double drop_m) {
    PlacesConfig cfg;
    cfg.max_support_drop_m = drop_m;
    dsg::SceneGraph g;
    PlaceExtractor(cfg).extractAll(fe.esdf(), g);
    std::size_t inside = 0, outside = 0;
    for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
      const Vector3d p = place(g, id).position;
      ++(WindowRoom::inRoom(p) ? inside : outside);
      // A cluster straddling the window opening keeps the sill's support, so its place may lie
      // in the opening or just beyond it: within the cluster radius plus the site band (two
      // voxels) of the opening, never farther out.
      const double reach = cfg.compression_distance_m + 0.2;
      if (!WindowRoom::inRoom(p) && drop_m > 0) {
        EXPECT_LE(WindowRoom::window().distanceTo(p), reach)
            << dsg::symbolName(id) << " outside the room at " << p.transpose();
      }
    }
    return std::pair{inside, outside};
  };
  const auto [in_off, out_off] = extract(0.0);
  const auto [in_on, out_on] = extract(4.0);  // the default drop
  std::printf("window room: without the support test %zu places inside, %zu outside; with it %zu "
              "inside, %zu outside\n", in_off, out_off, in_on, out_on);
  EXPECT_GE(out_off, 10u) << "the fixture should grow places outside the window";
  EXPECT_LE(out_on, out_off / 5);
  EXPECT_GE(in_on, 10u);
  EXPECT_GE(static_cast<double>(in_on), 0.8 * static_cast<double>(in_off));
}

// The window room crossed by a robot whose camera (1 m high, level or tilted up) never sees the
// floor within 2.7 m of it: most of the room's floor is unseen, as around an exploring robot.
// Its path (y = 2, x from 1 to 3) is its footprint.
struct BlindRobot {
  static constexpr double kY = 2.0, kX0 = 1.0, kX1 = 3.0, kRadius = 0.2;
  // 90 x 41 degrees: a level view sees the floor from 2.7 m on.
  static render::Intrinsics intrinsics() { return testing::intrinsics(160, 60, 90.0); }
  static std::vector<Eigen::Isometry3d> poses() {
    std::vector<Eigen::Isometry3d> out;
    for (double x = kX0; x <= kX1 + 1e-9; x += 0.5)
      for (const double pitch : {0.0, -0.5})  // level, then tilted up
        for (int i = 0; i < 8; ++i)
          out.push_back(render::sensorPose({x, kY, 1.0}, 2 * M_PI * i / 8, pitch));
    return out;
  }
  // Horizontal distance from p to the path [m].
  static double toPath(const Vector3d& p) {
    return (Eigen::Vector2d(std::clamp(p.x(), kX0, kX1), kY) - p.head<2>()).norm();
  }
  static void addFootprint(PlaceExtractor& ex) {
    for (double x = kX0; x <= kX1 + 1e-9; x += 0.1) ex.addFootprint({x, kY, 0.0}, kRadius);
  }
};

// (oracle) The support test with the robot's footprint: places over the floor the robot drove
// on are kept though the camera never saw that floor, while the GVD beyond the window still
// gives none; incremental updates see a footprint added after the places were extracted.
TEST(PlaceExtractorTest, FootprintKeepsTheRobotsPlacesOverUnseenFloor) {
  const testing::SyntheticScene scene = WindowRoom{}.scene();
  const render::Intrinsics k = BlindRobot::intrinsics();
  FrontEnd fe(frontEndConfig());
  for (const Eigen::Isometry3d& T : BlindRobot::poses()) fe.processFrame(scene.render(k, T, 10.0));
  struct Count {
    std::size_t inside = 0, outside = 0, on_path = 0;
  };
  const double reach = PlacesConfig{}.compression_distance_m + 0.2;  // as in NoPlacesOutsideAWindow
  auto count = [&](const dsg::SceneGraph& g) {
    Count c;
    for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
      const Vector3d p = place(g, id).position;
      ++(WindowRoom::inRoom(p) ? c.inside : c.outside);
      c.on_path += BlindRobot::toPath(p) <= 0.5;
    }
    return c;
  };
  // With the support test, a place outside the room lies at the window opening.
  auto checkOutside = [&](const dsg::SceneGraph& g) {
    for (const NodeId id : g.nodeIds(dsg::layout::kPlaceLayer)) {
      const Vector3d p = place(g, id).position;
      if (!WindowRoom::inRoom(p)) {
        EXPECT_LE(WindowRoom::window().distanceTo(p), reach)
            << dsg::symbolName(id) << " at " << p.transpose();
      }
    }
  };
  auto extract = [&](double drop_m, bool footprint) {
    PlacesConfig cfg;
    cfg.max_support_drop_m = drop_m;
    PlaceExtractor ex(cfg);
    if (footprint) BlindRobot::addFootprint(ex);
    dsg::SceneGraph g;
    ex.extractAll(fe.esdf(), g);
    if (drop_m > 0) checkOutside(g);
    return count(g);
  };
  const Count off = extract(0.0, false), bare = extract(4.0, false), walked = extract(4.0, true);
  std::printf("blind robot: places inside / outside / within 0.5 m of the path: no test %zu / %zu / "
              "%zu, support without the footprint %zu / %zu / %zu, with it %zu / %zu / %zu\n",
              off.inside, off.outside, off.on_path, bare.inside, bare.outside, bare.on_path,
              walked.inside, walked.outside, walked.on_path);
  ASSERT_GE(off.on_path, 10u) << "the GVD should give places along the path";
  EXPECT_LE(bare.on_path, off.on_path / 2) << "the fixture should lose the robot's places";
  EXPECT_GE(static_cast<double>(walked.on_path), 0.8 * static_cast<double>(off.on_path));
  EXPECT_LE(walked.outside, bare.outside) << "the footprint gives no support outside";
  EXPECT_LT(walked.outside, off.outside / 5);

  // Incremental: places extracted before the footprint is known, then the footprint arrives with
  // no change in the GVD.
  PlacesConfig cfg;
  PlaceExtractor ex(cfg);
  dsg::SceneGraph g;
  const Vector3d sensor(2.0, BlindRobot::kY, 1.0);
  ex.update(fe.esdf(), g, sensor, 1);
  const Count before = count(g);
  BlindRobot::addFootprint(ex);
  ex.update(fe.esdf(), g, sensor, 2);
  const Count after = count(g);
  std::printf("incremental: %zu / %zu / %zu before the footprint, %zu / %zu / %zu after; %zu "
              "footprint voxels\n", before.inside, before.outside, before.on_path, after.inside,
              after.outside, after.on_path, ex.footprintVoxels());
  EXPECT_LE(before.on_path, off.on_path / 2);
  EXPECT_GE(static_cast<double>(after.on_path), 0.8 * static_cast<double>(off.on_path));
  // Re-extracting the cells the footprint newly covers may re-cluster the window opening
  // (since the TSDF / occupancy agreement: 2 outside before, 3 after, the batch has 2; with the
  // old integration 4 / 4 / 4); checkOutside bounds where: no place beyond the opening.
  EXPECT_LE(after.outside, bare.outside + 1);
  checkOutside(g);
  // 21 disks of 0.2 m along a 2 m path: at least the 2.4 x 0.4 m band's area in voxels.
  EXPECT_GE(ex.footprintVoxels(), 80u);
}

TEST(PlaceExtractorTest, FootprintRejectsBadInput) {
  PlaceExtractor ex;
  EXPECT_THROW(ex.addFootprint({std::nan(""), 0.0, 0.0}, 0.2), InputError);
  EXPECT_THROW(ex.addFootprint({0.0, 0.0, 0.0}, -0.1), InputError);
  EXPECT_NO_THROW(ex.addFootprint({0.0, 0.0, 0.0}, 0.0));
  EXPECT_EQ(ex.footprintVoxels(), 0u);  // rasterized at the first update
}

// The studio through the real sensor along its ground-truth tour.
TEST(PlaceExtractorStudioTest, PlacesInsideRoomsAndConnected) {
  std::optional<mesh::Scene> scene;
  try {
    scene = mesh::loadScene("studio", mesh::ImportConfig{});
  } catch (const std::exception& e) {
    GTEST_SKIP() << "studio not loadable: " << e.what();
  }
  const mesh::GroundTruth& gt = scene->ground_truth;
  ASSERT_TRUE(gt.start.has_value());
  const auto tour = mesh::groundTruthTour(gt, mesh::TourConfig{});
  ASSERT_FALSE(tour.empty());
  render::SensorConfig sc;
  sc.camera.width_px = 320;
  sc.camera.height_px = 240;
  const render::Sensor sensor(*scene, sc);
  FrontEnd fe(frontEndConfig());
  dsg::SceneGraph g;
  PlaceExtractor ex;
  const std::size_t stride = std::max<std::size_t>(1, tour.size() / 60);
  double total_s = 0.0, max_s = 0.0;
  std::size_t updates = 0;
  for (std::size_t i = 0; i < tour.size(); i += stride) {
    const Vector3d eye(tour[i].xy.x(), tour[i].xy.y(), gt.start->position.z() + 1.0);
    fe.processFrame(sensor.render(render::sensorPose(eye, tour[i].yaw_rad, 0.2), i));
    const PlaceUpdateStats s = ex.update(fe.esdf(), g, eye, i);
    total_s += s.elapsed_s;
    max_s = std::max(max_s, s.elapsed_s);
    ++updates;
  }
  const auto ids = g.nodeIds(dsg::layout::kPlaceLayer);
  ASSERT_GT(ids.size(), 10u);
  std::size_t outside = 0;
  for (const NodeId id : ids) {
    const Vector3d p = place(g, id).position;
    if (!gt.roomAt(p) && !gt.footprint.navigable(p.head<2>())) ++outside;
  }
  const double outside_frac = static_cast<double>(outside) / ids.size();

  const auto comp = components(g);
  std::vector<Eigen::Vector2d> cells;
  const mesh::NavigableFootprint& f = gt.footprint;
  for (int iy = 0; iy < f.height; ++iy)
    for (int ix = 0; ix < f.width; ++ix)
      if (f.cells[static_cast<std::size_t>(iy) * f.width + ix])
        cells.push_back(f.origin + f.resolution_m * Eigen::Vector2d(ix + 0.5, iy + 0.5));
  ASSERT_FALSE(cells.empty());
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  const double z = gt.start->position.z() + 1.2;
  int connected = 0;
  const int pairs = 200;
  for (int k = 0; k < pairs; ++k) {
    const Eigen::Vector2d a = cells[pick(rng)], b = cells[pick(rng)];
    const auto pa = findNearestPlace(g, Vector3d(a.x(), a.y(), z));
    const auto pb = findNearestPlace(g, Vector3d(b.x(), b.y(), z));
    if (pa && pb && comp.at(*pa) == comp.at(*pb)) ++connected;
  }
  std::set<int> labels;
  for (const auto& [id, c] : comp) labels.insert(c);
  std::printf("studio: %zu updates, %zu places, %zu edges, %zu components; %.1f%% outside GT; %d / %d "
              "pairs connected; update mean %.2f ms, max %.2f ms\n",
              updates, ids.size(), placeEdges(g).size(), labels.size(), 100 * outside_frac,
              connected, pairs, 1e3 * total_s / updates, 1e3 * max_s);
  EXPECT_LE(outside_frac, 0.03);
  EXPECT_GE(connected, static_cast<int>(0.7 * pairs));
}

}  // namespace
}  // namespace dsgx::places
