// The planner's driving-height frontier (planner/src/dsg_planner_frontier.h) on an analytic
// map: a corridor of observed free space closed by observed walls, with one doorway in a
// side wall beyond which nothing is observed, and unobserved space above the corridor's free
// slab. The count is checked against a scan of the analytic sets (not of the map): a voxel
// is a frontier voxel when it is neither free nor wall, a sideways neighbour is free, its
// centre is in the sphere and in the height band. Also: the map's frontier clusters attached
// to their nearest place (frontier_source "clusters"), and a cluster's viewpoint accepted only
// where its camera sees the cluster.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dsg_planner_frontier.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/planner/visibility.h"

namespace dsgx::planner::detail {
namespace {

using places::GlobalIndex;

// Voxel units (0.1 m): the corridor is x in [0, 40), y in [0, 15), z in [0, 15) (1.5 m of
// observed free space; above it nothing is observed). Walls one voxel thick at y = -1 and
// y = 15, x = -1 and x = 40; the doorway is x in [10, 19) of the wall y = -1, z < 15.
bool inFree(int x, int y, int z) { return x >= 0 && x < 40 && y >= 0 && y < 15 && z >= 0 && z < 15; }
bool inDoorway(int x, int y, int z) { return y == -1 && x >= 10 && x < 19 && z >= 0 && z < 15; }
bool inWall(int x, int y, int z) {
  if (z < 0 || z >= 15 || inDoorway(x, y, z)) return false;
  const bool side = (y == -1 || y == 15) && x >= -1 && x <= 40;
  const bool end = (x == -1 || x == 40) && y >= -1 && y <= 15;
  return side || end;
}

places::VoxelMap corridorMap() {
  places::VoxelMap map;
  for (int z = -2; z < 17; ++z)
    for (int y = -3; y < 18; ++y)
      for (int x = -3; x < 43; ++x) {
        if (!inFree(x, y, z) && !inWall(x, y, z)) continue;
        places::OccupancyVoxel& v = map.occupancy().allocateVoxel(GlobalIndex(x, y, z));
        v.observed = true;
        v.log_odds = inFree(x, y, z) ? -0.4f : 0.85f;
      }
  return map;
}

std::size_t reference(const Eigen::Vector3d& centre, double radius_m, const FrontierBand& band) {
  std::size_t n = 0;
  for (int z = -5; z < 30; ++z)
    for (int y = -20; y < 35; ++y)
      for (int x = -20; x < 60; ++x) {
        const Eigen::Vector3d c((x + 0.5) * 0.1, (y + 0.5) * 0.1, (z + 0.5) * 0.1);
        if ((c - centre).norm() > radius_m) continue;
        if (c.z() < band.floor_z_m + band.min_height_m || c.z() > band.floor_z_m + band.max_height_m)
          continue;
        if (inFree(x, y, z) || inWall(x, y, z)) continue;
        if (inFree(x + 1, y, z) || inFree(x - 1, y, z) || inFree(x, y + 1, z) || inFree(x, y - 1, z))
          ++n;
      }
  return n;
}

dsg::NodeId addPlace(dsg::SceneGraph& graph, std::uint64_t index, const Eigen::Vector3d& p,
                     double r) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = r;
  const dsg::NodeId id = dsg::NodeSymbol(dsg::layout::kPlacePrefix, index);
  graph.addNode(dsg::layout::kPlaceLayer, id, a);
  return id;
}

TEST(DrivingFrontier, CountsTheDoorwayAndNotTheSpaceAboveTheFreeSlab) {
  const places::VoxelMap map = corridorMap();
  const FrontierBand band{0.0, 0.3, 1.2};
  // A doorway place: centre in the corridor, just inside the opening.
  const Eigen::Vector3d door(1.45, 0.15, 0.65);
  const std::size_t at_door = countFrontierVoxels(map, door, 0.4, band);
  EXPECT_EQ(at_door, reference(door, 0.4, band));
  EXPECT_GT(at_door, 10u);  // the opening's slab, -1 in y, within 0.4 m and in the band
  // The middle of the corridor, far from the doorway and the ends: nothing.
  const Eigen::Vector3d middle(3.0, 0.75, 0.65);
  EXPECT_EQ(countFrontierVoxels(map, middle, 0.6, band), 0u);
  EXPECT_EQ(reference(middle, 0.6, band), 0u);
  // Just under the top of the free slab (1.5 m): the unobserved voxels above have free
  // neighbours only below, and the band stops at 1.2 m anyway; with a band up to 2 m they
  // still do not count (sideways only).
  const Eigen::Vector3d high(3.0, 0.75, 1.35);
  EXPECT_EQ(countFrontierVoxels(map, high, 0.6, band), 0u);
  EXPECT_EQ(countFrontierVoxels(map, high, 0.6, {0.0, 0.3, 2.0}), 0u);
  // The band follows the floor: raised above the doorway's top, nothing is left.
  EXPECT_EQ(countFrontierVoxels(map, door, 0.4, {1.0, 0.6, 1.2}), 0u);
  // Spheres at random spots and radii against the reference.
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d c(0.2 * i + 0.03, 0.07 * (i % 15), 0.3 + 0.05 * (i % 7));
    const double r = 0.25 + 0.05 * (i % 9);
    EXPECT_EQ(countFrontierVoxels(map, c, r, band), reference(c, r, band)) << i;
  }
}

