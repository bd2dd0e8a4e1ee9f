#include "dsgx/eval/observed_floor.h"

#include <algorithm>
#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"

namespace dsgx::eval {
namespace {

// A grid of cells over one room's polygon: `inside` marks the cells whose centre is in it.
struct RoomGrid {
  Eigen::Vector2d origin;
  double cell = 0.1;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> inside;
  std::vector<std::uint8_t> seen;

  Eigen::Vector2d centre(int x, int y) const {
    return origin + Eigen::Vector2d(x + 0.5, y + 0.5) * cell;
  }
};

RoomGrid makeGrid(const mesh::GtRoom& room, double cell) {
  RoomGrid g;
  g.cell = cell;
  Eigen::Vector2d lo = room.polygon.front(), hi = room.polygon.front();
  for (const auto& p : room.polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  g.origin = lo;
  g.width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)));
  g.height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)));
  g.inside.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  g.seen.assign(g.inside.size(), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      g.inside[static_cast<std::size_t>(y) * g.width + x] =
          mesh::pointInPolygon(room.polygon, g.centre(x, y)) ? 1 : 0;
  return g;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// Marks the cells of `g` whose centre the triangle's top-down projection covers (edges included).
void rasterise(RoomGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               const Eigen::Vector2d& c) {
  const double area = cross(a, b, c);
  if (std::abs(area) < 1e-12) return;  // vertical: covers no area from above
  const Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - g.origin.x()) / g.cell - 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - g.origin.y()) / g.cell - 0.5)));
  const int x1 = std::min(g.width - 1, static_cast<int>(std::ceil((hi.x() - g.origin.x()) / g.cell)));
  const int y1 = std::min(g.height - 1, static_cast<int>(std::ceil((hi.y() - g.origin.y()) / g.cell)));
  const double s = area > 0 ? 1.0 : -1.0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p = g.centre(x, y);
      if (s * cross(a, b, p) >= 0 && s * cross(b, c, p) >= 0 && s * cross(c, a, p) >= 0)
        g.seen[static_cast<std::size_t>(y) * g.width + x] = 1;
    }
}

bool faceIsFloor(const ObservedMesh& m, const std::array<std::uint32_t, 3>& f, mesh::ClassId floor) {
  int n = 0;
  for (auto v : f) n += m.classes[v] == floor.value;
  return n >= 2;
}

}  // namespace

double ObservedFloor::fraction(int room_id) const {
  const auto it = fraction_by_room.find(room_id);
  return it == fraction_by_room.end() ? 0.0 : it->second;
}

std::optional<ObservedMesh> observedMeshFromDsg(const dsg::SceneGraph& graph) {
  if (!graph.mesh() || graph.mesh()->faces.empty()) return std::nullopt;
  const dsg::DsgMesh& dm = *graph.mesh();
  ObservedMesh m;
  m.vertices = dm.points;
  const bool labelled = dm.labels.size() == dm.points.size();
  for (std::size_t i = 0; labelled && i < dm.labels.size(); ++i)
    m.classes.push_back(dm.labels[i] < mesh::classCount() ? static_cast<std::uint16_t>(dm.labels[i])
                                                          : ObservedMesh::kUnlabelled);
  for (const auto& f : dm.faces) {
    if (f[0] >= m.vertices.size() || f[1] >= m.vertices.size() || f[2] >= m.vertices.size())
      throw InputError("DSG mesh: a face refers to vertex beyond the " +
                       std::to_string(m.vertices.size()) + " points");
    m.faces.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                       static_cast<std::uint32_t>(f[2])});
  }
  return m;
}

ObservedFloor observeFloor(const ObservedMesh& m, const mesh::GroundTruth& gt, const EvalConfig& cfg) {
  config::validateConfig(cfg, "eval");
  const bool floor_only = cfg.observed_classes == "floor";
  if (floor_only && !m.empty() && m.classes.size() != m.vertices.size())
    throw InputError("config key 'eval.observed_classes': 'floor' needs a mesh with a class per vertex");
  const mesh::ClassId floor = mesh::classFromName("floor");
  ObservedFloor out;
  for (const auto& room : gt.rooms) {
    if (!room.counted || room.polygon.size() < 3) continue;
    RoomGrid g = makeGrid(room, cfg.floor_cell_m);
    const double z_lo = room.z_min_m - cfg.room_z_tolerance_m;
    const double z_hi = room.z_min_m + cfg.observed_max_height_m;
    for (const auto& f : m.faces) {
      if (f[0] >= m.vertices.size() || f[1] >= m.vertices.size() || f[2] >= m.vertices.size())
        throw InputError("observed mesh: a face refers to a vertex beyond the " +
                         std::to_string(m.vertices.size()) + " vertices");
      const Eigen::Vector3d& a = m.vertices[f[0]];
      const Eigen::Vector3d& b = m.vertices[f[1]];
      const Eigen::Vector3d& c = m.vertices[f[2]];
      const double z = (a.z() + b.z() + c.z()) / 3.0;
      if (z < z_lo || z > z_hi) continue;
      if (floor_only && !faceIsFloor(m, f, floor)) continue;
      rasterise(g, a.head<2>(), b.head<2>(), c.head<2>());
    }
    std::size_t inside = 0, seen = 0;
    for (std::size_t i = 0; i < g.inside.size(); ++i) {
      inside += g.inside[i];
      seen += g.inside[i] && g.seen[i];
    }
    out.fraction_by_room[room.id] = inside ? double(seen) / double(inside) : 0.0;
  }
  return out;
}

}  // namespace dsgx::eval
