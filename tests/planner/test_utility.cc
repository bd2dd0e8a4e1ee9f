// Weighted-entropy utility (planner/include/dsgx/planner/utility.h) on hand-built scene graphs
// over voxel fixtures with known occupancy: exact expected values by hand, and a brute-force
// reference that tests every voxel of a box against every region.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/planner/utility.h"

namespace dsgx::planner {
namespace {

namespace layout = dsg::layout;
using places::GlobalIndex;

const double kLog2 = std::log(2.0);

double h2(double p) { return -p * std::log(p) - (1 - p) * std::log(1 - p); }
// Occupancy probability of a stored log-odds (voxels hold floats).
double sigmoid(float l) { return 1.0 / (1.0 + std::exp(-static_cast<double>(l))); }

places::MapConfig mapConfig() {
  places::MapConfig c;
  c.voxel_size_m = 0.1;
  c.voxels_per_side = 8;
  return c;
}

// Centre of voxel (i, j, k) at 0.1 m.
Eigen::Vector3d centre(int i, int j, int k) { return {(i + 0.5) * 0.1, (j + 0.5) * 0.1, (k + 0.5) * 0.1}; }

// Sets one occupancy voxel and bumps its block's generation, as integration does.
void setVoxel(places::VoxelMap& map, GlobalIndex g, float log_odds) {
  auto& layer = map.occupancy();
  places::OccupancyVoxel& v = layer.allocateVoxel(g);
  v.log_odds = log_odds;
  v.observed = true;
  ++layer.findBlock(layer.geometry().blockOf(g))->generation;
}

dsg::NodeId addPlace(dsg::SceneGraph& g, std::uint64_t index, const Eigen::Vector3d& p,
                     double radius) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = radius;
  const dsg::NodeSymbol id(layout::kPlacePrefix, index);
  g.addNode(layout::kPlaceLayer, id, std::move(a));
  return id;
}

dsg::NodeId addObject(dsg::SceneGraph& g, std::uint64_t index, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi, const nlohmann::json& class_probs) {
  dsg::ObjectNodeAttributes a;
  a.position = 0.5 * (lo + hi);
  a.metadata[layout::keys::kAabb] = {{"min", {lo.x(), lo.y(), lo.z()}},
                                     {"max", {hi.x(), hi.y(), hi.z()}}};
  a.metadata[layout::keys::kClassProbabilities] = class_probs;
  const dsg::NodeSymbol id(layout::kObjectPrefix, index);
  g.addNode(layout::kObjectLayer, id, std::move(a));
  return id;
}

dsg::NodeId addRoom(dsg::SceneGraph& g, std::uint64_t index,
                    std::map<std::string, double> class_probs) {
  dsg::RoomNodeAttributes a;
  a.semantic_class_probabilities = std::move(class_probs);
  const dsg::NodeSymbol id(layout::kRoomPrefix, index);
  g.addNode(layout::kRoomLayer, id, std::move(a));
  return id;
}

UtilityConfig noEdges() {
  UtilityConfig c;
  c.edge_max_length_m = 0.0;
  c.unobserved_at_frontier_only = false;  // eq. 7.13 over every unobserved voxel
  return c;
}

TEST(UtilityTerms, BinaryAndWeightedEntropy) {
  EXPECT_DOUBLE_EQ(binaryEntropy(0.5), kLog2);
  EXPECT_EQ(binaryEntropy(0.0), 0.0);
  EXPECT_EQ(binaryEntropy(1.0), 0.0);
  const ClassWeights w(1.0, {{"chair", 4.0}});
  const std::map<std::string, double> q{{"chair", 0.5}, {"table", 0.3}, {"other", 0.2}};
  EXPECT_NEAR(weightedEntropy(q, w),
              -(4 * 0.5 * std::log(0.5) + 0.3 * std::log(0.3) + 0.2 * std::log(0.2)), 1e-15);
}

TEST(UtilityTerms, ConditionalEntropyOnA2x2Table) {
  // Columns: bedroom, kitchen; rows: bed, chair.
  Eigen::MatrixXd p(2, 2);
  p << 0.8, 0.1, 0.2, 0.9;
  const Eigen::VectorXd q = Eigen::Vector2d(0.5, 0.5);
  const ClassWeights w(1.0, {});
  // P(bed | bedroom, o) = 0.4 / 0.5 = 0.8; P(bed | kitchen, o) = 0.05 / 0.5 = 0.1.
  EXPECT_NEAR(conditionalEntropy(q, p, {0.7, 0.3}, 0.0, {"bed", "chair"}, w),
              0.7 * h2(0.2) + 0.3 * h2(0.1), 1e-15);
  // An unknown room class's mass takes the unconditioned entropy (log 2 here).
  EXPECT_NEAR(conditionalEntropy(q, p, {0.5, 0.3}, 0.2, {"bed", "chair"}, w),
              0.5 * h2(0.2) + 0.3 * h2(0.1) + 0.2 * kLog2, 1e-15);
  // Weights: w_bed = 2 weights only the bed term of each posterior.
  const ClassWeights wb(1.0, {{"bed", 2.0}});
  const auto hw = [](double pb) { return -(2 * pb * std::log(pb) + (1 - pb) * std::log(1 - pb)); };
  EXPECT_NEAR(conditionalEntropy(q, p, {0.7, 0.3}, 0.0, {"bed", "chair"}, wb),
              0.7 * hw(0.8) + 0.3 * hw(0.1), 1e-15);
}

TEST(Utility, PlaceSphereWithKnownVoxels) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  // Radius 0.15 m around a voxel centre: the voxel, 6 face and 12 edge neighbours = 19.
  const dsg::NodeId p = addPlace(g, 1, centre(5, 5, 5), 0.15);
  setVoxel(map, {5, 5, 5}, -2.0f);  // settled free: 0
  setVoxel(map, {6, 5, 5}, 0.2f);   // uncertain: h(sigmoid(0.2))
  setVoxel(map, {6, 6, 5}, 3.5f);   // settled occupied: 0
  setVoxel(map, {8, 5, 5}, 0.0f);   // outside the sphere
  UtilityEvaluator eval(noEdges());
  eval.update(g, map);
  const EntityUtility& e = eval.getEntity(p);
  EXPECT_EQ(e.region_voxels, 19u);
  EXPECT_EQ(e.num_voxels, 17u);
  EXPECT_NEAR(e.geometric_entropy, 16 * kLog2 + h2(sigmoid(0.2f)), 1e-12);
  EXPECT_NEAR(e.utility, e.geometric_entropy, 1e-15);
  EXPECT_NEAR(eval.total(), e.geometric_entropy, 1e-15);
}