TEST(DrivingFrontier, FrontierPlacesKeepsThePlacesAtTheMinimumSortedById) {
  const places::VoxelMap map = corridorMap();
  dsg::SceneGraph graph;
  const dsg::NodeId middle = addPlace(graph, 1, {3.0, 0.75, 0.65}, 0.6);
  const dsg::NodeId door = addPlace(graph, 2, {1.45, 0.15, 0.65}, 0.4);
  const dsg::NodeId end = addPlace(graph, 3, {3.85, 0.75, 0.65}, 0.5);  // the end wall x = 40 is observed
  const FrontierBand band{0.0, 0.3, 1.2};
  const std::size_t n = countFrontierVoxels(map, {1.45, 0.15, 0.65}, 0.4, band);
  const auto found = frontierPlaces(graph, map, {end, door, middle}, band, 5);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, door);
  EXPECT_EQ(found[0].voxels, n);
  EXPECT_TRUE(frontierPlaces(graph, map, {door}, band, n + 1).empty());
  EXPECT_TRUE(frontierPlaces(graph, map, {middle, end}, band, 1).empty());
}

// The map's voxel frontier in the driving band is the corridor's free row beside the doorway
// (x in [10, 19), y = 0, centres 0.35-1.15 m high: 9 x 9 voxels); its one cluster attaches to
// the doorway place, whose sphere holds its centroid, and is looked at as the sphere about its
// voxels. A place farther than the attach distance takes no cluster.
TEST(DrivingFrontier, ClustersAttachToTheNearestPlaceLargestFirst) {
  const places::VoxelMap map = corridorMap();
  places::FrontierConfig config;
  config.min_height_m = 0.3;
  config.max_height_m = 1.2;
  const std::vector<GlobalIndex> voxels = places::extractAllFrontiers(map, config, 0.0);
  ASSERT_EQ(voxels.size(), 81u);
  for (const GlobalIndex& g : voxels) {
    EXPECT_EQ(g.y, 0);
    EXPECT_TRUE(g.x >= 10 && g.x < 19 && g.z >= 3 && g.z < 12) << g.x << " " << g.z;
  }
  dsg::SceneGraph graph;
  const dsg::NodeId middle = addPlace(graph, 1, {3.0, 0.75, 0.65}, 0.6);
  PlaceGraphPaths paths{PlaceGraphConfig{}};
  paths.update(graph);
  const places::GridGeometry& geometry = map.geometry();
  const auto whole = places::clusterFrontiers(voxels, geometry, 200, 5);
  ASSERT_EQ(whole.size(), 1u);
  // Only the middle place: its sphere is 1.55 - 0.6 = 0.95 m from the centroid (1.45, 0.05).
  auto targets = attachFrontierClusters(whole, paths, geometry, 2.0, 0.3);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].place, middle);
  EXPECT_TRUE(attachFrontierClusters(whole, paths, geometry, 0.9, 0.3).empty());
  // With the doorway place, the cluster is the doorway's: its centre, and the corner voxels
  // (0.4 m from it both ways) plus half a voxel as radius.
  const dsg::NodeId door = addPlace(graph, 2, {1.45, 0.15, 0.65}, 0.4);
  paths.update(graph);
  targets = attachFrontierClusters(whole, paths, geometry, 2.0, 0.3);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].place, door);
  EXPECT_EQ(targets[0].view.id, door);
  EXPECT_EQ(targets[0].voxels, whole[0].voxels);
  EXPECT_NEAR((targets[0].view.centre - Eigen::Vector3d(1.45, 0.05, 0.75)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(targets[0].view.radius_m, std::sqrt(0.32) + 0.05, 1e-9);
  // Split in pieces of at most 30 voxels: every piece attaches to the doorway, the largest is
  // kept, and a small cluster still gets the minimum view radius.
  const auto pieces = places::clusterFrontiers(voxels, geometry, 30, 1);
  ASSERT_GT(pieces.size(), 1u);
  std::size_t largest = 0;
  for (const auto& p : pieces) largest = std::max(largest, p.voxels.size());
  targets = attachFrontierClusters(pieces, paths, geometry, 2.0, 0.3);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].voxels.size(), largest);
  const places::FrontierCluster one = places::makeCluster({voxels[0]}, geometry);
  targets = attachFrontierClusters({one}, paths, geometry, 2.0, 0.3);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_DOUBLE_EQ(targets[0].view.radius_m, 0.3);
}

