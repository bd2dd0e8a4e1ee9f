// The oracle "object clustering on a scene with known objects": analytic box rooms
// with furniture boxes of known positions and classes, ray-cast exactly into frames, fused into
// the voxel map, then extracted. The reference for each object is its visible surface: the
// points of its pixels in the frames that were integrated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "../places/map_test_util.h"
#include "../places/synthetic_frames.h"
#include "dsgx/core/error.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/objects/object_extractor.h"

namespace dsgx::objects {
namespace {

using places::testing::SyntheticScene;
using Cls = std::uint16_t;

Cls cls(const char* name) { return mesh::classFromName(name).value; }

struct KnownObject {
  std::uint32_t instance;
  Cls class_id;
};

// The map after integrating `poses`, the visible points of each instance (every 3rd pixel),
// and the graph the extractor built with one incremental update per frame.
struct Mapped {
  places::VoxelMap map;
  std::map<std::uint32_t, std::vector<Eigen::Vector3d>> visible;
  dsg::SceneGraph graph;
  std::vector<ObjectUpdateStats> stats;
};

void integrate(const SyntheticScene& scene, const std::vector<Eigen::Isometry3d>& poses, Mapped& run,
               ObjectExtractor* extractor) {
  const auto k = places::testing::intrinsics(240, 180);
  for (const auto& T : poses) {
    const render::Frame f = scene.render(k, T);
    run.map.integrate(f);
    for (int v = 0; v < k.height; v += 3)
      for (int u = 0; u < k.width; u += 3) {
        const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
        if (f.depth_m[i] <= 0 || f.depth_m[i] > run.map.config().max_integration_range_m) continue;
        if (f.instance_id[i] < 10) continue;  // the room
        run.visible[f.instance_id[i]].push_back(T * (k.rayDirection(u, v) * f.depth_m[i]));
      }
    if (extractor) run.stats.push_back(extractor->update(run.map, run.graph, T.translation()));
  }
}

std::vector<Eigen::Isometry3d> aroundRoom(const Eigen::Vector3d& centre) {
  return places::testing::lookAround(centre, 10, {25.0, 50.0});
}

// A 6 x 5 x 2.6 m room with two chairs, a table and a sofa.
SyntheticScene furnishedRoom() {
  SyntheticScene s;
  s.addRoom({0, 0, 0}, {6, 5, 2.6});
  s.addBox({1.0, 0.8, 0}, {1.45, 1.25, 0.9}, cls("chair"), 10);
  s.addBox({4.4, 0.8, 0}, {4.85, 1.25, 0.9}, cls("chair"), 11);
  s.addBox({2.4, 3.4, 0}, {3.6, 4.2, 0.75}, cls("table"), 12);
  s.addBox({0.4, 2.0, 0}, {1.3, 3.8, 0.8}, cls("sofa"), 13);
  return s;
}
const dsg::WriteOptions kNoStamp = [] {
  dsg::WriteOptions o;
  o.stamp_dsgx = false;
  return o;
}();

const std::vector<KnownObject> kFurniture = {
    {10, cls("chair")}, {11, cls("chair")}, {12, cls("table")}, {13, cls("sofa")}};

std::vector<dsg::NodeId> objectIds(const dsg::SceneGraph& g) {
  std::vector<dsg::NodeId> out;
  for (dsg::NodeId id : g.nodeIds(dsg::layout::kObjectLayer))
    if (dsg::layout::isObject(id)) out.push_back(id);
  return out;
}

const dsg::ObjectNodeAttributes& attrs(const dsg::SceneGraph& g, dsg::NodeId id) {
  return *g.getNode(id).as<dsg::ObjectNodeAttributes>();
}

Eigen::AlignedBox3d boxOf(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::AlignedBox3d b;
  for (const auto& p : pts) b.extend(p);
  return b;
}

bool insideObb(const dsg::BoundingBox& b, const Eigen::Vector3d& p, double margin) {
  const Eigen::Vector3d local = b.rotation.conjugate() * (p - b.center);
  return (local.cwiseAbs() - b.dimensions / 2).maxCoeff() <= margin;
}

// The object node of class `c` whose centroid is nearest to `p`.
std::optional<dsg::NodeId> nearestObject(const dsg::SceneGraph& g, Cls c, const Eigen::Vector3d& p) {
  std::optional<dsg::NodeId> best;
  double d = 1e9;
  for (dsg::NodeId id : objectIds(g)) {
    const auto& a = attrs(g, id);
    if (a.semantic_label == c && (a.position - p).norm() < d) d = (a.position - p).norm(), best = id;
  }
  return best;
}

TEST(ObjectExtractor, OneObjectPerKnownObjectWithClassCentroidAndBox) {
  const SyntheticScene scene = furnishedRoom();
  Mapped run;
  ObjectExtractor extractor;
  integrate(scene, aroundRoom({3.0, 2.4, 1.3}), run, &extractor);
  const auto ids = objectIds(run.graph);
  for (dsg::NodeId id : ids) {
    const auto& a = attrs(run.graph, id);
    std::printf("%s %s at (%.2f %.2f %.2f) dims (%.2f %.2f %.2f)\n", dsg::symbolName(id).c_str(), a.name.c_str(),
                a.position.x(), a.position.y(), a.position.z(), a.bounding_box.dimensions.x(),
                a.bounding_box.dimensions.y(), a.bounding_box.dimensions.z());
  }
  ASSERT_EQ(ids.size(), kFurniture.size());
  std::set<dsg::NodeId> matched;
  for (const KnownObject& o : kFurniture) {
    const auto& pts = run.visible.at(o.instance);
    const Eigen::Vector3d centre = boxOf(pts).center();
    const auto id = nearestObject(run.graph, o.class_id, centre);
    ASSERT_TRUE(id) << "instance " << o.instance;
    matched.insert(*id);
    const auto& a = attrs(run.graph, *id);
    // Bound: the cluster's box is the box of its voxel cubes. Each visible surface point lies in
    // a surface voxel (|tsdf| < 1 voxel holds for the cube a point lies in: <= sqrt(3)/2 voxel),
    // and the selected voxels reach at most 1 voxel off the surface plus half a cube, so each
    // face of the box lies within [0, 1.5] voxels outside the visible part's: the centre is off
    // by <= 0.75 voxel per axis, 0.13 m in norm at 0.10 m voxels.
    const double error = (a.position - centre).norm();
    EXPECT_LE(error, 0.13) << a.name;
    EXPECT_EQ(a.name, mesh::className(mesh::ClassId{o.class_id}));
    EXPECT_EQ(a.bounding_box.type, dsg::BoundingBox::Type::kObb);
    // The OBB encloses every voxel cube, hence every visible point that lies in a surface
    // voxel of the object: all but the few whose voxel took another label at a contact.
    std::size_t inside = 0;
    for (const auto& p : pts) inside += insideObb(a.bounding_box, p, 1e-3) ? 1 : 0;
    EXPECT_GE(static_cast<double>(inside), 0.98 * static_cast<double>(pts.size())) << a.name;
    double worst = 0.0;  // farthest a visible point lies outside the box [m]
    for (const auto& p : pts) {
      const Eigen::Vector3d local = a.bounding_box.rotation.conjugate() * (p - a.bounding_box.center);
      worst = std::max(worst, (local.cwiseAbs() - a.bounding_box.dimensions / 2).maxCoeff());
    }
    EXPECT_LE(worst, 0.1) << a.name;
    std::printf("%s: centroid error %.3f m, %.4f of %zu visible points inside the OBB, worst %.3f m out\n",
                a.name.c_str(), error, static_cast<double>(inside) / static_cast<double>(pts.size()),
                pts.size(), worst);
    EXPECT_NEAR(a.orientation.norm(), 1.0, 1e-9);
    // Metadata per dsgx_layout.h.
    namespace keys = dsg::layout::keys;
    const auto& probs = a.metadata.at(keys::kClassProbabilities);
    double sum = 0.0, best = 0.0;
    std::string best_name;
    for (const auto& [name, p] : probs.items()) {
      sum += p.get<double>();
      if (p.get<double>() > best) best = p.get<double>(), best_name = name;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_EQ(best_name, a.name);
    const auto& aabb = a.metadata.at(keys::kAabb);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(0.5 * (aabb["min"][i].get<double>() + aabb["max"][i].get<double>()), a.position[i], 1e-9);
    EXPECT_GE(a.metadata.at(keys::kNumPoints).get<int>(), 8);
    const auto rgb = mesh::classColor(mesh::ClassId{o.class_id});
    EXPECT_EQ(a.color, (dsg::Color{rgb[0], rgb[1], rgb[2], 255}));
  }
  EXPECT_EQ(matched.size(), kFurniture.size());
  for (dsg::NodeId id : ids) EXPECT_FALSE(mesh::isStructure(mesh::ClassId{static_cast<Cls>(attrs(run.graph, id).semantic_label)}));
}

TEST(ObjectExtractor, StructureIsNeverAnObject) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {5, 4, 2.6});
  scene.addBox({1.0, 1.0, 0}, {2.0, 2.0, 1.0}, cls("wall"), 10);     // a wall pillar
  scene.addBox({3.0, 1.0, 0}, {3.2, 3.0, 2.0}, cls("door"), 11);
  Mapped run;
  ObjectExtractor extractor;
  integrate(scene, aroundRoom({2.5, 2.8, 1.3}), run, &extractor);
  EXPECT_TRUE(objectIds(run.graph).empty());
  EXPECT_GT(run.map.semantics().blockCount(), 0u);
}

// Two chairs side by side, `gap_m` apart.
std::size_t chairsFound(double gap_m) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {5, 4, 2.6});
  scene.addBox({1.5, 2.8, 0}, {1.95, 3.25, 0.9}, cls("chair"), 10);
  scene.addBox({1.95 + gap_m, 2.8, 0}, {2.4 + gap_m, 3.25, 0.9}, cls("chair"), 11);
  Mapped run;
  ObjectExtractor extractor;
  integrate(scene, aroundRoom({2.2, 1.2, 1.3}), run, &extractor);
  return objectIds(run.graph).size();
}