TEST(Utility, OverlappingSpheresCountOncePerRegion) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  // 0.2 m apart, radius 0.15: 5 voxels lie in both spheres (union 33, sum 38).
  const dsg::NodeId a = addPlace(g, 1, centre(5, 5, 5), 0.15);
  const dsg::NodeId b = addPlace(g, 2, centre(7, 5, 5), 0.15);
  UtilityEvaluator eval(noEdges());
  eval.update(g, map);
  EXPECT_NEAR(eval.getEntity(a).geometric_entropy, 19 * kLog2, 1e-12);
  EXPECT_NEAR(eval.getEntity(b).geometric_entropy, 19 * kLog2, 1e-12);
  EXPECT_NEAR(eval.total(), 38 * kLog2, 1e-12);  // kappa = 2 on the 5 shared voxels
  // One shared voxel becomes uncertain: both regions change by the same amount.
  setVoxel(map, {6, 5, 6}, -0.3f);
  eval.update(g, map);
  const double d = kLog2 - h2(sigmoid(-0.3f));
  EXPECT_NEAR(eval.getEntity(a).geometric_entropy, 19 * kLog2 - d, 1e-12);
  EXPECT_NEAR(eval.getEntity(b).geometric_entropy, 19 * kLog2 - d, 1e-12);
  EXPECT_NEAR(eval.total(), 38 * kLog2 - 2 * d, 1e-12);
}

TEST(Utility, PotentialEdgeSegmentsAndBlocking) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId a = addPlace(g, 1, centre(5, 5, 5), 0.15);
  const dsg::NodeId b = addPlace(g, 2, centre(15, 5, 5), 0.15);
  UtilityConfig c;
  c.edge_max_length_m = 1.5;
  c.edge_tube_radius_m = 0.05;
  c.unobserved_at_frontier_only = false;
  UtilityEvaluator eval(c);
  eval.update(g, map);
  // Segment voxels x = 5..15 on the line (11), 2 of them already in each sphere: 19 + 9.
  EXPECT_EQ(eval.getEntity(a).region_voxels, 28u);
  EXPECT_NEAR(eval.getEntity(a).geometric_entropy, 28 * kLog2, 1e-12);
  EXPECT_NEAR(eval.total(), 56 * kLog2, 1e-12);
  // An occupied voxel on the line: no straight edge can exist, the segment leaves both.
  setVoxel(map, {10, 5, 5}, 3.5f);
  const UtilityUpdateStats s = eval.update(g, map);
  EXPECT_EQ(s.regions_recomputed, 2u);
  EXPECT_NEAR(eval.getEntity(a).geometric_entropy, 19 * kLog2, 1e-12);
  EXPECT_NEAR(eval.getEntity(b).geometric_entropy, 19 * kLog2, 1e-12);
  // Beyond edge_max_length_m there is no segment.
  c.edge_max_length_m = 0.9;
  UtilityEvaluator short_edges(c);
  short_edges.update(g, map);
  EXPECT_EQ(short_edges.getEntity(a).region_voxels, 19u);
}

TEST(Utility, ObjectShellAndSemanticEntropy) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId p = addPlace(g, 1, centre(0, 0, 0), 0.05);  // 1 voxel, far from the object
  // Box [1.0, 1.2]^3 holds 2^3 voxel centres; the 0.1 m shell adds 4^3 - 2^3 = 56.
  const dsg::NodeId o = addObject(g, 1, {1.0, 1.0, 1.0}, {1.2, 1.2, 1.2},
                                  {{"chair", 0.5}, {"table", 0.3}, {"other", 0.2}});
  g.addEdge(p, o);
  setVoxel(map, {10, 10, 10}, 3.5f);  // inside the box: not in the shell
  setVoxel(map, {9, 10, 10}, -2.0f);  // in the shell, settled free
  UtilityConfig c = noEdges();
  c.object_shell_m = 0.1;
  c.w_geometric_objects = 2.0;
  UtilityEvaluator eval(c);
  eval.update(g, map);
  const EntityUtility& e = eval.getEntity(o);
  const double hs = -(0.5 * std::log(0.5) + 0.3 * std::log(0.3) + 0.2 * std::log(0.2));
  EXPECT_EQ(e.region_voxels, 56u);
  EXPECT_EQ(e.num_voxels, 55u);
  EXPECT_NEAR(e.geometric_entropy, 55 * kLog2, 1e-12);
  EXPECT_NEAR(e.semantic_entropy, hs, 1e-15);
  EXPECT_NEAR(e.own_utility, 2 * 55 * kLog2 + hs, 1e-12);
  // Aggregation object -> place.
  EXPECT_NEAR(eval.getEntity(p).own_utility, kLog2, 1e-15);
  EXPECT_NEAR(eval.getEntity(p).utility, kLog2 + e.own_utility, 1e-12);
  EXPECT_NEAR(eval.total(), kLog2 + e.own_utility, 1e-12);
  // A size prior of 0.4 m grows the box to [0.9, 1.3]^3 (4^3 centres), shell 6^3 - 4^3.
  c.object_size_prior_m = {{"chair", 0.4}};
  UtilityEvaluator prior(c);
  prior.update(g, map);
  EXPECT_EQ(prior.getEntity(o).region_voxels, 216u - 64u);
}

