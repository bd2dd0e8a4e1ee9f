#pragma once
// SSMI's frontiers: the semantic octree projected onto a 2D occupancy grid over the robot's
// height band, and frontier contours on it (OpenCV findContours), one goal per contour.
//
// Projection: every octree leaf overlapping the band [floor + min_height_m, floor +
// max_height_m] marks the grid cells under it occupied (p(occupied) > threshold) or free;
// occupied wins over free, and a cell no leaf covers is unknown. Grid resolution = the octree's.
// Frontier cells are free cells with an unknown 4-neighbour; each external contour of the
// frontier mask (8-connected, CHAIN_APPROX_NONE) with at least min_cells distinct cells is one
// frontier, its centroid the mean of those cells. A contour longer than max_cells is cut, in
// contour order, into near-equal pieces of at most max_cells (0: never): the frontiers of a
// room seen from its middle join into one ring whose centroid would be the room's middle
// (dsgx's addition; without it the studio yields one or two goals per decision).
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "dsgx/ssmi/semantic_octree.h"

namespace dsgx::ssmi {

enum GridCell : std::uint8_t { kUnknownCell = 0, kFreeCell = 1, kOccupiedCell = 2 };

// Row = y, column = x; cell (r, c) spans [origin + (c, r) * res, origin + (c + 1, r + 1) * res].
struct OccupancyGrid2D {
  cv::Mat cells;  // CV_8U of GridCell
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  double resolution_m = 0.1;

  Eigen::Vector2d cellCenter(int row, int col) const {
    return origin_m + resolution_m * Eigen::Vector2d(col + 0.5, row + 0.5);
  }
  // (row, col) of the cell containing xy, or nullopt outside the grid.
  std::optional<Eigen::Vector2i> findCell(const Eigen::Vector2d& xy) const;
  GridCell at(int row, int col) const { return static_cast<GridCell>(cells.at<std::uint8_t>(row, col)); }
};

OccupancyGrid2D projectOctree(const SemanticOctree& octree, double floor_z_m, double min_height_m,
                              double max_height_m);

struct Frontier {
  std::vector<Eigen::Vector2i> cells;  // (row, col), distinct, contour order
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();
};

// The frontier mask (CV_8U, 255 at frontier cells).
cv::Mat frontierMask(const OccupancyGrid2D& grid);
// Frontiers by decreasing size (ties by centroid x, then y).
std::vector<Frontier> findFrontiers(const OccupancyGrid2D& grid, int min_cells, int max_cells = 0);

}  // namespace dsgx::ssmi
