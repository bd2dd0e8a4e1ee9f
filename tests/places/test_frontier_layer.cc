// The frontier nodes of the DSG (places/frontier_layer.h) on an analytic scene: a box room with
// a table, seen frame by frame from a moving camera. After every frame the graph's frontier
// nodes must be exactly the clusters of a fresh full extraction of the map (the reference:
// extractAllFrontiers + clusterFrontiers, not the layer's incremental extraction and
// clustering), with the
// attributes the header lists computed here from the voxels; the places proper keep their
// partition; a frontier node joins the place nearest it by a non-parent edge; the nodes survive
// a JSON round trip in their partition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "synthetic_frames.h"
#include "dsgx/core/error.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/frontier_layer.h"
#include "dsgx/render/camera.h"

namespace dsgx::places {
namespace {

namespace layout = dsg::layout;

render::Intrinsics camera() {
  render::Intrinsics k;
  k.width = 96;
  k.height = 72;
  k.fx = k.fy = 60.0;
  k.cx = 48.0;
  k.cy = 36.0;
  return k;
}

places::testing::SyntheticScene tableRoom() {
  places::testing::SyntheticScene scene;
  scene.addRoom({0, 0, 0}, {6, 5, 2.5});
  scene.addBox({2.0, 2.0, 0.0}, {2.8, 2.6, 0.9}, places::testing::SyntheticScene::cls("table"), 2);
  return scene;
}

Eigen::Isometry3d poseOf(int i) {
  return render::sensorPose({1.0 + 0.45 * i, 1.0 + 0.3 * i, 1.0}, 0.8 * i, 0.25);
}

FrontierLayerConfig bandConfig() {
  FrontierLayerConfig c;
  c.min_height_m = 0.3;
  c.max_height_m = 1.2;
  c.min_cluster_voxels = 5;
  c.max_cluster_voxels = 60;  // small enough that some clusters are split
  return c;
}

FrontierConfig voxelConfig(const FrontierLayerConfig& c) {
  FrontierConfig v;
  v.min_height_m = c.min_height_m;
  v.max_height_m = c.max_height_m;
  return v;
}

// One node against its reference cluster, every attribute recomputed from the voxels.
void expectNodeOf(const dsg::SceneGraph& graph, dsg::NodeId id, const FrontierCluster& ref,
                  const GridGeometry& geometry) {
  const dsg::Node* node = graph.findNode(id);
  ASSERT_NE(node, nullptr) << dsg::NodeSymbol(id).str();
  EXPECT_EQ(node->layer(), layout::kFrontierLayer);
  const auto* a = node->as<dsg::PlaceNodeAttributes>();
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->real_place);
  EXPECT_TRUE(a->active_frontier);
  EXPECT_EQ(a->num_frontier_voxels, ref.voxels.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), lo, hi;
  lo.setConstant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const GlobalIndex& g : ref.voxels) {
    const Eigen::Vector3d p = geometry.centerOf(g);
    mean += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  mean /= static_cast<double>(ref.voxels.size());
  EXPECT_LT((a->position - mean).norm(), 1e-9);
  for (const GlobalIndex& g : ref.voxels)  // the sphere holds every voxel centre ...
    EXPECT_LE((geometry.centerOf(g) - a->position).norm() + 0.5 * geometry.voxel_size_m,
              a->distance + 1e-12);
  double farthest = 0.0;  // ... and is no larger than it needs to be
  for (const GlobalIndex& g : ref.voxels)
    farthest = std::max(farthest, (geometry.centerOf(g) - a->position).norm());
  EXPECT_NEAR(a->distance, farthest + 0.5 * geometry.voxel_size_m, 1e-12);
  const Eigen::Vector3d extent = (hi - lo).array() + geometry.voxel_size_m;
  EXPECT_LT((a->frontier_scale - extent).norm(), 1e-9);
  EXPECT_NEAR(std::abs((a->orientation * Eigen::Vector3d::UnitX()).dot(ref.principal_axis)), 1.0,
              1e-9);
}

TEST(FrontierLayer, NodesAreTheClustersOfAFreshExtractionFrameByFrame) {
  const auto scene = tableRoom();
  VoxelMap map;
  dsg::SceneGraph graph;
  const FrontierLayerConfig config = bandConfig();
  FrontierLayer layer(config);
  std::size_t most = 0, kept = 0, unchanged = 0;
  std::vector<FrontierCluster> previous;
  std::vector<std::uint64_t> stamps;  // when each F<k>'s cluster last changed
  for (int i = 0; i < 10; ++i) {
    map.integrate(scene.render(camera(), poseOf(i)));
    const std::uint64_t stamp = 1000u * static_cast<unsigned>(i);
    const FrontierLayerStats stats = layer.update(map, 0.0, graph, stamp);
    const std::vector<FrontierCluster> ref =
        clusterFrontiers(extractAllFrontiers(map, voxelConfig(config), 0.0), map.geometry(),
                         config.max_cluster_voxels, config.min_cluster_voxels);
    const std::vector<dsg::NodeId> ids = graph.nodeIds(layout::kFrontierLayer);
    ASSERT_EQ(ids.size(), ref.size()) << "frame " << i;
    EXPECT_EQ(stats.nodes, ref.size());
    for (std::size_t k = 0; k < ref.size(); ++k) {
      EXPECT_EQ(ids[k], frontierNodeId(k));
      const FrontierCluster* c = layer.findCluster(ids[k]);
      ASSERT_NE(c, nullptr);
      EXPECT_EQ(c->voxels, ref[k].voxels) << "frame " << i << " cluster " << k;
      // Bit for bit: the planner's choices must not depend on what was kept.
      EXPECT_TRUE(c->centroid == ref[k].centroid) << "frame " << i << " cluster " << k;
      EXPECT_TRUE(c->principal_axis == ref[k].principal_axis);
      expectNodeOf(graph, ids[k], ref[k], map.geometry());
      const bool same = k < previous.size() && previous[k].voxels == ref[k].voxels;
      if (k >= stamps.size()) stamps.push_back(stamp);
      if (!same) stamps[k] = stamp;
      unchanged += same ? 1 : 0;
      EXPECT_EQ(graph.getNode(ids[k]).as<dsg::PlaceNodeAttributes>()->last_update_time_ns, stamps[k])
          << "frame " << i << " cluster " << k;
      EXPECT_GE(ref[k].voxels.size(), 5u);
      EXPECT_LE(ref[k].voxels.size(), 60u);
    }
    EXPECT_EQ(layer.findCluster(frontierNodeId(ref.size())), nullptr);
    most = std::max(most, ref.size());
    previous = ref;
    stamps.resize(ref.size());
    kept += stats.components_kept;
    EXPECT_LE(stats.components_kept, stats.components);
  }
  EXPECT_GT(most, 3u);  // the scene does have frontier to cluster
  EXPECT_GT(kept, 0u);  // and some updates kept components without clustering them again
  EXPECT_GT(unchanged, 0u);  // and some nodes were left as they were
  EXPECT_EQ(graph.numNodes(layout::kPlaceLayer), 0u);  // no place was made up
}

// Random churn on a hand-made map (blocks of 8 voxels): voxels flip between observed free and
// unobserved in a slab spanning many blocks, so components grow into, split across and merge
// over block borders. The layer's incremental clusters must equal a fresh clustering of a full
// extraction after every step.
TEST(FrontierLayer, IncrementalClustersEqualFreshOnesThroughRandomChurn) {
  VoxelMap map;
  const auto set = [&map](const GlobalIndex& g, bool free) {
    OccupancyVoxel& v = map.occupancy().allocateVoxel(g);
    v.observed = free;
    v.log_odds = free ? -0.4f : 0.0f;
    ++map.tsdf().allocateBlock(map.geometry().blockOf(g)).generation;  // what update() reads
  };
  unsigned state = 2024u;
  const auto next = [&state](int n) {
    state = state * 1103515245u + 12345u;
    return static_cast<int>((state >> 8) % static_cast<unsigned>(n));
  };
  FrontierLayerConfig config = bandConfig();
  config.min_cluster_voxels = 3;
  config.max_cluster_voxels = 25;
  FrontierLayer layer(config);
  dsg::SceneGraph graph;
  std::size_t kept = 0, compared = 0;
  for (int step = 0; step < 40; ++step) {
    // A few blobs of changes per step, anywhere in a 48 x 48 x 8 voxel slab (z 0.4-1.2 m).
    for (int blob = 0; blob < 3; ++blob) {
      const int cx = next(48), cy = next(48);
      const bool free = next(4) != 0;
      for (int k = 0; k < 25; ++k)
        set(GlobalIndex(cx + next(7) - 3, cy + next(7) - 3, 4 + next(8)), free);
    }
    // From step 25 on the floor is 0.1 m higher: one full re-extraction, then incremental again.
    const double floor_z = step < 25 ? 0.0 : 0.1;
    const FrontierLayerStats stats = layer.update(map, floor_z, graph, static_cast<unsigned>(step));
    const std::vector<FrontierCluster> ref =
        clusterFrontiers(extractAllFrontiers(map, voxelConfig(config), floor_z), map.geometry(),
                         config.max_cluster_voxels, config.min_cluster_voxels);
    if (step == 25) EXPECT_EQ(stats.components_kept, 0u) << "a new floor re-clusters everything";
    ASSERT_EQ(stats.nodes, ref.size()) << "step " << step;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      const FrontierCluster* c = layer.findCluster(frontierNodeId(k));
      ASSERT_NE(c, nullptr);
      ASSERT_EQ(c->voxels, ref[k].voxels) << "step " << step << " cluster " << k;
      EXPECT_TRUE(c->centroid == ref[k].centroid);
      ++compared;
    }
    EXPECT_EQ(graph.numNodes(layout::kFrontierLayer), ref.size());
    kept += stats.components_kept;
  }
  EXPECT_GT(compared, 100u);
  EXPECT_GT(kept, 20u);
}