TEST(ObjectExtractor, ToleranceSeparatesBoxesHalfAMetreApartAndJoinsTouchingOnes) {
  // 0.5 m apart: the surface voxels of the two boxes are >= 0.3 m apart, beyond 0.18 m.
  EXPECT_EQ(chairsFound(0.5), 2u);
  // 5 cm apart: the gap is narrower than a voxel, the faces' voxels touch.
  EXPECT_EQ(chairsFound(0.05), 1u);
}

// Boxes of class `c` along a wall, touching, each `width_m` wide along x (0.6 m deep,
// `height_m` high), first at x = 1.0; the nodes found and the centre of each box.
struct Row {
  std::vector<dsg::NodeId> ids;
  std::vector<Eigen::Vector3d> centres;
  dsg::SceneGraph graph;
};
Row rowOf(Cls c, std::initializer_list<double> widths_m, double height_m, bool incremental) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {5, 4, 2.6});
  Row row;
  double x = 1.0;
  std::uint32_t instance = 10;
  for (const double w : widths_m) {
    scene.addBox({x, 3.4, 0}, {x + w, 4.0, height_m}, c, instance++);
    row.centres.emplace_back(x + w / 2, 3.7, height_m / 2);
    x += w;
  }
  Mapped run;
  ObjectExtractor extractor;
  const auto poses = aroundRoom({2.2, 1.5, 1.3});
  integrate(scene, poses, run, incremental ? &extractor : nullptr);
  if (!incremental) extractor.updateAll(run.map, run.graph);
  row.ids = objectIds(run.graph);
  row.graph = std::move(run.graph);
  return row;
}