// A 6 x 6 m room of observed free space (0.1 m voxels, 1.5 m high) and a cluster of 5 x 5
// voxels in the plane y = 3.05 m, x 2.85-3.25 m, 0.55-0.95 m high, its centroid (3.05, 3.05,
// 0.75). `obstacle` adds occupied voxels up to 2 m: "wall", the row y = 25 (2.5-2.6 m) across
// the room; "shell", a box around the cluster (x 26 and 34, y 28 and 32); "box", a room
// about it (x 23 and 38, y 24 and 37, 0.55-0.75 m from the centroid) with a door in its wall
// y = 24 at x 28-32.
places::VoxelMap roomMap(const std::string& obstacle) {
  places::VoxelMap map;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        const bool in_shell_box = x >= 26 && x <= 34 && y >= 28 && y <= 32;
        const bool on_shell = in_shell_box && (x == 26 || x == 34 || y == 28 || y == 32);
        const bool in_box = x >= 23 && x <= 38 && y >= 24 && y <= 37;
        const bool on_box = in_box && (x == 23 || x == 38 || y == 24 || y == 37) &&
                            !(y == 24 && x >= 28 && x < 33);
        const bool occupied = (obstacle == "wall" && y == 25) ||
                              (obstacle == "shell" && on_shell) || (obstacle == "box" && on_box);
        if (!occupied && z >= 15) continue;
        places::OccupancyVoxel& v = map.occupancy().allocateVoxel(GlobalIndex(x, y, z));
        v.observed = true;
        v.log_odds = occupied ? 0.85f : -0.4f;
      }
  return map;
}

// The voxels x in [x_lo, x_hi), z in [z_lo, z_hi) of the row y.
std::vector<GlobalIndex> rowCluster(int y, int x_lo, int x_hi, int z_lo, int z_hi) {
  std::vector<GlobalIndex> out;
  for (int z = z_lo; z < z_hi; ++z)
    for (int x = x_lo; x < x_hi; ++x) out.emplace_back(x, y, z);
  return out;
}

std::vector<GlobalIndex> roomCluster() { return rowCluster(30, 28, 33, 5, 10); }

