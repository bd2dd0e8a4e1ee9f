// Frontiers on the 2D projection of an analytic half-observed room: a 4 m x 3 m room whose
// western half (x < 2 m) was observed free between walls; the frontier is the column of free
// cells at x = 1.95 m, one contour with its centroid at the room's middle.
#include <gtest/gtest.h>

#include "dsgx/ssmi/frontier_grid.h"

namespace dsgx::ssmi {
namespace {

SemanticOctree halfObservedRoom() {
  SemanticOctree tree({});
  const double r = 0.1;
  for (int i = -1; i < 20; ++i)      // x in [-0.1, 2.0)
    for (int j = 0; j < 30; ++j)     // y in [0, 3.0)
      for (int k = 3; k < 12; ++k) { // z in [0.3, 1.2)
        const Eigen::Vector3d p((i + 0.5) * r, (j + 0.5) * r, (k + 0.5) * r);
        const bool wall = i < 0 || j == 0 || j == 29;
        tree.updateCell(p, wall ? std::optional<std::uint16_t>(0) : std::nullopt);
      }
  return tree;
}

TEST(FrontierGrid, ProjectsTheBandAndFindsTheOpenSide) {
  const SemanticOctree tree = halfObservedRoom();
  const OccupancyGrid2D grid = projectOctree(tree, 0.0, 0.3, 1.2);
  ASSERT_EQ(grid.cells.cols, 21);
  ASSERT_EQ(grid.cells.rows, 30);
  EXPECT_NEAR(grid.origin_m.x(), -0.1, 1e-9);
  const auto cell = grid.findCell({1.05, 1.55});
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(*cell, Eigen::Vector2i(15, 11));
  EXPECT_EQ(grid.at(15, 11), kFreeCell);
  EXPECT_EQ(grid.at(0, 5), kOccupiedCell);
  EXPECT_EQ(grid.at(10, 0), kOccupiedCell);
  const std::vector<Frontier> frontiers = findFrontiers(grid, 5);
  ASSERT_EQ(frontiers.size(), 1u);
  EXPECT_EQ(frontiers[0].cells.size(), 28u);  // y cells 1..28 at x = 1.95
  EXPECT_NEAR(frontiers[0].centroid_m.x(), 1.95, 1e-6);
  EXPECT_NEAR(frontiers[0].centroid_m.y(), 1.5, 1e-6);
}

TEST(FrontierGrid, LongContoursAreCutInContourOrder) {
  const OccupancyGrid2D grid = projectOctree(halfObservedRoom(), 0.0, 0.3, 1.2);
  const std::vector<Frontier> pieces = findFrontiers(grid, 5, 10);
  ASSERT_EQ(pieces.size(), 3u);  // 28 cells: 9 + 9 + 10
  std::size_t total = 0;
  double lo = 10, hi = -10;
  for (const Frontier& f : pieces) {
    total += f.cells.size();
    EXPECT_NEAR(f.centroid_m.x(), 1.95, 1e-6);
    lo = std::min(lo, f.centroid_m.y());
    hi = std::max(hi, f.centroid_m.y());
  }
  EXPECT_EQ(total, 28u);
  EXPECT_NEAR(lo, 0.55, 0.11);  // the pieces spread along the open side
  EXPECT_NEAR(hi, 2.45, 0.11);
}

TEST(FrontierGrid, AClosedRoomHasNoFrontier) {
  SemanticOctree tree = halfObservedRoom();
  for (int j = 0; j < 30; ++j)
    for (int k = 3; k < 12; ++k) tree.updateCell({2.05, (j + 0.5) * 0.1, (k + 0.5) * 0.1}, std::uint16_t{0});
  const OccupancyGrid2D grid = projectOctree(tree, 0.0, 0.3, 1.2);
  EXPECT_TRUE(findFrontiers(grid, 1).empty());
}

TEST(FrontierGrid, TheBandIgnoresTheFloorAndTheCeiling) {
  SemanticOctree tree = halfObservedRoom();
  // An unobserved band at another height sees nothing.
  const OccupancyGrid2D grid = projectOctree(tree, 2.0, 0.3, 1.2);
  for (int r = 0; r < grid.cells.rows; ++r)
    for (int c = 0; c < grid.cells.cols; ++c) ASSERT_EQ(grid.at(r, c), kUnknownCell);
}

}  // namespace
}  // namespace dsgx::ssmi
