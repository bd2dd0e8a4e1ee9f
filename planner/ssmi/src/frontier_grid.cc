#include "dsgx/ssmi/frontier_grid.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace dsgx::ssmi {

std::optional<Eigen::Vector2i> OccupancyGrid2D::findCell(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d g = (xy - origin_m) / resolution_m;
  const int col = static_cast<int>(std::floor(g.x()));
  const int row = static_cast<int>(std::floor(g.y()));
  if (row < 0 || col < 0 || row >= cells.rows || col >= cells.cols) return std::nullopt;
  return Eigen::Vector2i(row, col);
}

OccupancyGrid2D projectOctree(const SemanticOctree& octree, double floor_z_m, double min_height_m,
                              double max_height_m) {
  OccupancyGrid2D grid;
  grid.resolution_m = octree.config().resolution_m;
  const auto b = octree.bounds();
  if (!b) {
    grid.cells = cv::Mat::zeros(1, 1, CV_8U);
    return grid;
  }
  const double res = grid.resolution_m;
  // Leaf bounds are multiples of the resolution up to float rounding.
  grid.origin_m = ((b->first.head<2>() / res).array() + 1e-4).floor().matrix() * res;
  const Eigen::Vector2d extent = b->second.head<2>() - grid.origin_m;
  const int cols = std::max(1, static_cast<int>(std::ceil(extent.x() / res - 1e-4)));
  const int rows = std::max(1, static_cast<int>(std::ceil(extent.y() / res - 1e-4)));
  grid.cells = cv::Mat::zeros(rows, cols, CV_8U);
  const double z0 = floor_z_m + min_height_m, z1 = floor_z_m + max_height_m;
  const double threshold = 1.0 / (1.0 + std::exp(-octree.model().occupied_threshold_log_odds));
  const Eigen::Vector3d lo(b->first.x(), b->first.y(), z0), hi(b->second.x(), b->second.y(), z1);
  octree.forEachLeaf(lo, hi, [&](const LeafBox& leaf) {
    if (leaf.max.z() <= z0 || leaf.min.z() >= z1) return;
    const bool occupied = leaf.occupancy_probability > threshold;
    const int c0 = std::max(0, static_cast<int>(std::floor((leaf.min.x() - grid.origin_m.x()) / res + 1e-6)));
    const int r0 = std::max(0, static_cast<int>(std::floor((leaf.min.y() - grid.origin_m.y()) / res + 1e-6)));
    const int c1 = std::min(cols, static_cast<int>(std::ceil((leaf.max.x() - grid.origin_m.x()) / res - 1e-6)));
    const int r1 = std::min(rows, static_cast<int>(std::ceil((leaf.max.y() - grid.origin_m.y()) / res - 1e-6)));
    for (int r = r0; r < r1; ++r)
      for (int c = c0; c < c1; ++c) {
        std::uint8_t& cell = grid.cells.at<std::uint8_t>(r, c);
        if (occupied)
          cell = kOccupiedCell;
        else if (cell == kUnknownCell)
          cell = kFreeCell;
      }
  });
  return grid;
}

cv::Mat frontierMask(const OccupancyGrid2D& grid) {
  const cv::Mat& g = grid.cells;
  cv::Mat mask = cv::Mat::zeros(g.size(), CV_8U);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if (g.at<std::uint8_t>(r, c) != kFreeCell) continue;
      // Outside the grid counts as unknown: nothing was observed there.
      const bool unknown_next = r == 0 || c == 0 || r + 1 == g.rows || c + 1 == g.cols ||
                                g.at<std::uint8_t>(r - 1, c) == kUnknownCell ||
                                g.at<std::uint8_t>(r + 1, c) == kUnknownCell ||
                                g.at<std::uint8_t>(r, c - 1) == kUnknownCell ||
                                g.at<std::uint8_t>(r, c + 1) == kUnknownCell;
      if (unknown_next) mask.at<std::uint8_t>(r, c) = 255;
    }
  return mask;
}

std::vector<Frontier> findFrontiers(const OccupancyGrid2D& grid, int min_cells, int max_cells) {
  cv::Mat mask = frontierMask(grid);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Frontier> out;
  for (const auto& contour : contours) {
    std::vector<Eigen::Vector2i> cells;
    std::set<std::pair<int, int>> seen;
    for (const cv::Point& p : contour)
      if (seen.insert({p.y, p.x}).second) cells.emplace_back(p.y, p.x);
    const int n = static_cast<int>(cells.size());
    if (n < min_cells) continue;
    const int pieces = max_cells > 0 ? (n + max_cells - 1) / max_cells : 1;
    for (int k = 0; k < pieces; ++k) {
      Frontier f;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int i = k * n / pieces; i < (k + 1) * n / pieces; ++i) {
        f.cells.push_back(cells[i]);
        sum += grid.cellCenter(cells[i].x(), cells[i].y());
      }
      f.centroid_m = sum / static_cast<double>(f.cells.size());
      out.push_back(std::move(f));
    }
  }
  std::sort(out.begin(), out.end(), [](const Frontier& a, const Frontier& b) {
    if (a.cells.size() != b.cells.size()) return a.cells.size() > b.cells.size();
    if (a.centroid_m.x() != b.centroid_m.x()) return a.centroid_m.x() < b.centroid_m.x();
    return a.centroid_m.y() < b.centroid_m.y();
  });
  return out;
}

}  // namespace dsgx::ssmi
