// The planner's driving-height frontier (planner/src/dsg_planner_frontier.h) on an analytic
// map: a corridor of observed free space closed by observed walls, with one doorway in a
// side wall beyond which nothing is observed, and unobserved space above the corridor's free
// slab. The count is checked against a scan of the analytic sets (not of the map): a voxel
// is a frontier voxel when it is neither free nor wall, a sideways neighbour is free, its
// centre is in the sphere and in the height band.
#include <gtest/gtest.h>

#include "dsg_planner_frontier.h"
#include "dsgx/dsg/dsgx_layout.h"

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
  auto addPlace = [&graph](std::uint64_t index, const Eigen::Vector3d& p, double r) {
    dsg::PlaceNodeAttributes a;
    a.position = p;
    a.distance = r;
    const dsg::NodeId id = dsg::NodeSymbol(dsg::layout::kPlacePrefix, index);
    graph.addNode(dsg::layout::kPlaceLayer, id, a);
    return id;
  };
  const dsg::NodeId middle = addPlace(1, {3.0, 0.75, 0.65}, 0.6);
  const dsg::NodeId door = addPlace(2, {1.45, 0.15, 0.65}, 0.4);
  const dsg::NodeId end = addPlace(3, {3.85, 0.75, 0.65}, 0.5);  // the end wall x = 40 is observed
  const FrontierBand band{0.0, 0.3, 1.2};
  const std::size_t n = countFrontierVoxels(map, {1.45, 0.15, 0.65}, 0.4, band);
  const auto found = frontierPlaces(graph, map, {end, door, middle}, band, 5);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, door);
  EXPECT_EQ(found[0].voxels, n);
  EXPECT_TRUE(frontierPlaces(graph, map, {door}, band, n + 1).empty());
  EXPECT_TRUE(frontierPlaces(graph, map, {middle, end}, band, 1).empty());
}

}  // namespace
}  // namespace dsgx::planner::detail