TEST(Utility, PerClassWeightsBiasCandidates) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const nlohmann::json chair = {{"chair", 0.6}, {"other", 0.4}};
  const nlohmann::json extinguisher = {{"fire_extinguisher", 0.6}, {"other", 0.4}};
  // Same geometry and the same distribution shape; only the class differs.
  const dsg::NodeId a = addObject(g, 1, {1.0, 1.0, 1.0}, {1.2, 1.2, 1.2}, chair);
  const dsg::NodeId b = addObject(g, 2, {3.0, 1.0, 1.0}, {3.2, 1.2, 1.2}, extinguisher);
  UtilityConfig c = noEdges();
  c.w_geometric_objects = 0.0;
  UtilityEvaluator plain(c);
  plain.update(g, map);
  const double h = -(0.6 * std::log(0.6) + 0.4 * std::log(0.4));
  ASSERT_EQ(plain.candidates(0.1).size(), 2u);
  EXPECT_EQ(plain.candidates(0.1)[0].id, a);  // equal utility: ties by id
  EXPECT_NEAR(plain.candidates(0.1)[0].utility, h, 1e-15);
  EXPECT_TRUE(plain.candidates(h).empty());   // strictly greater than epsilon
  c.semantic_class_weights = {{"fire_extinguisher", 10.0}};
  UtilityEvaluator biased(c);
  biased.update(g, map);
  const auto cands = biased.candidates(0.1);
  ASSERT_EQ(cands.size(), 2u);
  EXPECT_EQ(cands[0].id, b);
  EXPECT_NEAR(cands[0].utility, -(10 * 0.6 * std::log(0.6) + 0.4 * std::log(0.4)), 1e-14);
  EXPECT_NEAR(cands[1].utility, h, 1e-15);
}

TEST(Utility, RoomWithTwoObjectsEq724) {
  // 2 x 2 P(o | r): bedroom {bed 0.8, chair 0.2}, kitchen {bed 0.1, chair 0.9} (+ a tiny floor
  // for the label set's other classes).
  const rooms::ObjectRoomModel model({{"bedroom", {{"bed", 8.0}, {"chair", 2.0}}},
                                      {"kitchen", {{"bed", 1.0}, {"chair", 9.0}}}},
                                     1e-9);
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId r = addRoom(g, 1, {{"bedroom", 0.7}, {"kitchen", 0.3}});
  const dsg::NodeId p = addPlace(g, 1, centre(0, 0, 0), 0.05);
  g.addEdge(r, p);
  // bed: max/min over rooms 8 > 5 -> room-determining; chair: 4.5 -> generic.
  const dsg::NodeId bed = addObject(g, 1, {1, 1, 1}, {1.2, 1.2, 1.2}, {{"bed", 0.5}, {"chair", 0.5}});
  const dsg::NodeId chair = addObject(g, 2, {2, 1, 1}, {2.2, 1.2, 1.2}, {{"chair", 0.9}, {"other", 0.1}});
  g.addEdge(p, bed);
  g.addEdge(p, chair);
  UtilityConfig c = noEdges();
  c.w_geometric_places = 0.0;
  c.w_geometric_objects = 0.0;
  c.room_determining_ratio = 5.0;
  UtilityEvaluator eval(c, model);
  eval.update(g, map);
  // H_w(r) + H_w(bed | r) + H_w(chair), by hand from the table.
  const auto posterior_bed = [&](const char* room) {
    const double b = model.probability("bed", room), ch = model.probability("chair", room);
    return b / (b + ch);
  };
  const double h_room = h2(0.7);
  const double h_bed = 0.7 * h2(posterior_bed("bedroom")) + 0.3 * h2(posterior_bed("kitchen"));
  const double h_chair = h2(0.9);
  EXPECT_NEAR(h_bed, 0.7 * h2(0.8) + 0.3 * h2(0.1), 1e-6);  // the floor changes ~1e-9
  EXPECT_NEAR(eval.getEntity(r).semantic_entropy, h_room, 1e-15);
  EXPECT_NEAR(eval.getEntity(bed).semantic_entropy, h_bed, 1e-14);
  EXPECT_NEAR(eval.getEntity(chair).semantic_entropy, h_chair, 1e-15);
  EXPECT_NEAR(eval.getEntity(r).utility, h_room + h_bed + h_chair, 1e-14);
  // With a ratio above 8 the bed is generic too: H_w(bed) = log 2.
  c.room_determining_ratio = 9.0;
  UtilityEvaluator generic(c, model);
  generic.update(g, map);
  EXPECT_NEAR(generic.getEntity(bed).semantic_entropy, kLog2, 1e-15);
}

TEST(Utility, BuildingAggregatesRoomsAndMetadata) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeSymbol building(layout::kBuildingPrefix, 0);
  g.addNode(layout::kBuildingLayer, building, dsg::SemanticNodeAttributes{});
  const dsg::NodeId r1 = addRoom(g, 1, {{"kitchen", 0.5}, {"bedroom", 0.5}});
  const dsg::NodeId r2 = addRoom(g, 2, {});
  g.addEdge(building, r1);
  g.addEdge(building, r2);
  const dsg::NodeId p1 = addPlace(g, 1, centre(5, 5, 5), 0.15);
  const dsg::NodeId p2 = addPlace(g, 2, centre(20, 5, 5), 0.05);
  g.addEdge(r1, p1);
  g.addEdge(r2, p2);
  UtilityEvaluator eval(noEdges());
  eval.update(g, map);
  EXPECT_NEAR(eval.getEntity(r1).utility, kLog2 + 19 * kLog2, 1e-12);
  EXPECT_NEAR(eval.getEntity(r2).utility, kLog2, 1e-12);
  EXPECT_NEAR(eval.getEntity(building).utility, 21 * kLog2, 1e-12);
  EXPECT_NEAR(eval.total(), 21 * kLog2, 1e-12);
  // Rooms and buildings are not candidates.
  const auto cands = eval.candidates(0.0);
  ASSERT_EQ(cands.size(), 2u);
  EXPECT_EQ(cands[0].id, p1);
  eval.writeToGraph(g);
  const auto& md = g.getNode(p1).attributes().metadata;
  EXPECT_NEAR(md.at(layout::keys::kUtility).get<double>(), 19 * kLog2, 1e-12);
  EXPECT_EQ(md.at(layout::keys::kEntropy).at("num_voxels").get<std::size_t>(), 19u);
  EXPECT_NEAR(g.getNode(building).attributes().metadata.at(layout::keys::kUtility).get<double>(),
              21 * kLog2, 1e-12);
  EXPECT_THROW(eval.getEntity(dsg::NodeSymbol('p', 99)), NotFoundError);
  EXPECT_EQ(eval.findEntity(dsg::NodeSymbol('p', 99)), nullptr);
}