// Each box of the row has a node of its class within `tolerance_m` along the row (one-to-one,
// nearest).
void expectOneNodePerBox(const Row& row, Cls c, double tolerance_m) {
  ASSERT_EQ(row.ids.size(), row.centres.size());
  std::set<dsg::NodeId> used;
  for (const Eigen::Vector3d& centre : row.centres) {
    const auto id = nearestObject(row.graph, c, centre);
    ASSERT_TRUE(id);
    EXPECT_TRUE(used.insert(*id).second);
    const Eigen::Vector3d p = attrs(row.graph, *id).position;
    // Along the row (x) the cut decides; across it the unseen back face biases the centre.
    EXPECT_LT(std::abs(p.x() - centre.x()), tolerance_m) << centre.transpose() << " vs " << p.transpose();
    EXPECT_LT((p - centre).head<2>().norm(), 2 * tolerance_m);
  }
}

TEST(ObjectExtractor, RowsOfTouchingInstancesSplitByTheClassWidth) {
  // Three kitchen cabinet modules (0.6 m) touching: one cluster, cut into three.
  for (const bool incremental : {false, true}) {
    const Row cabinets = rowOf(cls("cabinet"), {0.6, 0.6, 0.6}, 0.85, incremental);
    expectOneNodePerBox(cabinets, cls("cabinet"), 0.15);
  }
  // Three chairs (0.45 m) pushed together.
  expectOneNodePerBox(rowOf(cls("chair"), {0.45, 0.45, 0.45}, 0.9, false), cls("chair"), 0.15);
  // Four modules of unequal widths: equal cuts (no seam shows in the voxels), each node still
  // within 0.15 m of its module.
  expectOneNodePerBox(rowOf(cls("cabinet"), {0.5, 0.7, 0.6, 0.6}, 0.85, false), cls("cabinet"), 0.15);
}

TEST(ObjectExtractor, LongObjectsWithoutARowPriorOrShortRowsStayWhole) {
  // A 2.4 m sofa (no instance width) and a 1.2 m chest (two cabinet widths) are one object.
  EXPECT_EQ(rowOf(cls("sofa"), {2.4}, 0.85, false).ids.size(), 1u);
  EXPECT_EQ(rowOf(cls("cabinet"), {1.2}, 0.8, false).ids.size(), 1u);
  // Two touching chairs are one cluster only 2 widths long: not cut.
  EXPECT_EQ(rowOf(cls("chair"), {0.45, 0.45}, 0.9, false).ids.size(), 1u);
  // With the prior switched off the cabinet row is one object.
  {
    SyntheticScene scene;
    scene.addRoom({0, 0, 0}, {5, 4, 2.6});
    for (int i = 0; i < 3; ++i)
      scene.addBox({1.0 + 0.6 * i, 3.4, 0}, {1.6 + 0.6 * i, 4.0, 0.85}, cls("cabinet"), 10 + i);
    Mapped run;
    integrate(scene, aroundRoom({2.2, 1.5, 1.3}), run, nullptr);
    ObjectsConfig cfg;
    cfg.instance_width_per_class_m.clear();
    ObjectExtractor extractor(cfg);
    extractor.updateAll(run.map, run.graph);
    EXPECT_EQ(objectIds(run.graph).size(), 1u);
  }
}

// A 1.0 x 0.6 x 1.8 m wardrobe against the wall y = 4 (or `gap_m` in front of it), seen
// from the poses; the node's position with box completion on or off.
Eigen::Vector3d wardrobeSeen(const std::vector<Eigen::Isometry3d>& poses, double gap_m, bool complete) {
  SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {5, 4, 2.6});
  scene.addBox({2.0, 3.4 - gap_m, 0}, {3.0, 4.0 - gap_m, 1.8}, cls("wardrobe"), 10);
  Mapped run;
  integrate(scene, poses, run, nullptr);
  ObjectsConfig cfg;
  cfg.wall_completion_max_m = complete ? 0.6 : 0.0;
  ObjectExtractor extractor(cfg);
  extractor.updateAll(run.map, run.graph);
  const auto id = nearestObject(run.graph, cls("wardrobe"), {2.5, 3.7 - gap_m, 0.9});
  return id ? attrs(run.graph, *id).position : Eigen::Vector3d::Constant(1e9);
}

std::vector<Eigen::Isometry3d> frontViews() {
  std::vector<Eigen::Isometry3d> poses;
  for (const double x : {1.8, 2.5, 3.2}) poses.push_back(places::testing::lookAt({x, 1.2, 1.3}, {2.5, 3.7, 0.9}));
  return poses;
}

TEST(ObjectExtractor, OneSidedBoxesAreCompletedToTheWallBehindThem) {
  const Eigen::Vector3d truth(2.5, 3.7, 0.9);
  // Seen only from the front: the observed box is the front face and the top's edge.
  const Eigen::Vector3d observed = wardrobeSeen(frontViews(), 0.0, false);
  const Eigen::Vector3d completed = wardrobeSeen(frontViews(), 0.0, true);
  EXPECT_GT(std::abs(observed.y() - truth.y()), 0.15);
  EXPECT_LT(std::abs(completed.y() - truth.y()), 0.08) << completed.transpose();
  EXPECT_LT(std::abs(completed.x() - truth.x()), 0.08);
}