TEST(FrontierLayer, ANodeJoinsItsNearestPlaceAndStaysOutOfThePlaces) {
  const auto scene = tableRoom();
  VoxelMap map;
  map.integrate(scene.render(camera(), poseOf(0)));
  dsg::SceneGraph graph;
  // Two places: frontier nodes join the nearer one, never as its child.
  dsg::PlaceNodeAttributes near, far;
  near.position = {1.0, 1.0, 0.6};
  near.distance = 0.4;
  far.position = {5.5, 4.5, 0.6};
  far.distance = 0.4;
  const dsg::NodeId p0 = dsg::NodeSymbol(layout::kPlacePrefix, 0).id();
  const dsg::NodeId p1 = dsg::NodeSymbol(layout::kPlacePrefix, 1).id();
  graph.addNode(layout::kPlaceLayer, p0, near);
  graph.addNode(layout::kPlaceLayer, p1, far);
  FrontierLayer layer(bandConfig());
  layer.update(map, 0.0, graph, 0);
  const std::vector<dsg::NodeId> ids = graph.nodeIds(layout::kFrontierLayer);
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(graph.nodeIds(layout::kPlaceLayer), (std::vector<dsg::NodeId>{p0, p1}));
  for (const dsg::NodeId id : ids) {
    const Eigen::Vector3d c = graph.getNode(id).attributes().position;
    // findNearestPlace: the containing sphere, else the nearest centre (equal radii here).
    const double d0 = (c - near.position).norm();
    const double d1 = (c - far.position).norm();
    const dsg::NodeId expected = d0 <= d1 ? p0 : p1;
    EXPECT_TRUE(graph.hasEdge(id, expected)) << dsg::NodeSymbol(id).str();
    EXPECT_FALSE(graph.hasEdge(id, expected == p0 ? p1 : p0));
    EXPECT_FALSE(graph.parent(id).has_value());
    EXPECT_TRUE(graph.children(expected).empty());
  }
  // The next update replaces the nodes (and their edges), it does not add to them.
  map.integrate(scene.render(camera(), poseOf(1)));
  layer.update(map, 0.0, graph, 1);
  std::size_t edges = 0;
  for (const dsg::NodeId id : graph.nodeIds(layout::kFrontierLayer)) {
    EXPECT_EQ(graph.getNode(id).layer(), layout::kFrontierLayer);
    edges += graph.hasEdge(id, p0) + graph.hasEdge(id, p1);
  }
  EXPECT_EQ(edges, graph.nodeIds(layout::kFrontierLayer).size());
  EXPECT_EQ(graph.numEdges(), edges);

  // The places change between updates (p0 goes, p2 comes near it), someone adds an edge of
  // their own to a frontier node and a stray node to the layer: after the next update every
  // frontier node has one edge, to its nearest place now, and the stray node is gone.
  graph.removeNode(p0);
  dsg::PlaceNodeAttributes moved = near;
  moved.position = {1.5, 1.2, 0.6};
  const dsg::NodeId p2 = dsg::NodeSymbol(layout::kPlacePrefix, 2).id();
  graph.addNode(layout::kPlaceLayer, p2, moved);
  const dsg::NodeId first = graph.nodeIds(layout::kFrontierLayer).front();
  graph.addEdge(first, graph.hasEdge(first, p1) ? p2 : p1);
  const dsg::NodeId stray = frontierNodeId(100000);
  graph.addNode(layout::kFrontierLayer, stray, dsg::PlaceNodeAttributes{});
  layer.update(map, 0.0, graph, 2);
  EXPECT_FALSE(graph.hasNode(stray));
  for (const dsg::NodeId id : graph.nodeIds(layout::kFrontierLayer)) {
    const Eigen::Vector3d c = graph.getNode(id).attributes().position;
    const dsg::NodeId expected = (c - moved.position).norm() <= (c - far.position).norm() ? p2 : p1;
    EXPECT_EQ(graph.getNode(id).adjacent(), (std::set<dsg::NodeId>{expected}))
        << dsg::NodeSymbol(id).str();
  }
  // The edges survive a JSON round trip.
  const dsg::SceneGraph back = dsg::parseDsg(dsg::dumpDsg(graph));
  for (const dsg::NodeId id : graph.nodeIds(layout::kFrontierLayer))
    EXPECT_EQ(back.getNode(id).adjacent(), graph.getNode(id).adjacent());
}