// Brute force: every voxel of a box against every region, written without the evaluator's
// block machinery.
struct Reference {
  double free_max = UtilityConfig{}.free_probability_max;
  double occ_min = UtilityConfig{}.occupied_probability_min;
  bool frontier_only = false;  // unobserved voxels count only beside observed free ones
  bool observedFree(const places::VoxelMap& map, const GlobalIndex& gi) const {
    const places::OccupancyVoxel* v = map.occupancy().findVoxel(gi);
    return v && v->observed && sigmoid(v->log_odds) <= free_max;
  }
  double entropy(const places::VoxelMap& map, const GlobalIndex& gi) const {
    const places::OccupancyVoxel* v = map.occupancy().findVoxel(gi);
    if (!v || !v->observed) {
      if (!frontier_only) return kLog2;
      for (int a = 0; a < 3; ++a)
        for (int d : {-1, 1}) {
          GlobalIndex n = gi;
          (a == 0 ? n.x : a == 1 ? n.y : n.z) += d;
          if (observedFree(map, n)) return kLog2;
        }
      return 0.0;
    }
    const double p = sigmoid(v->log_odds);
    return (p > free_max && p < occ_min) ? h2(p) : 0.0;
  }
};

// Closed form: the distance from x to its projection clamped onto [a, b].
double pointSegmentDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const double l2 = (b - a).squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((x - a).dot(b - a) / l2, 0.0, 1.0) : 0.0;
  return (x - a - t * (b - a)).norm();
}

// A random map and places / objects; the evaluator (full and incremental) against brute force.
class UtilityRandom : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int x = 0; x < 24; ++x)
      for (int y = 0; y < 24; ++y)
        for (int z = 0; z < 16; ++z) {
          const double r = u(rng);
          if (r < 0.3) continue;  // unobserved
          setVoxel(map_, {x, y, z}, static_cast<float>(r < 0.5 ? -2.0 : (r < 0.8 ? 4 * u(rng) - 2 : 3.5)));
        }
    for (std::uint64_t k = 0; k < 6; ++k)
      addPlace(graph_, k, {0.3 + 1.6 * u(rng), 0.3 + 1.6 * u(rng), 0.3 + 1.0 * u(rng)},
               0.1 + 0.35 * u(rng));
    addObject(graph_, 1, {0.52, 0.61, 0.33}, {0.93, 0.88, 0.71}, {{"chair", 1.0}});
    addObject(graph_, 2, {1.21, 1.05, 0.4}, {1.5, 1.6, 0.55}, {{"table", 1.0}});
    config_.edge_max_length_m = 1.2;
    config_.edge_tube_radius_m = 0.07;
    config_.object_shell_m = 0.15;
  }

  // Whether the centre line p-q crosses a settled occupied voxel (sampled densely).
  bool blocked(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
    for (int i = 0; i <= 2000; ++i) {
      const Eigen::Vector3d s = p + (q - p) * (i / 2000.0);
      const auto* v = map_.occupancy().findVoxel(map_.geometry().globalIndexOf(s));
      if (v && v->observed && sigmoid(v->log_odds) >= config_.occupied_probability_min) return true;
    }
    return false;
  }

  // The centre of the voxel holding x: a potential-edge segment joins its places' voxels.
  Eigen::Vector3d snapped(const Eigen::Vector3d& x) const {
    return map_.geometry().centerOf(map_.geometry().globalIndexOf(x));
  }

  // The reference geometric entropy of one node.
  double reference(dsg::NodeId id) const {
    Reference ref;
    ref.free_max = config_.free_probability_max;
    ref.occ_min = config_.occupied_probability_min;
    ref.frontier_only = config_.unobserved_at_frontier_only;
    const dsg::Node& node = graph_.getNode(id);
    const auto* p = node.as<dsg::PlaceNodeAttributes>();
    // Unblocked segments between the places' voxel centres, from the smaller voxel index.
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> open;
    Eigen::Vector3d lo, hi;
    if (p) {
      const auto& g = map_.geometry();
      for (const auto& [other, n] : graph_.nodes()) {
        const auto* q = n.as<dsg::PlaceNodeAttributes>();
        if (!q || other == id || (q->position - p->position).norm() > 1.2) continue;
        Eigen::Vector3d a = snapped(p->position), b = snapped(q->position);
        if (g.globalIndexOf(b) < g.globalIndexOf(a)) std::swap(a, b);
        if (!blocked(a, b)) open.emplace_back(a, b);
      }
    } else {
      const auto& md = node.attributes().metadata.at("aabb");
      for (int i = 0; i < 3; ++i) {
        lo[i] = md["min"][i].get<double>();
        hi[i] = md["max"][i].get<double>();
      }
    }
    double h = 0.0;
    for (int x = -8; x < 32; ++x)
      for (int y = -8; y < 32; ++y)
        for (int z = -8; z < 24; ++z) {
          const Eigen::Vector3d c = centre(x, y, z);
          bool in = false;
          if (p) {
            in = (c - p->position).norm() <= p->distance;
            for (const auto& [a, b] : open) in = in || pointSegmentDistance(c, a, b) <= 0.07;
          } else {
            const bool inner = (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
            const bool outer = (c.array() >= lo.array() - 0.15).all() &&
                               (c.array() <= hi.array() + 0.15).all();
            in = outer && !inner;
          }
          if (in) h += ref.entropy(map_, {x, y, z});
        }
    return h;
  }

  // Whether `incremental` equals, bit for bit, a fresh evaluator's update of the same graph
  // and map (every entity's values and the total).
  ::testing::AssertionResult equalsFresh(const UtilityEvaluator& incremental) const {
    UtilityEvaluator fresh(config_);
    fresh.update(graph_, map_);
    if (incremental.entities().size() != fresh.entities().size())
      return ::testing::AssertionFailure() << incremental.entities().size() << " entities, fresh "
                                           << fresh.entities().size();
    for (const auto& [id, e] : fresh.entities()) {
      const EntityUtility* i = incremental.findEntity(id);
      if (i == nullptr) return ::testing::AssertionFailure() << dsg::symbolName(id) << " missing";
      if (i->geometric_entropy != e.geometric_entropy || i->num_voxels != e.num_voxels ||
          i->region_voxels != e.region_voxels || i->utility != e.utility)
        return ::testing::AssertionFailure()
               << dsg::symbolName(id) << ": entropy " << i->geometric_entropy << " vs "
               << e.geometric_entropy << ", voxels " << i->num_voxels << "/" << i->region_voxels
               << " vs " << e.num_voxels << "/" << e.region_voxels << ", utility " << i->utility
               << " vs " << e.utility;
    }
    if (incremental.total() != fresh.total())
      return ::testing::AssertionFailure() << "total " << incremental.total() << " vs "
                                           << fresh.total();
    return ::testing::AssertionSuccess();
  }

  places::VoxelMap map_{mapConfig()};
  dsg::SceneGraph graph_;
  UtilityConfig config_ = [] {
    UtilityConfig c;
    c.unobserved_at_frontier_only = false;  // the reference counts every unobserved voxel
    return c;
  }();
};