TEST(ObjectExtractor, BoxesWithSeenFreeSpaceBehindAreNotCompleted) {
  // 0.4 m in front of the wall and seen from the side too: the gap behind it was observed
  // free, so the box stays as observed.
  auto poses = frontViews();
  poses.push_back(places::testing::lookAt({4.6, 3.6, 1.3}, {2.5, 3.6, 0.9}));
  poses.push_back(places::testing::lookAt({0.4, 3.6, 1.3}, {2.5, 3.6, 0.9}));
  const Eigen::Vector3d on = wardrobeSeen(poses, 0.4, true);
  const Eigen::Vector3d off = wardrobeSeen(poses, 0.4, false);
  EXPECT_LT((on - off).norm(), 1e-9) << on.transpose() << " vs " << off.transpose();
}

TEST(ObjectExtractor, ReobservationKeepsNodeIds) {
  const SyntheticScene scene = furnishedRoom();
  const auto poses = aroundRoom({3.0, 2.4, 1.3});
  Mapped run;
  ObjectExtractor extractor;
  // First half of the turn, then the whole turn again from another point.
  integrate(scene, {poses.begin(), poses.begin() + 5}, run, &extractor);
  std::map<dsg::NodeId, std::pair<Cls, Eigen::Vector3d>> first;
  for (dsg::NodeId id : objectIds(run.graph))
    first[id] = {static_cast<Cls>(attrs(run.graph, id).semantic_label), attrs(run.graph, id).position};
  ASSERT_FALSE(first.empty());
  integrate(scene, poses, run, &extractor);
  integrate(scene, aroundRoom({3.3, 2.0, 1.2}), run, &extractor);
  const auto ids = objectIds(run.graph);
  EXPECT_EQ(ids.size(), kFurniture.size());
  for (const auto& [id, seen] : first) {
    ASSERT_TRUE(run.graph.hasNode(id)) << dsg::symbolName(id);
    EXPECT_EQ(attrs(run.graph, id).semantic_label, seen.first);
    EXPECT_LT((attrs(run.graph, id).position - seen.second).norm(), 1.0);
  }
  // Looking again at what is mapped changes nothing: same ids, no node added or removed.
  const auto before = dsg::dumpDsg(run.graph, kNoStamp);
  ObjectUpdateStats last;
  for (const auto& T : poses) last = extractor.update(run.map, run.graph, T.translation());
  EXPECT_EQ(last.dirty_blocks, 0u);
  EXPECT_EQ(dsg::dumpDsg(run.graph, kNoStamp), before);
}

TEST(ObjectExtractor, DeterministicAndEqualToBatch) {
  const SyntheticScene scene = furnishedRoom();
  const auto poses = aroundRoom({3.0, 2.4, 1.3});
  Mapped a, b;
  ObjectExtractor ea, eb;
  integrate(scene, poses, a, &ea);
  integrate(scene, poses, b, &eb);
  EXPECT_EQ(dsg::dumpDsg(a.graph, kNoStamp), dsg::dumpDsg(b.graph, kNoStamp));
  // A batch extraction of the final map finds the same member voxels as the incremental one.
  dsg::SceneGraph batch_graph;
  ObjectExtractor batch;
  batch.updateAll(a.map, batch_graph);
  std::vector<std::vector<places::GlobalIndex>> inc, bat;
  for (const auto& [id, o] : ea.objects()) inc.push_back(o.voxels);
  for (const auto& [id, o] : batch.objects()) bat.push_back(o.voxels);
  std::sort(inc.begin(), inc.end());
  std::sort(bat.begin(), bat.end());
  EXPECT_EQ(inc, bat);
}

TEST(ObjectExtractor, BatchPassSearchesTheBoxesRefittedAlongEarlierAxes) {
  // Every growth refitted along the axes of the first, partial view (refit fraction 10): a
  // batch pass after the incremental updates (the session's finish) searches every box not
  // searched on its final voxels, so the boxes are a batch extraction's.
  const SyntheticScene scene = furnishedRoom();
  ObjectsConfig config;
  config.obb_refit_fraction = 10.0;
  Mapped a;
  ObjectExtractor incremental(config);
  integrate(scene, aroundRoom({3.0, 2.4, 1.3}), a, &incremental);
  incremental.updateAll(a.map, a.graph);
  dsg::SceneGraph batch_graph;
  ObjectExtractor batch(config);
  batch.updateAll(a.map, batch_graph);
  std::map<std::vector<places::GlobalIndex>, mesh::OrientedBox> batch_boxes;
  for (const auto& [id, o] : batch.objects()) batch_boxes[o.voxels] = o.summary.obb;
  ASSERT_FALSE(batch_boxes.empty());
  for (const auto& [id, o] : incremental.objects()) {
    ASSERT_TRUE(batch_boxes.count(o.voxels));
    const mesh::OrientedBox& want = batch_boxes.at(o.voxels);
    EXPECT_TRUE(o.summary.obb.center.isApprox(want.center, 1e-9)) << dsg::symbolName(id);
    EXPECT_TRUE(o.summary.obb.half_extents_m.isApprox(want.half_extents_m, 1e-9))
        << dsg::symbolName(id);
  }
}