TEST(FrontierLayer, NodesKeepTheirPartitionThroughJson) {
  const auto scene = tableRoom();
  VoxelMap map;
  map.integrate(scene.render(camera(), poseOf(2)));
  dsg::SceneGraph graph;
  FrontierLayer layer(bandConfig());
  layer.update(map, 0.0, graph, 42);
  const dsg::SceneGraph back = dsg::parseDsg(dsg::dumpDsg(graph));
  const std::vector<dsg::NodeId> ids = graph.nodeIds(layout::kFrontierLayer);
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(back.nodeIds(layout::kFrontierLayer), ids);
  EXPECT_EQ(back.numNodes(layout::kPlaceLayer), 0u);
  for (const dsg::NodeId id : ids) {
    const auto* a = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    const auto* b = back.getNode(id).as<dsg::PlaceNodeAttributes>();
    ASSERT_NE(b, nullptr);
    EXPECT_FALSE(b->real_place);
    EXPECT_TRUE(b->active_frontier);
    EXPECT_EQ(b->num_frontier_voxels, a->num_frontier_voxels);
    EXPECT_EQ(b->last_update_time_ns, 42u);
    EXPECT_LT((b->position - a->position).norm(), 1e-9);
  }
}

TEST(FrontierLayer, DisabledItWritesNothingAndBadConfigsNameTheKey) {
  const auto scene = tableRoom();
  VoxelMap map;
  map.integrate(scene.render(camera(), poseOf(0)));
  dsg::SceneGraph graph;
  FrontierLayerConfig off = bandConfig();
  off.enable = false;
  FrontierLayer layer(off);
  EXPECT_EQ(layer.update(map, 0.0, graph, 0).nodes, 0u);
  EXPECT_EQ(graph.numNodes(), 0u);

  FrontierLayerConfig bad = bandConfig();
  bad.min_cluster_voxels = 0;
  try {
    FrontierLayer l(bad);
    FAIL() << "min_cluster_voxels 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dsg.frontiers.min_cluster_voxels"), std::string::npos)
        << e.what();
  }
  FrontierLayerConfig band = bandConfig();
  band.min_height_m = 1.5;
  band.max_height_m = 0.5;
  EXPECT_THROW(FrontierLayer l(band), InputError);
}

}  // namespace
}  // namespace dsgx::places