TEST_F(UtilityRandom, MatchesBruteForce) {
  UtilityEvaluator eval(config_);
  eval.update(graph_, map_);
  double sum = 0.0;
  for (const auto& [id, e] : eval.entities()) {
    SCOPED_TRACE(dsg::symbolName(id));
    const double ref = reference(id);
    EXPECT_NEAR(e.geometric_entropy, ref, 1e-9);
    sum += ref;
  }
  EXPECT_NEAR(eval.total(), sum, 1e-8);  // one-hot classes: no semantic entropy
}

TEST_F(UtilityRandom, IncrementalEqualsFullRecompute) {
  UtilityEvaluator incremental(config_);
  const UtilityUpdateStats first = incremental.update(graph_, map_);
  EXPECT_EQ(first.regions, 8u);
  EXPECT_EQ(first.regions_recomputed, 8u);
  EXPECT_EQ(incremental.update(graph_, map_).regions_recomputed, 0u);  // nothing changed
  // Change voxels in one block (block (1, 1, 0): voxels 8..15, 8..15, 0..7).
  for (int i = 0; i < 8; ++i) setVoxel(map_, {8 + i, 9, 3}, i % 2 ? 0.1f : -2.0f);
  const UtilityUpdateStats s = incremental.update(graph_, map_);
  EXPECT_GT(s.regions_recomputed, 0u);
  EXPECT_LT(s.regions_recomputed, 8u);
  // Move one place: its region (and its neighbours' segments) change.
  graph_.getNode(dsg::NodeSymbol('p', 2)).attributes().position.x() += 0.13;
  incremental.update(graph_, map_);
  EXPECT_TRUE(equalsFresh(incremental));
  // Removing a node forgets it.
  graph_.removeNode(dsg::NodeSymbol('O', 2));
  incremental.update(graph_, map_);
  EXPECT_EQ(incremental.findEntity(dsg::NodeSymbol('O', 2)), nullptr);
}

// Segment checks are kept while the blocks they read keep their generation: voxels on the
// places' centre lines turn occupied and free again, round after round, and the incremental
// evaluator stays bit-identical to a fresh one and to brute force (blocking both ways).
TEST_F(UtilityRandom, SegmentChecksFollowTheMap) {
  UtilityEvaluator incremental(config_);
  incremental.update(graph_, map_);
  std::mt19937 rng(5);
  const auto ids = graph_.nodeIds(dsg::layout::kPlaceLayer);
  int blocked_changes = 0;
  for (int round = 0; round < 8; ++round) {
    const Eigen::Vector3d pa = snapped(graph_.getNode(ids[rng() % ids.size()]).attributes().position);
    const Eigen::Vector3d pb = snapped(graph_.getNode(ids[rng() % ids.size()]).attributes().position);
    const Eigen::Vector3d x = pa + (pb - pa) * (0.25 + 0.5 * (rng() % 100) / 100.0);
    const GlobalIndex gi = map_.geometry().globalIndexOf(x);
    setVoxel(map_, {gi.x, gi.y, gi.z}, round % 2 ? -2.0f : 3.5f);  // occupied, then free
    const double before = incremental.total();
    incremental.update(graph_, map_);
    blocked_changes += incremental.total() != before ? 1 : 0;
    ASSERT_TRUE(equalsFresh(incremental)) << "round " << round;
  }
  EXPECT_GT(blocked_changes, 0);
  for (const auto& [id, e] : incremental.entities())
    if (layout::isPlace(id)) {
      EXPECT_NEAR(e.geometric_entropy, reference(id), 1e-9);
    }
}