TEST(ObjectExtractor, RemovesObjectsWhoseSupportVanished) {
  const SyntheticScene scene = furnishedRoom();
  Mapped run;
  ObjectExtractor extractor;
  integrate(scene, aroundRoom({3.0, 2.4, 1.3}), run, &extractor);
  const auto chair = nearestObject(run.graph, cls("chair"), {1.2, 1.0, 0.45});
  ASSERT_TRUE(chair);
  const std::size_t before = objectIds(run.graph).size();
  // The chair's voxels are no longer surface (as after the chair was carried away and the
  // TSDF saw free space there).
  auto& tsdf = run.map.tsdf();
  for (const auto& v : extractor.findObject(*chair)->voxels) {
    tsdf.findVoxel(v)->weight = 0.0f;
    ++tsdf.findBlock(run.map.geometry().blockOf(v))->generation;
  }
  const auto stats = extractor.update(run.map, run.graph, {3.0, 2.4, 1.3});
  EXPECT_EQ(stats.removed, 1u);
  EXPECT_FALSE(run.graph.hasNode(*chair));
  EXPECT_EQ(extractor.findObject(*chair), nullptr);
  EXPECT_EQ(objectIds(run.graph).size(), before - 1);
}

// Writes an object-surface voxel by hand: TSDF on the surface, `n` fused labels of `c`.
void paint(places::VoxelMap& map, const places::GlobalIndex& g, Cls c, int n = 3) {
  auto& t = map.tsdf().allocateVoxel(g);
  t.distance_m = 0.0f;
  t.weight = 1.0f;
  auto& s = map.semantics().allocateVoxel(g);
  for (int i = 0; i < n; ++i) map.semanticModel().update(s, c);
  ++map.tsdf().findBlock(map.geometry().blockOf(g))->generation;
  ++map.semantics().findBlock(map.geometry().blockOf(g))->generation;
}

// The 12 edges of a cube of side 11 voxels at the origin, and a 3^3 cube at its centre.
void paintFrame(places::VoxelMap& map, Cls c) {
  for (int i = 0; i <= 10; ++i)
    for (int a : {0, 10})
      for (int b : {0, 10}) {
        paint(map, {i, a, b}, c);
        paint(map, {a, i, b}, c);
        paint(map, {a, b, i}, c);
      }
}
void paintCore(places::VoxelMap& map, Cls c) {
  for (int x = 4; x <= 6; ++x)
    for (int y = 4; y <= 6; ++y)
      for (int z = 4; z <= 6; ++z) paint(map, {x, y, z}, c);
}

TEST(ObjectExtractor, ObjectsWhoseBoxesContainEachOtherMerge) {
  {  // Core first, frame later: the frame joins the core's node.
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor;
    paintCore(map, cls("box"));
    extractor.update(map, graph, {0.5, 0.5, 0.5});
    ASSERT_EQ(objectIds(graph).size(), 1u);
    const dsg::NodeId core = objectIds(graph)[0];
    paintFrame(map, cls("box"));
    extractor.update(map, graph, {0.5, 0.5, 0.5});
    ASSERT_EQ(objectIds(graph), std::vector<dsg::NodeId>{core});
    EXPECT_EQ(extractor.findObject(core)->voxels.size(), 27u + 12 * 9 + 8);
  }
  {  // Both at once (batch).
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor;
    paintFrame(map, cls("box"));
    paintCore(map, cls("box"));
    extractor.updateAll(map, graph);
    EXPECT_EQ(objectIds(graph).size(), 1u);
  }
  {  // Different classes do not merge.
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor;
    paintFrame(map, cls("shelf"));
    paintCore(map, cls("box"));
    extractor.updateAll(map, graph);
    EXPECT_EQ(objectIds(graph).size(), 2u);
  }
}

// Table-class voxels x in [x0, x1], y in [0, 4], z in [0, 2].
void paintSlab(places::VoxelMap& map, Cls c, int x0, int x1) {
  for (int x = x0; x <= x1; ++x)
    for (int y = 0; y <= 4; ++y)
      for (int z = 0; z <= 2; ++z) paint(map, {x, y, z}, c);
}

std::vector<std::vector<places::GlobalIndex>> voxelSets(const ObjectExtractor& e) {
  std::vector<std::vector<places::GlobalIndex>> out;
  for (const auto& [id, o] : e.objects()) out.push_back(o.voxels);
  std::sort(out.begin(), out.end());
  return out;
}

