#include "place_fixtures.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::rooms::test {

dsg::NodeId addPlace(dsg::SceneGraph& graph, std::uint64_t index, const Eigen::Vector3d& position,
                     double distance_m) {
  dsg::PlaceNodeAttributes attrs;
  attrs.position = position;
  attrs.distance = distance_m;
  const dsg::NodeId id = dsg::NodeSymbol(dsg::layout::kPlacePrefix, index);
  graph.addNode(dsg::layout::kPlaceLayer, id, std::move(attrs));
  return id;
}

void connectPlaces(dsg::SceneGraph& graph, dsg::NodeId a, dsg::NodeId b) {
  dsg::EdgeAttributes e;
  e.weighted = true;
  e.weight = std::min(graph.getNode(a).as<dsg::PlaceNodeAttributes>()->distance,
                      graph.getNode(b).as<dsg::PlaceNodeAttributes>()->distance);
  graph.addEdge(a, b, e);
}

std::vector<dsg::NodeId> addBoxPlaces(dsg::SceneGraph& graph, const Box& box, double spacing_m,
                                      double margin_m, std::uint64_t first_index) {
  const int nx = static_cast<int>(std::floor((box.x1 - box.x0 - 2 * margin_m) / spacing_m + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor((box.y1 - box.y0 - 2 * margin_m) / spacing_m + 1e-9)) + 1;
  std::vector<dsg::NodeId> ids;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const Eigen::Vector2d p(box.x0 + margin_m + ix * spacing_m, box.y0 + margin_m + iy * spacing_m);
      ids.push_back(addPlace(graph, first_index + ids.size(), {p.x(), p.y(), 1.0}, box.clearance(p)));
    }
  auto at = [&](int ix, int iy) { return ids[static_cast<std::size_t>(iy * nx + ix)]; };
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      if (ix + 1 < nx) connectPlaces(graph, at(ix, iy), at(ix + 1, iy));
      if (iy + 1 < ny) connectPlaces(graph, at(ix, iy), at(ix, iy + 1));
      if (ix + 1 < nx && iy + 1 < ny) connectPlaces(graph, at(ix, iy), at(ix + 1, iy + 1));
      if (ix > 0 && iy + 1 < ny) connectPlaces(graph, at(ix, iy), at(ix - 1, iy + 1));
    }
  return ids;
}

FootprintPlaces placesFromFootprint(const mesh::NavigableFootprint& footprint,
                                    double robot_radius_m, double spacing_m, double z_m) {
  const double res = footprint.resolution_m;
  cv::Mat mask(footprint.height, footprint.width, CV_8U);
  for (int y = 0; y < footprint.height; ++y)
    for (int x = 0; x < footprint.width; ++x)
      mask.at<std::uint8_t>(y, x) =
          footprint.cells[static_cast<std::size_t>(y) * footprint.width + x] ? 255 : 0;
  // Pad by one blocked cell so that the grid's border counts as an obstacle.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat dist;
  cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  auto clearance = [&](int x, int y) {
    // Distance from the cell centre to the nearest blocked cell centre, minus half a cell for
    // that cell's extent, plus the robot radius the footprint was eroded by.
    return (static_cast<double>(dist.at<float>(y + 1, x + 1)) - 0.5) * res + robot_radius_m;
  };
  auto navigable = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < footprint.width && y < footprint.height &&
           mask.at<std::uint8_t>(y, x) != 0;
  };

  FootprintPlaces out;
  const int step = std::max(1, static_cast<int>(std::lround(spacing_m / res)));
  std::map<std::pair<int, int>, dsg::NodeId> lattice;  // (i, j) lattice coordinates
  for (int j = 0; j * step < footprint.height; ++j)
    for (int i = 0; i * step < footprint.width; ++i) {
      const int x = i * step + step / 2, y = j * step + step / 2;
      if (!navigable(x, y)) continue;
      const Eigen::Vector3d p(footprint.origin.x() + (x + 0.5) * res,
                              footprint.origin.y() + (y + 0.5) * res, z_m);
      lattice[{i, j}] = addPlace(out.graph, out.num_places++, p, clearance(x, y));
    }
  // Edge when every cell along the straight segment is navigable; weight = min clearance.
  for (const auto& [ij, id] : lattice) {
    const auto [i, j] = ij;
    for (const auto& [di, dj] : {std::pair{1, 0}, {0, 1}, {1, 1}, {-1, 1}}) {
      auto it = lattice.find({i + di, j + dj});
      if (it == lattice.end()) continue;
      const int x0 = i * step + step / 2, y0 = j * step + step / 2;
      const int n = 2 * step;
      double weight = clearance(x0, y0);
      bool clear = true;
      for (int k = 1; k <= n && clear; ++k) {
        const int x = x0 + static_cast<int>(std::lround(static_cast<double>(di * step * k) / n));
        const int y = y0 + static_cast<int>(std::lround(static_cast<double>(dj * step * k) / n));
        clear = navigable(x, y);
        if (clear) weight = std::min(weight, clearance(x, y));
      }
      if (!clear) continue;
      dsg::EdgeAttributes e;
      e.weighted = true;
      e.weight = weight;
      out.graph.addEdge(id, it->second, e);
      ++out.num_edges;
    }
  }
  return out;
}

}  // namespace dsgx::rooms::test