// One segment per unordered pair of place voxels within edge_max_length_m (counted by brute
// force), re-sampled only when a block its centre line reads changes.
TEST_F(UtilityRandom, OneSharedSegmentPerPlacePair) {
  const auto& g = map_.geometry();
  std::set<std::pair<GlobalIndex, GlobalIndex>> pairs;
  const auto ids = graph_.nodeIds(layout::kPlaceLayer);
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const auto& a = graph_.getNode(ids[i]).attributes().position;
      const auto& b = graph_.getNode(ids[j]).attributes().position;
      if ((a - b).norm() > 1.2) continue;
      const GlobalIndex ga = g.globalIndexOf(a), gb = g.globalIndexOf(b);
      pairs.insert(std::minmax(ga, gb));
    }
  ASSERT_GT(pairs.size(), 2u);
  UtilityEvaluator eval(config_);
  const UtilityUpdateStats first = eval.update(graph_, map_);
  EXPECT_EQ(first.segments, pairs.size());
  EXPECT_EQ(first.segment_checks, pairs.size());
  const UtilityUpdateStats again = eval.update(graph_, map_);
  EXPECT_EQ(again.segments, pairs.size());
  EXPECT_EQ(again.segment_checks, 0u);
  EXPECT_EQ(again.regions_recomputed, 0u);
  // A change in a block no centre line reads re-samples nothing; one in the block at a
  // segment's end re-samples the segments that read it (a prefix of each line, up to a
  // blocking voxel): some, not all.
  setVoxel(map_, {23, 23, 15}, -2.0f);  // block (2, 2, 1): a corner no segment reaches
  EXPECT_EQ(eval.update(graph_, map_).segment_checks, 0u);
  setVoxel(map_, pairs.begin()->first, -2.0f);
  const UtilityUpdateStats changed = eval.update(graph_, map_);
  EXPECT_GT(changed.segment_checks, 0u);
  EXPECT_LT(changed.segment_checks, pairs.size());
}

// A recorded sequence of what exploration does to the places graph -- places moving by less
// and by more than a voxel, places re-extracted under new ids at the same spot, places leaving
// and coming back, voxels on centre lines turning occupied and free -- with the evaluator
// updated after every step: bit-identical to a fresh evaluator, and equal to brute force.
TEST_F(UtilityRandom, SharedSegmentsFollowARecordedSequence) {
  UtilityEvaluator incremental(config_);
  incremental.update(graph_, map_);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uint64_t next_index = 100;
  std::vector<std::pair<dsg::NodeId, dsg::PlaceNodeAttributes>> away;  // removed, to come back
  for (int round = 0; round < 24; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    std::vector<dsg::NodeId> ids = graph_.nodeIds(layout::kPlaceLayer);
    const dsg::NodeId pick = ids[rng() % ids.size()];
    auto& attrs = *graph_.getNode(pick).as<dsg::PlaceNodeAttributes>();
    switch (round % 4) {
      case 0:  // a small move, usually within the voxel
        attrs.position += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.02;
        break;
      case 1: {  // re-extracted: the same spot under a new id
        dsg::PlaceNodeAttributes copy = attrs;
        graph_.removeNode(pick);
        graph_.addNode(layout::kPlaceLayer, dsg::NodeSymbol(layout::kPlacePrefix, next_index++),
                       std::move(copy));
        break;
      }
      case 2: {  // a voxel on a segment's centre line flips, and a place moves by ~a voxel
        const Eigen::Vector3d pa = snapped(attrs.position);
        const Eigen::Vector3d pb = snapped(graph_.getNode(ids[rng() % ids.size()]).attributes().position);
        const GlobalIndex gi = map_.geometry().globalIndexOf(pa + 0.5 * (pb - pa));
        setVoxel(map_, gi, round % 8 == 2 ? 3.5f : -2.0f);
        attrs.position += Eigen::Vector3d(u(rng), u(rng), 0.0) * 0.12;
        break;
      }
      default:  // a place leaves, or one that left comes back
        if (!away.empty() && round % 8 == 7) {
          graph_.addNode(layout::kPlaceLayer, away.back().first, std::move(away.back().second));
          away.pop_back();
        } else if (ids.size() > 3) {
          away.emplace_back(pick, attrs);
          graph_.removeNode(pick);
        }
    }
    incremental.update(graph_, map_);
    ASSERT_TRUE(equalsFresh(incremental));
    for (const auto& [id, e] : incremental.entities())
      if (layout::isPlace(id)) {
        SCOPED_TRACE(dsg::symbolName(id));
        EXPECT_NEAR(e.geometric_entropy, reference(id), 1e-9);
      }
  }
}

// A place's radius (its distance to obstacles) changes at every map update, mostly by less
// than it takes to reach another voxel centre: the sphere keeps its voxels while its radius
// stays between the nearest voxel centre in and the nearest out, and follows exactly when it
// crosses one (bit-identical to a fresh evaluator, equal to brute force).
TEST_F(UtilityRandom, SphereRadiusChangesWithinAndAcrossVoxelCentres) {
  // Places at voxel centres, as the places layer puts them.
  for (const dsg::NodeId id : graph_.nodeIds(layout::kPlaceLayer)) {
    auto& a = graph_.getNode(id).attributes();
    a.position = snapped(a.position);
  }
  UtilityEvaluator incremental(config_);
  incremental.update(graph_, map_);
  std::mt19937 rng(13);
  const auto ids = graph_.nodeIds(layout::kPlaceLayer);
  int unchanged = 0, changed = 0;
  for (int round = 0; round < 24; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const dsg::NodeId pick = ids[rng() % ids.size()];
    auto& attrs = *graph_.getNode(pick).as<dsg::PlaceNodeAttributes>();
    const double before = incremental.getEntity(pick).region_voxels;
    // 1 mm (usually no voxel centre crossed) or 4-6 cm (usually some).
    const double step = round % 3 == 2 ? 0.04 + 0.02 * (rng() % 100) / 100.0 : 0.001;
    attrs.distance = std::max(0.05, attrs.distance + (rng() % 2 ? step : -step));
    const UtilityUpdateStats stats = incremental.update(graph_, map_);
    ASSERT_TRUE(equalsFresh(incremental));
    EXPECT_NEAR(incremental.getEntity(pick).geometric_entropy, reference(pick), 1e-9);
    if (incremental.getEntity(pick).region_voxels == before) {
      ++unchanged;
      EXPECT_EQ(stats.regions_rebuilt, 0u);  // no voxel entered or left any region
    } else {
      ++changed;
    }
  }
  EXPECT_GT(unchanged, 0);
  EXPECT_GT(changed, 0);
}