// Three table pieces in a row along x: A (x 0-4, 75 voxels), B (x 6-7, 30), C (x 9-13, 75).
// B touches A and C (box gaps 0.1 m) and is small beside either (30 <= 0.6 * 75): it joins
// the one it is tested against first; the union is then too large for the other to join
// (75 > 0.6 * 105), and A and C lie 0.4 m apart. A batch tests clusters in voxel order: A + B,
// C. An incremental run that saw C, then A, then B joins B to C, the older node. The finish
// (updateAll) gives the batch's objects whatever the order of the views, with the ids of the
// nodes that survive, and leaves an unchanged object elsewhere as it was (another module's
// metadata included).
TEST(ObjectExtractor, FinishGivesTheBatchObjectsWhateverTheOrderOfViewsAndKeepsIds) {
  const Cls table = cls("table");
  places::VoxelMap map;
  dsg::SceneGraph graph;
  ObjectExtractor extractor;
  const Eigen::Vector3d sensor(0.7, 0.25, 1.0);
  paintSlab(map, table, 9, 13);
  paintSlab(map, cls("box"), 30, 33);
  extractor.update(map, graph, sensor);
  ASSERT_EQ(objectIds(graph).size(), 2u);
  const dsg::NodeId c_id = *nearestObject(graph, table, {1.15, 0.25, 0.15});
  const dsg::NodeId box_id = *nearestObject(graph, cls("box"), {3.2, 0.25, 0.15});
  graph.findNode(box_id)->as<dsg::ObjectNodeAttributes>()->metadata["other_module"] = 7;
  const dsg::ObjectNodeAttributes box_before = attrs(graph, box_id);
  paintSlab(map, table, 0, 4);
  extractor.update(map, graph, sensor);
  const dsg::NodeId a_id = *nearestObject(graph, table, {0.25, 0.25, 0.15});
  ASSERT_NE(a_id, c_id);
  paintSlab(map, table, 6, 7);
  extractor.update(map, graph, sensor);
  // The history's result: B with C.
  ASSERT_EQ(objectIds(graph).size(), 3u);
  ASSERT_EQ(extractor.findObject(c_id)->voxels.size(), 105u);
  ASSERT_EQ(extractor.findObject(a_id)->voxels.size(), 75u);

  ObjectExtractor batch;
  dsg::SceneGraph batch_graph;
  batch.updateAll(map, batch_graph);
  const auto stats = extractor.updateAll(map, graph);
  EXPECT_TRUE(voxelSets(extractor) == voxelSets(batch));
  EXPECT_EQ(stats.added + stats.removed, 0u);
  EXPECT_EQ(objectIds(graph).size(), 3u);
  ASSERT_TRUE(extractor.findObject(a_id) && extractor.findObject(c_id) && extractor.findObject(box_id));
  EXPECT_EQ(extractor.findObject(a_id)->voxels.size(), 105u);  // A + B keeps A's id
  EXPECT_EQ(extractor.findObject(c_id)->voxels.size(), 75u);
  // Node attributes: the batch's, under the kept ids.
  for (const dsg::NodeId id : {a_id, c_id}) {
    const auto& a = attrs(graph, id);
    const auto ref = nearestObject(batch_graph, table, a.position);
    ASSERT_TRUE(ref);
    EXPECT_LT((attrs(batch_graph, *ref).position - a.position).norm(), 1e-9);
    EXPECT_TRUE(attrs(batch_graph, *ref).bounding_box.dimensions.isApprox(a.bounding_box.dimensions, 1e-9));
  }
  // The unchanged box: same node, attributes and metadata.
  const auto& box = attrs(graph, box_id);
  EXPECT_EQ(box.metadata, box_before.metadata);
  EXPECT_EQ(box.metadata.value("other_module", 0), 7);
  EXPECT_EQ(box.position, box_before.position);
  EXPECT_EQ(box.bounding_box.dimensions, box_before.bounding_box.dimensions);
  EXPECT_EQ(box.bounding_box.center, box_before.bounding_box.center);
}

// A table top (10 x 6 voxels at z = 7) and a 9-voxel piece of class `piece` spanning x in
// [x0, x0 + 2], y = 2, z in [z0, z0 + 2]: a leg seen below the top past an occluder.
std::size_t objectsWithPiece(Cls piece, int x0, int z0, bool incremental = false) {
  places::VoxelMap map;
  dsg::SceneGraph graph;
  ObjectExtractor extractor;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 6; ++y) paint(map, {x, y, 7}, cls("table"));
  if (incremental) extractor.update(map, graph, {0.5, 0.3, 0.7});
  for (int x = x0; x <= x0 + 2; ++x)
    for (int z = z0; z <= z0 + 2; ++z) paint(map, {x, 2, z}, piece);
  if (incremental)
    extractor.update(map, graph, {0.5, 0.3, 0.7});
  else
    extractor.updateAll(map, graph);
  return objectIds(graph).size();
}

TEST(ObjectExtractor, FragmentsJoinTheObjectAboveOrBelowThem) {
  // Box gap 0.2 m (z 2..4 below z 7), footprint inside the top's: one table.
  EXPECT_EQ(objectsWithPiece(cls("table"), 1, 2), 1u);
  EXPECT_EQ(objectsWithPiece(cls("table"), 1, 2, /*incremental=*/true), 1u);
  // Beside the top (footprint outside it): 0.2 m away a touching fragment (within
  // fragment_touch_gap_m, 0.3 m) of the table; 0.4 m away two objects, as chairs at a table.
  EXPECT_EQ(objectsWithPiece(cls("table"), 12, 5), 1u);
  EXPECT_EQ(objectsWithPiece(cls("table"), 14, 5), 2u);
  // Too far below (0.5 m gap), or of another class: two objects.
  EXPECT_EQ(objectsWithPiece(cls("table"), 1, -1), 2u);
  EXPECT_EQ(objectsWithPiece(cls("chair"), 1, 2), 2u);
  // The rule switched off.
  {
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectsConfig cfg;
    cfg.fragment_gap_m = 0.0;
    cfg.fragment_touch_gap_m = 0.0;
    ObjectExtractor extractor(cfg);
    for (int x = 0; x < 10; ++x)
      for (int y = 0; y < 6; ++y) paint(map, {x, y, 7}, cls("table"));
    for (int x = 1; x <= 3; ++x)
      for (int z = 2; z <= 4; ++z) paint(map, {x, 2, z}, cls("table"));
    extractor.updateAll(map, graph);
    EXPECT_EQ(objectIds(graph).size(), 2u);
  }
}

// A floor lamp as the map sees it: a 3 x 3 x 2 base on the floor and a 3 x 3 x 3 shade whose
// lowest voxel row is `top_z` (13: 1.1 m above the base; the pole is thinner than a voxel), of
// class `c`; the objects found.
std::size_t floorLampObjects(Cls c, const ObjectsConfig& cfg = {}, int top_z = 13) {
  places::VoxelMap map;
  dsg::SceneGraph graph;
  ObjectExtractor extractor(cfg);
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) {
      for (int z = 0; z < 2; ++z) paint(map, {x, y, z}, c);
      for (int z = top_z; z < top_z + 3; ++z) paint(map, {x, y, z}, c);
    }
  extractor.updateAll(map, graph);
  return objectIds(graph).size();
}

