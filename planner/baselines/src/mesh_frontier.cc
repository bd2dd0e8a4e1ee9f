#include "dsgx/baselines/mesh_frontier.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

namespace dsgx::baselines {

namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL) ^ static_cast<std::size_t>(k.y * 19349669LL) ^
           static_cast<std::size_t>(k.z * 83492791LL);
  }
};

CellKey cellOf(const Eigen::Vector3d& p, double cell) {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell)),
          static_cast<std::int64_t>(std::floor(p.y() / cell)),
          static_cast<std::int64_t>(std::floor(p.z() / cell))};
}

using Grid = std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash>;

template <class F>
void forNeighbours(const Grid& grid, const CellKey& c, F&& f) {
  for (std::int64_t dz = -1; dz <= 1; ++dz)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
        if (it == grid.end()) continue;
        for (const std::uint32_t i : it->second) f(i);
      }
}

}  // namespace

IndexedMesh weldVertices(const IndexedMesh& mesh, double epsilon_m) {
  IndexedMesh out;
  const double cell = std::max(epsilon_m, 1e-12);
  const double eps2 = epsilon_m * epsilon_m;
  Grid grid;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    const CellKey c = cellOf(p, cell);
    std::uint32_t found = UINT32_MAX;
    forNeighbours(grid, c, [&](std::uint32_t j) {
      if ((out.vertices[j] - p).squaredNorm() <= eps2 && j < found) found = j;
    });
    if (found == UINT32_MAX) {
      found = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(p);
      grid[c].push_back(found);
    }
    remap[i] = found;
  }
  for (const auto& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    out.triangles.push_back(w);
  }
  return out;
}

std::vector<std::uint32_t> boundaryVertices(const IndexedMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::uint32_t> out;
  for (const auto& [edge, count] : uses)
    if (count == 1) {
      out.push_back(edge.first);
      out.push_back(edge.second);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::vector<std::uint32_t>> euclideanClusters(const std::vector<Eigen::Vector3d>& points,
                                                          double tolerance_m, std::size_t min_points) {
  Grid grid;
  for (std::size_t i = 0; i < points.size(); ++i)
    grid[cellOf(points[i], tolerance_m)].push_back(static_cast<std::uint32_t>(i));
  const double tol2 = tolerance_m * tolerance_m;
  std::vector<bool> done(points.size(), false);
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (done[seed]) continue;
    done[seed] = true;
    std::vector<std::uint32_t> cluster{static_cast<std::uint32_t>(seed)};
    std::deque<std::uint32_t> queue{static_cast<std::uint32_t>(seed)};
    while (!queue.empty()) {
      const std::uint32_t i = queue.front();
      queue.pop_front();
      forNeighbours(grid, cellOf(points[i], tolerance_m), [&](std::uint32_t j) {
        if (done[j] || (points[j] - points[i]).squaredNorm() > tol2) return;
        done[j] = true;
        cluster.push_back(j);
        queue.push_back(j);
      });
    }
    if (cluster.size() < min_points) continue;
    std::sort(cluster.begin(), cluster.end());
    out.push_back(std::move(cluster));
  }
  return out;  // seeds ascend, so clusters are sorted by their first index
}

}  // namespace dsgx::baselines