// The frontier filter reads face neighbours across block faces (blocks of 8 voxels here):
// full and incremental evaluations against brute force, before and after changes.
TEST_F(UtilityRandom, FrontierOnlyMatchesBruteForceAcrossBlocks) {
  config_.unobserved_at_frontier_only = true;
  UtilityEvaluator incremental(config_);
  const auto check = [&](const UtilityEvaluator& eval) {
    for (const auto& [id, e] : eval.entities()) {
      SCOPED_TRACE(dsg::symbolName(id));
      EXPECT_NEAR(e.geometric_entropy, reference(id), 1e-9);
    }
  };
  incremental.update(graph_, map_);
  check(incremental);
  // Clear a slab on block faces (x = 7 | 8, y = 15 | 16) and free a voxel just outside the
  // sampled cube (x = 24: a block no region's voxels lie in).
  for (int z = 0; z < 16; ++z) {
    setVoxel(map_, {7, 4 + z % 8, z}, -2.0f);
    setVoxel(map_, {8 + z % 8, 16, z}, 0.2f);
    setVoxel(map_, {24, 3 + z % 4, z}, -2.0f);
  }
  incremental.update(graph_, map_);
  check(incremental);
  EXPECT_TRUE(equalsFresh(incremental));
}

// An unobserved voxel on a block face becomes of interest when the voxel across the face (in a
// block the region does not overlap) is observed free: the incremental update notices.
TEST(Utility, FrontierAcrossABlockFaceIsIncremental) {
  places::VoxelMap map(mapConfig());  // blocks of 8 voxels
  dsg::SceneGraph g;
  const dsg::NodeId p = addPlace(g, 1, centre(7, 5, 5), 0.04);  // voxel (7, 5, 5) only
  setVoxel(map, {0, 0, 0}, -2.0f);  // allocates block (0, 0, 0)
  UtilityConfig c = noEdges();
  c.unobserved_at_frontier_only = true;
  UtilityEvaluator eval(c);
  eval.update(g, map);
  EXPECT_EQ(eval.getEntity(p).num_voxels, 0u);
  setVoxel(map, {8, 5, 5}, -2.0f);  // block (1, 0, 0)
  const UtilityUpdateStats s = eval.update(g, map);
  EXPECT_EQ(s.regions_recomputed, 1u);
  EXPECT_EQ(eval.getEntity(p).num_voxels, 1u);
  EXPECT_NEAR(eval.getEntity(p).geometric_entropy, kLog2, 1e-15);
  EXPECT_EQ(eval.update(g, map).regions_recomputed, 0u);
}

// The replan poll's one-entity evaluation equals a full update, after the map and the graph
// changed, and leaves the next full update exact.
TEST(Utility, CurrentOwnUtilityOfOneEntityEqualsAFullUpdate) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId p1 = addPlace(g, 1, centre(5, 5, 5), 0.35);
  const dsg::NodeId p2 = addPlace(g, 2, centre(12, 5, 5), 0.3);
  const dsg::NodeId o = addObject(g, 1, {0.2, 1.0, 0.2}, {0.4, 1.3, 0.5}, {{"chair", 0.7}, {"table", 0.3}});
  g.addEdge(p1, o);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 9; ++j) setVoxel(map, {i, j, 5}, -2.0f);
  UtilityConfig c;
  c.edge_max_length_m = 1.0;  // p1 and p2 share a potential-edge segment
  UtilityEvaluator eval(c);
  eval.update(g, map);
  // The map grows and p2 moves; only the asked-for entities are recomputed.
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 12; ++j) setVoxel(map, {i, j, 6}, j % 3 == 0 ? 0.3f : -2.5f);
  g.findNode(p2)->as<dsg::PlaceNodeAttributes>()->position = centre(11, 6, 5);
  UtilityEvaluator fresh(c);
  fresh.update(g, map);
  for (const dsg::NodeId id : {p1, p2, o}) {
    const std::optional<double> own = eval.currentOwnUtility(g, map, id);
    ASSERT_TRUE(own.has_value());
    EXPECT_EQ(*own, fresh.getEntity(id).own_utility) << dsg::NodeSymbol(id).str();
  }
  EXPECT_FALSE(eval.currentOwnUtility(g, map, dsg::NodeSymbol(layout::kPlacePrefix, 99)));
  EXPECT_FALSE(eval.currentOwnUtility(g, map, addRoom(g, 1, {{"kitchen", 1.0}})));
  // The next full update agrees with a fresh evaluator everywhere.
  fresh.update(g, map);
  eval.update(g, map);
  for (const auto& [id, e] : fresh.entities()) EXPECT_EQ(eval.getEntity(id).utility, e.utility);
}