TEST(ObjectExtractor, AFloorLampsBaseAndShadeAreOneLamp) {
  // Box gap 1.1 m: beyond fragment_gap_m (0.3 m) but within the lamp's 1.5 m.
  EXPECT_EQ(floorLampObjects(cls("lamp")), 1u);
  // Another class keeps the 0.3 m gap: two objects.
  EXPECT_EQ(floorLampObjects(cls("table")), 2u);
  ObjectsConfig cfg;
  cfg.fragment_gap_per_class_m.clear();
  EXPECT_EQ(floorLampObjects(cls("lamp"), cfg), 2u);
  cfg.fragment_gap_per_class_m = {{"lamp", 1.0}};
  EXPECT_EQ(floorLampObjects(cls("lamp"), cfg), 2u);
}

TEST(ObjectExtractor, AShowersTrayAndHeadAreOneShower) {
  // The shower's head 1.1 m above its tray, and 1.6 m (z 1.8-2.1 m): beyond the lamp's 1.5 m,
  // within the shower's 2.0 m.
  EXPECT_EQ(floorLampObjects(cls("shower")), 1u);
  EXPECT_EQ(floorLampObjects(cls("shower"), {}, 18), 1u);
  EXPECT_EQ(floorLampObjects(cls("lamp"), {}, 18), 2u);
}

TEST(ObjectExtractor, SmallClustersInsideAnotherClassesBoxAreDroppedWhenEnabled) {
  // A cabinet (front face x 0-5, y 0, z 10-18; top edge at y 3) and 4 lamp voxels at height
  // `lamp_z` in its footprint: inside its box (z 10, its lower edge) they are mislabelled
  // cabinet voxels; above it (z 20), a lamp on the cabinet.
  const auto lamps = [](int lamp_z, int lamp_voxels, const ObjectsConfig& cfg) {
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor(cfg);
    for (int x = 0; x <= 5; ++x) {
      for (int z = 10; z <= 18; ++z) paint(map, {x, 0, z}, cls("cabinet"));
      for (int y = 1; y <= 3; ++y) paint(map, {x, y, 18}, cls("cabinet"));
    }
    for (int i = 0; i < lamp_voxels; ++i) paint(map, {2 + i % 2, 1 + (i / 2) % 2, lamp_z + i / 4}, cls("lamp"));
    extractor.updateAll(map, graph);
    std::size_t n = 0;
    for (const dsg::NodeId id : objectIds(graph)) n += attrs(graph, id).name == "lamp" ? 1 : 0;
    return n;
  };
  ObjectsConfig on;
  on.small_inside_other_ratio = 0.5;
  EXPECT_EQ(lamps(10, 4, on), 0u);
  EXPECT_EQ(lamps(20, 4, on), 1u);
  EXPECT_EQ(lamps(10, 8, on), 1u);  // min_points 8: an object whatever lies around it
  EXPECT_EQ(lamps(10, 4, {}), 1u);  // off by default
}

TEST(ObjectExtractor, SmallClassesHaveTheirOwnMinPoints) {
  // A 6-voxel lamp (a wall uplight seen from the front) and a 6-voxel box far apart.
  const auto found = [](const ObjectsConfig& cfg) {
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor(cfg);
    for (int x = 0; x < 3; ++x)
      for (int z = 0; z < 2; ++z) {
        paint(map, {x, 0, 20 + z}, cls("lamp"));
        paint(map, {x + 30, 0, z}, cls("box"));
      }
    extractor.updateAll(map, graph);
    std::vector<std::string> names;
    for (const dsg::NodeId id : objectIds(graph)) names.push_back(attrs(graph, id).name);
    return names;
  };
  EXPECT_EQ(found({}), std::vector<std::string>{"lamp"});  // lamp: 5, others: min_points 8
  ObjectsConfig cfg;
  cfg.min_points_per_class.clear();
  EXPECT_TRUE(found(cfg).empty());
  cfg.min_points = 6;
  EXPECT_EQ(found(cfg).size(), 2u);
  cfg.min_points_per_class = {{"lamp", 7}};
  EXPECT_EQ(found(cfg), std::vector<std::string>{"box"});
}

TEST(ObjectExtractor, RowPiecesInsideAnotherPiecesBoxMergeAgain) {
  // A chair-class tube along x (2.0 m: four 0.5 m widths), hollow (its square wall y, z in
  // 0..9), with a rod along its axis (y, z in 4..5) joined to it by a cap at x = 0. The
  // three slices beyond the cap each fall apart into the wall and the rod (row_split.h); a
  // rod piece's box lies inside its wall's, so they merge again: four objects, not seven.
  const auto objects = [](double ratio) {
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectsConfig cfg;
    cfg.split_remerge_containment_ratio = ratio;
    ObjectExtractor extractor(cfg);
    for (int x = 0; x < 20; ++x)
      for (int y = 0; y < 10; ++y)
        for (int z = 0; z < 10; ++z) {
          const bool wall = y == 0 || y == 9 || z == 0 || z == 9;
          const bool rod = y >= 4 && y <= 5 && z >= 4 && z <= 5;
          if (wall || rod || x == 0) paint(map, {x, y, z}, cls("chair"));
        }
    extractor.updateAll(map, graph);
    return objectIds(graph).size();
  };
  EXPECT_EQ(objects(0.95), 4u);
  EXPECT_EQ(objects(2.0), 7u);  // never merge again
}