// Samples the cluster's target from a robot at (3.05, 0.5), below the cluster: the nearest
// sector is the one towards -y. One place covers the room (the sampler's free space).
struct RoomSight {
  // `free_space`: one place's sphere about (3.0, 3.0), or with "behind" only y 3.8-5.4 m (a
  // place beyond the box's far wall) and the attached place in the box's doorway.
  explicit RoomSight(const std::string& obstacle, const std::string& free_space = "room")
      : map(roomMap(obstacle)) {
    if (free_space == "behind") {
      addPlace(graph, 1, {3.05, 4.6, 0.75}, 0.8);
      addPlace(graph, 9, {3.05, 2.6, 0.75}, 0.3);  // the target's own place: not free space
    } else {
      addPlace(graph, 1, {3.0, 3.0, 0.75}, 2.9);
    }
    paths.update(graph);
  }
  std::optional<ViewpointSample> sample(int min_visible,
                                        std::optional<Eigen::Vector2d> place_xy = std::nullopt) {
    return observableViewpoint(sampler, target, roomCluster(), map, {3.05, 0.5}, 0.0,
                               std::numeric_limits<double>::infinity(), false,
                               ClusterSight{min_visible, 150}, place_xy);
  }
  std::size_t seen(const ViewpointSample& s) const {
    const CameraModel camera(sampler.config(), s.viewpoint.pose, 0.0, s.camera_pitch_rad);
    return visibleVoxels(map, camera, roomCluster()).size();
  }
  std::size_t sectorsUsed() const {
    const SectorState* st = sampler.findSectors(target.id);
    return st ? st->visited.size() + st->blacklisted.size() : 0;
  }
  places::VoxelMap map;
  dsg::SceneGraph graph;
  PlaceGraphPaths paths{PlaceGraphConfig{}};
  ViewpointSampler sampler{ViewpointConfig{}, &paths};
  ViewTarget target = ViewTarget::sphere(dsg::NodeSymbol(dsg::layout::kPlacePrefix, 9),
                                         {3.05, 3.05, 0.75}, 0.35);
};

TEST(DrivingFrontier, AClusterInTheOpenIsSeenFromTheNearestSector) {
  RoomSight room("");
  const auto s = room.sample(4);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(room.seen(*s), 25u);  // the whole sphere is in view and nothing occludes
  EXPECT_LT(s->viewpoint.pose.xy.y(), 3.05);  // on the robot's side
  EXPECT_EQ(room.sectorsUsed(), 0u);
}

TEST(DrivingFrontier, AClusterBehindAWallIsSeenOnlyFromItsSide) {
  RoomSight room("wall");
  const auto s = room.sample(4);
  ASSERT_TRUE(s.has_value());
  EXPECT_GE(room.seen(*s), 4u);
  EXPECT_GT(s->viewpoint.pose.xy.y(), 2.5);  // not behind the wall (y 2.5-2.6 m)
  EXPECT_GE(room.sectorsUsed(), 1u);  // the nearest sectors' viewpoints lie behind it
  // With no least count the nearest sector's viewpoint, behind the wall, is taken.
  RoomSight any("wall");
  const auto first = any.sample(0);
  ASSERT_TRUE(first.has_value());
  EXPECT_LT(first->viewpoint.pose.xy.y(), 2.5);
  EXPECT_EQ(any.seen(*first), 0u);
}

TEST(DrivingFrontier, AClusterInsideAShellHasNoViewpoint) {
  RoomSight room("shell");
  EXPECT_FALSE(room.sample(4).has_value());
  EXPECT_EQ(room.sectorsUsed(), static_cast<std::size_t>(ViewpointConfig{}.num_sectors));
  // Asking for one voxel fewer than a viewpoint sees still rejects: nothing is seen.
  RoomSight one("shell");
  EXPECT_FALSE(one.sample(1).has_value());
}

// A room behind its wall: every sector's viewpoint in free space lies beyond the far wall, so
// none sees the cluster; the attached place in the doorway, facing the cluster, sees the
// voxels within its vertical field of view (0.45 m ahead: the rows 0.15-0.45 m below the camera
// are under it) and is the viewpoint. Without it, or asking more than it sees, nothing.
TEST(DrivingFrontier, AClusterNoSectorSeesIsLookedAtFromItsPlace) {
  const Eigen::Vector2d door(3.05, 2.6);
  RoomSight room("box", "behind");
  const auto s = room.sample(4, door);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->sector, -1);
  EXPECT_TRUE(s->viewpoint.pose.xy.isApprox(door));
  EXPECT_NEAR(s->viewpoint.pose.yaw_rad, M_PI / 2, 1e-9);
  EXPECT_EQ(room.sectorsUsed(), static_cast<std::size_t>(ViewpointConfig{}.num_sectors));
  const std::size_t seen = room.seen(*s);
  EXPECT_GE(seen, 4u);
  EXPECT_LT(seen, 25u);
  RoomSight without("box", "behind");
  EXPECT_FALSE(without.sample(4).has_value());
  RoomSight more("box", "behind");
  EXPECT_FALSE(more.sample(static_cast<int>(seen) + 1, door).has_value());
}