TEST(UtilityConfig, RejectsBadInput) {
  UtilityConfig zero;
  zero.w_geometric_places = 0.0;
  zero.w_geometric_objects = 0.0;
  zero.semantic_default_weight = 0.0;
  try {
    UtilityEvaluator eval(zero);
    FAIL() << "all-zero weights accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("utility.w_geometric_places"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("utility.semantic_class_weights"), std::string::npos);
  }
  zero.semantic_class_weights = {{"chair", 0.0}};
  EXPECT_THROW(UtilityEvaluator{zero}, InputError);
  zero.semantic_class_weights = {{"chair", 1.0}};  // one class weighted: valid
  EXPECT_NO_THROW(UtilityEvaluator{zero});

  UtilityConfig unknown;
  unknown.semantic_class_weights = {{"spaceship", 2.0}};
  try {
    UtilityEvaluator eval(unknown);
    FAIL() << "unknown class accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("utility.semantic_class_weights.spaceship"),
              std::string::npos);
  }
  UtilityConfig room_class;
  room_class.semantic_class_weights = {{"kitchen", 3.0}};  // a room class of the default model
  EXPECT_NO_THROW(UtilityEvaluator{room_class});

  UtilityConfig negative;
  negative.w_geometric_places = -1.0;
  EXPECT_THROW(UtilityEvaluator{negative}, InputError);
  UtilityConfig crossed;
  crossed.free_probability_max = 0.5;
  crossed.occupied_probability_min = 0.5;
  EXPECT_THROW(UtilityEvaluator{crossed}, InputError);
}

TEST(UtilityConfig, RejectsMalformedObjectMetadata) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  addObject(g, 1, {1, 1, 1}, {1.2, 1.2, 1.2}, {{"chair", "high"}});
  UtilityEvaluator eval;
  try {
    eval.update(g, map);
    FAIL() << "malformed class_probabilities accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("O1"), std::string::npos);
  }
}

// dsgx's observability filter (utility_config.h, unobserved_at_frontier_only): an unobserved
// voxel counts only beside observed free space.
TEST(Utility, UnobservedVoxelsCountOnlyAtTheFrontier) {
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId p = addPlace(g, 1, centre(5, 5, 5), 0.15);  // 19 voxels
  setVoxel(map, {5, 5, 5}, -2.0f);  // settled free centre: its 6 face neighbours are frontier
  setVoxel(map, {6, 5, 5}, 3.5f);   // one of them settled occupied instead
  UtilityConfig c = noEdges();
  c.unobserved_at_frontier_only = true;
  UtilityEvaluator eval(c);
  eval.update(g, map);
  // 5 unobserved face neighbours of the free centre count; the 12 edge neighbours touch no
  // observed free voxel (their face neighbours are unobserved or the occupied one).
  EXPECT_EQ(eval.getEntity(p).num_voxels, 5u);
  EXPECT_NEAR(eval.getEntity(p).geometric_entropy, 5 * kLog2, 1e-12);
  // Without the filter every unobserved voxel counts: 19 - 2 observed = 17.
  UtilityEvaluator all(noEdges());
  all.update(g, map);
  EXPECT_EQ(all.getEntity(p).num_voxels, 17u);
}

// What "uncertain" means (utility_config.h): the band is the front end's own single
// observations, so a voxel observed once (free or occupied) is settled and conflicting
// observations still count. Log-odds are accumulated as the map's integrator does (float,
// from the prior 0, with places::MapConfig's increments).
TEST(Utility, OneObservationSettlesAVoxelConflictingOnesCount) {
  const places::MapConfig front_end;
  const float hit = static_cast<float>(front_end.occupancy_hit_log_odds);
  const float miss = static_cast<float>(front_end.occupancy_miss_log_odds);
  places::VoxelMap map(mapConfig());
  dsg::SceneGraph g;
  const dsg::NodeId p = addPlace(g, 1, centre(5, 5, 5), 0.15);  // 19 voxels
  setVoxel(map, {5, 5, 5}, 0.0f + miss);                 // observed once free: settled
  setVoxel(map, {6, 5, 5}, 0.0f + hit);                  // observed once occupied: settled
  setVoxel(map, {4, 5, 5}, 0.0f + miss + miss);          // twice free: settled
  setVoxel(map, {5, 6, 5}, 0.0f + hit + miss);           // a hit and a miss: uncertain
  setVoxel(map, {5, 4, 5}, 0.0f + hit + miss + miss);    // a hit and two misses: uncertain
  setVoxel(map, {5, 5, 6}, 0.0f + hit + miss + miss + miss);  // and three: uncertain
  const UtilityConfig c = noEdges();
  UtilityEvaluator eval(c);
  eval.update(g, map);
  const EntityUtility& e = eval.getEntity(p);
  const double conflicting = h2(sigmoid(0.0f + hit + miss)) + h2(sigmoid(0.0f + hit + miss + miss)) +
                             h2(sigmoid(0.0f + hit + miss + miss + miss));
  EXPECT_EQ(e.num_voxels, 19u - 3u);  // 13 unobserved + 3 conflicting
  EXPECT_NEAR(e.geometric_entropy, 13 * kLog2 + conflicting, 1e-12);
  // The old fixed band (0.35, 0.65) counted the once-free voxel (p = 0.40) as uncertain and
  // the hit-and-a-miss one (0.61) too; two misses (0.31) were settled.
  UtilityConfig old = noEdges();
  old.free_probability_max = 0.35;
  old.occupied_probability_min = 0.65;
  UtilityEvaluator before(old);
  before.update(g, map);
  EXPECT_EQ(before.getEntity(p).num_voxels, 19u - 2u);
  EXPECT_NEAR(before.getEntity(p).geometric_entropy,
              13 * kLog2 + h2(sigmoid(0.0f + miss)) + conflicting, 1e-12);
  // The defaults follow the map's increments: stronger misses move the free bound.
  places::MapConfig strong;
  strong.occupancy_miss_log_odds = -1.0;
  EXPECT_LT(settledFreeProbabilityMax(strong), c.free_probability_max);
  EXPECT_GE(settledFreeProbabilityMax(strong), sigmoid(-1.0f));
  EXPECT_LE(settledOccupiedProbabilityMin(front_end), sigmoid(hit));
}

}  // namespace
}  // namespace dsgx::planner