TEST(ObjectExtractor, MinPointsAndMaxExtentFilterClusters) {
  places::VoxelMap map;
  paintCore(map, cls("box"));                                   // 27 voxels, 0.3 m
  for (int i = 0; i < 40; ++i) paint(map, {20 + i, 20, 0}, cls("lamp"));  // 4 m long
  {
    dsg::SceneGraph graph;
    ObjectsConfig cfg;
    cfg.max_extent_per_class_m = {{"lamp", 2.0}};
    ObjectExtractor e(cfg);
    e.updateAll(map, graph);
    ASSERT_EQ(objectIds(graph).size(), 1u);
    EXPECT_EQ(attrs(graph, objectIds(graph)[0]).name, "box");
  }
  {
    dsg::SceneGraph graph;
    ObjectsConfig cfg;
    cfg.min_points = 28;
    ObjectExtractor e(cfg);
    e.updateAll(map, graph);
    ASSERT_EQ(objectIds(graph).size(), 1u);
    EXPECT_EQ(attrs(graph, objectIds(graph)[0]).name, "lamp");
  }
}

TEST(ObjectExtractor, IgnoredClassesAndBadConfig) {
  const SyntheticScene scene = furnishedRoom();
  ObjectsConfig cfg;
  cfg.ignored_classes = {"chair"};
  Mapped run;
  ObjectExtractor extractor(cfg);
  integrate(scene, aroundRoom({3.0, 2.4, 1.3}), run, &extractor);
  EXPECT_EQ(objectIds(run.graph).size(), 2u);
  for (dsg::NodeId id : objectIds(run.graph)) EXPECT_NE(attrs(run.graph, id).name, "chair");

  auto message = [](const ObjectsConfig& c) {
    try {
      ObjectExtractor e(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ObjectsConfig bad;
  bad.cluster_tolerance_m = 0.0;
  EXPECT_NE(message(bad).find("objects.cluster_tolerance_m"), std::string::npos);
  bad = {};
  bad.ignored_classes = {"unicorn"};
  EXPECT_NE(message(bad).find("objects.ignored_classes"), std::string::npos);
  bad = {};
  bad.max_extent_per_class_m = {{"unicorn", 1.0}};
  EXPECT_NE(message(bad).find("objects.max_extent_per_class_m"), std::string::npos);
  bad = {};
  bad.wall_completion_classes = {"unicorn"};
  EXPECT_NE(message(bad).find("objects.wall_completion_classes"), std::string::npos);
  bad = {};
  bad.instance_width_per_class_m = {{"unicorn", 0.5}};
  EXPECT_NE(message(bad).find("objects.instance_width_per_class_m"), std::string::npos);
  bad = {};
  bad.min_points_per_class = {{"unicorn", 5}};
  EXPECT_NE(message(bad).find("objects.min_points_per_class"), std::string::npos);
  bad = {};
  bad.fragment_gap_per_class_m = {{"unicorn", 1.0}};
  EXPECT_NE(message(bad).find("objects.fragment_gap_per_class_m"), std::string::npos);
  bad = {};
  bad.min_points_per_class = {{"lamp", 0.0}};
  EXPECT_NE(message(bad).find("objects.min_points_per_class"), std::string::npos);
  bad = {};
  bad.max_extent_m = 0.1;
  EXPECT_NE(message(bad).find("objects.max_extent_m"), std::string::npos);
}

TEST(ObjectExtractor, AttachesToNearestPlaceAndStaysUnattachedWithoutPlaces) {
  const SyntheticScene scene = furnishedRoom();
  Mapped run;
  ObjectExtractor extractor;
  integrate(scene, aroundRoom({3.0, 2.4, 1.3}), run, &extractor);
  for (dsg::NodeId id : objectIds(run.graph)) EXPECT_FALSE(run.graph.parent(id)) << "no places yet";
  // Places: one per corner region of the room, and one in the middle.
  auto addPlace = [&](std::uint64_t i, const Eigen::Vector3d& p, double r) {
    dsg::PlaceNodeAttributes a;
    a.position = p;
    a.distance = r;
    run.graph.addNode(dsg::layout::kPlaceLayer, dsg::NodeSymbol('p', i), a);
    return dsg::NodeId(dsg::NodeSymbol('p', i));
  };
  const auto p_chair1 = addPlace(0, {1.2, 1.8, 0.6}, 0.4);
  const auto p_middle = addPlace(1, {3.0, 2.4, 0.6}, 0.8);
  const auto p_table = addPlace(2, {3.0, 2.9, 0.6}, 0.4);
  extractor.update(run.map, run.graph, {3.0, 2.4, 1.3});
  const auto chair1 = *nearestObject(run.graph, cls("chair"), {1.2, 1.0, 0.45});
  const auto chair2 = *nearestObject(run.graph, cls("chair"), {4.6, 1.0, 0.45});
  const auto table = *nearestObject(run.graph, cls("table"), {3.0, 3.8, 0.4});
  EXPECT_EQ(run.graph.parent(chair1), p_chair1);
  EXPECT_EQ(run.graph.parent(chair2), p_middle);
  EXPECT_EQ(run.graph.parent(table), p_table);
  // A nearer place replaces the parent (one parent per node).
  const auto p_chair2 = addPlace(3, {4.6, 1.8, 0.6}, 0.4);
  EXPECT_EQ(extractor.attachAll(run.graph), objectIds(run.graph).size());
  EXPECT_EQ(run.graph.parent(chair2), p_chair2);
  EXPECT_EQ(run.graph.children(p_middle).size(), 0u);
}

}  // namespace
}  // namespace dsgx::objects