// The corridor's ESDF: every free voxel observed, at the distance from its centre to the
// nearest wall voxel's centre (walls of the same height only: the corridor's are vertical).
places::Layer<places::EsdfVoxel> corridorEsdf(const places::GridGeometry& geometry) {
  places::Layer<places::EsdfVoxel> esdf(geometry);
  std::vector<Eigen::Vector2d> walls;
  for (int y = -1; y <= 15; ++y)
    for (int x = -1; x <= 40; ++x)
      if (inWall(x, y, 0)) walls.emplace_back((x + 0.5) * 0.1, (y + 0.5) * 0.1);
  for (int y = 0; y < 15; ++y)
    for (int x = 0; x < 40; ++x) {
      const Eigen::Vector2d c((x + 0.5) * 0.1, (y + 0.5) * 0.1);
      double d = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& w : walls) d = std::min(d, (w - c).norm());
      for (int z = 0; z < 15; ++z) {
        places::EsdfVoxel& v = esdf.allocateVoxel(GlobalIndex(x, y, z));
        v.observed = true;
        v.distance_m = static_cast<float>(d);
      }
    }
  return esdf;
}

// The doorway's frontier: the corridor's free voxels in front of it (y = 0, x 10-18), whose
// neighbour in the doorway (y = -1) is unobserved, in the driving band (z 3-11).
std::vector<GlobalIndex> doorwayCluster() { return rowCluster(0, 10, 19, 3, 12); }

// A room seen only through its door: the pose that looks into it stands at the doorway's
// cluster (centroid (1.45, 0.05)) facing the unobserved side (-y), set back into the corridor
// by the first step at which the robot fits; the jambs' centres are 0.51 m from the centroid.
TEST(DrivingFrontier, AnOpeningIsLookedIntoFromTheClusterFacingTheUnobservedSide) {
  const places::VoxelMap map = corridorMap();
  const places::Layer<places::EsdfVoxel> esdf = corridorEsdf(map.geometry());
  const Eigen::Vector2d from(1.45, 1.0);  // the attached place, in the corridor
  ClearanceConfig small;
  small.robot_radius_m = 0.2;
  auto pose = openingPose(doorwayCluster(), map, EsdfClearance(esdf, small), 0.0, from);
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(pose->xy.x(), 1.45, 1e-9);
  EXPECT_NEAR(pose->xy.y(), 0.05, 1e-9);
  EXPECT_NEAR(pose->yaw_rad, -M_PI / 2, 1e-9);
  // A robot of 0.55 m does not fit at the doorway: one step (0.25 m) back it does (0.58 m or
  // more from the jambs).
  ClearanceConfig wide = small;
  wide.robot_radius_m = 0.55;
  pose = openingPose(doorwayCluster(), map, EsdfClearance(esdf, wide), 0.0, from);
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(pose->xy.y(), 0.30, 1e-9);
  EXPECT_NEAR(pose->yaw_rad, -M_PI / 2, 1e-9);
  // Nowhere on the line is 0.9 m from every wall: 1.55 - y from the far wall, and at least
  // 0.9 m from the jambs takes y >= 0.70 m.
  ClearanceConfig huge = small;
  huge.robot_radius_m = 0.9;
  EXPECT_FALSE(openingPose(doorwayCluster(), map, EsdfClearance(esdf, huge), 0.0, from));
  // A shorter set-back limit gives up sooner.
  EXPECT_FALSE(openingPose(doorwayCluster(), map, EsdfClearance(esdf, wide), 0.0, from,
                           OpeningRule{0.25, 0.2}));
}

// A post on the line back from the doorway (the column x = 1.45 m, y 0-1.05 m, inside an
// obstacle): the pose is taken on the line towards the attached place instead, still facing
// the opening; 0.25 m along it the robot fits.
TEST(DrivingFrontier, AnOpeningBlockedBehindIsLookedIntoFromTheWayToItsPlace) {
  const places::VoxelMap map = corridorMap();
  places::Layer<places::EsdfVoxel> esdf = corridorEsdf(map.geometry());
  for (int y = 0; y <= 10; ++y)
    for (int z = 0; z < 15; ++z) esdf.allocateVoxel(GlobalIndex(14, y, z)).inside = true;
  const Eigen::Vector2d from(2.45, 1.05);
  const auto pose = openingPose(doorwayCluster(), map, EsdfClearance(esdf, ClearanceConfig{}),
                                0.0, from);
  ASSERT_TRUE(pose.has_value());
  const Eigen::Vector2d expected = Eigen::Vector2d(1.45, 0.05) + 0.25 * Eigen::Vector2d(1, 1).normalized();
  EXPECT_NEAR((pose->xy - expected).norm(), 0.0, 1e-9);
  EXPECT_NEAR(pose->yaw_rad, -M_PI / 2, 1e-9);
}

// Behind the doorway nothing is observed: the one ray straight through it crosses 30 unobserved
// voxels in 3 m (y -0.05 to -2.95 m). Along the corridor (+x) every voxel is observed free up to
// the end wall: nothing. The half-plane's 13 rays count more than the one, less than 13 x 30
// (the rays beside the doorway end at the wall y = -1).
TEST(DrivingFrontier, UnobservedBehindCountsWhatLiesBeyondTheOpening) {
  const places::VoxelMap map = corridorMap();
  const auto opening = openingOf(doorwayCluster(), map, {1.45, 1.0});
  ASSERT_TRUE(opening.has_value());
  EXPECT_NEAR((opening->centroid - Eigen::Vector2d(1.45, 0.05)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(opening->z_m, 0.75, 1e-9);
  EXPECT_EQ(unobservedBehind(*opening, map, BehindRule{1, 0.0, 3.0}), 30u);
  Opening along = *opening;
  along.direction = Eigen::Vector2d::UnitX();
  EXPECT_EQ(unobservedBehind(along, map, BehindRule{1, 0.0, 3.0}), 0u);
  const std::size_t fan = unobservedBehind(*opening, map);
  EXPECT_GT(fan, 30u);
  EXPECT_LT(fan, 13u * 30u);
}

// Voxels with no unobserved sideways neighbour give no opening's direction: the pose faces
// from the attached place to the cluster, at the cluster's centroid.
TEST(DrivingFrontier, AClusterWithoutAnUnobservedSideIsFacedFromItsPlace) {
  const places::VoxelMap map = corridorMap();
  const places::Layer<places::EsdfVoxel> esdf = corridorEsdf(map.geometry());
  const std::vector<GlobalIndex> inner{{30, 7, 5}, {31, 7, 5}, {32, 7, 5}};
  const auto pose = openingPose(inner, map, EsdfClearance(esdf, ClearanceConfig{}), 0.0,
                                Eigen::Vector2d(2.15, 0.75));
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(pose->xy.x(), 3.15, 1e-9);
  EXPECT_NEAR(pose->xy.y(), 0.75, 1e-9);
  EXPECT_NEAR(pose->yaw_rad, 0.0, 1e-9);
  EXPECT_FALSE(openingPose({}, map, EsdfClearance(esdf, ClearanceConfig{}), 0.0, {0.0, 0.0}));
}

// gain_per_cost: utility / (cost from the robot + offset). Viewpoint 1: 100 nats 9 m away
// (10 per metre with the 1 m offset); 2: 30 nats 2 m away (10, a tie: the lower index first);
// 3: 40 nats 1 m away (20). The legs between viewpoints do not count.
TEST(DrivingFrontier, GainPerCostOrdersByUtilityPerMetreFromTheRobot) {
  TspProblem problem;
  problem.cost = Eigen::MatrixXd::Constant(4, 4, 50.0);
  problem.cost(0, 1) = 9.0;
  problem.cost(0, 2) = 2.0;
  problem.cost(0, 3) = 1.0;
  problem.utility = {0.0, 100.0, 30.0, 40.0};
  EXPECT_EQ(gainPerCostOrder(problem, 1.0), (std::vector<std::size_t>{3, 1, 2}));
  // A larger offset favours utility: 100/19 > 40/11 > 30/12.
  EXPECT_EQ(gainPerCostOrder(problem, 10.0), (std::vector<std::size_t>{1, 3, 2}));
}

}  // namespace
}  // namespace dsgx::planner::detail
