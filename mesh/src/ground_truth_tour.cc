#include "dsgx/mesh/ground_truth_tour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>

#include "dsgx/core/error.h"

namespace dsgx::mesh {
namespace {

struct Cell {
  int x = 0, y = 0;
};

std::optional<Cell> cellOf(const NavigableFootprint& fp, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(std::floor((p.x() - fp.origin.x()) / fp.resolution_m));
  const int y = static_cast<int>(std::floor((p.y() - fp.origin.y()) / fp.resolution_m));
  if (x < 0 || y < 0 || x >= fp.width || y >= fp.height) return std::nullopt;
  if (!fp.cells[static_cast<std::size_t>(y) * fp.width + x]) return std::nullopt;
  return Cell{x, y};
}

Eigen::Vector2d centreOf(const NavigableFootprint& fp, int x, int y) {
  return fp.origin + Eigen::Vector2d((x + 0.5) * fp.resolution_m, (y + 0.5) * fp.resolution_m);
}

// Dijkstra over 8-connected navigable cells from `from`; distances in cells.
std::vector<double> distancesFrom(const NavigableFootprint& fp, Cell from, std::vector<int>* parent) {
  const std::size_t n = fp.cells.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  if (parent) parent->assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const int start = from.y * fp.width + from.x;
  dist[start] = 0;
  q.push({0, start});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!q.empty()) {
    auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) continue;
    const int x = i % fp.width, y = i / fp.width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= fp.width || ny >= fp.height) continue;
      const int j = ny * fp.width + nx;
      if (!fp.cells[j]) continue;
      // Diagonal moves only when both side cells are free (no corner cutting).
      if (k >= 4 && (!fp.cells[y * fp.width + nx] || !fp.cells[ny * fp.width + x])) continue;
      const double nd = d + (k < 4 ? 1.0 : M_SQRT2);
      if (nd < dist[j]) {
        dist[j] = nd;
        if (parent) (*parent)[j] = i;
        q.push({nd, j});
      }
    }
  }
  return dist;
}

// The navigable cell of `room` nearest its polygon's vertex centroid.
std::optional<Eigen::Vector2d> roomViewpoint(const NavigableFootprint& fp, const GtRoom& room) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : room.polygon) c += p;
  c /= static_cast<double>(std::max<std::size_t>(1, room.polygon.size()));
  double best = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector2d> pick;
  for (int y = 0; y < fp.height; ++y)
    for (int x = 0; x < fp.width; ++x) {
      if (!fp.cells[static_cast<std::size_t>(y) * fp.width + x]) continue;
      const Eigen::Vector2d p = centreOf(fp, x, y);
      if (!pointInPolygon(room.polygon, p)) continue;
      const double d = (p - c).squaredNorm();
      if (d < best) {
        best = d;
        pick = p;
      }
    }
  return pick;
}

double angleDiff(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

class TourBuilder {
 public:
  TourBuilder(const TourConfig& c, TourPose start) : cfg_(c) { poses_.push_back(start); }
  const TourPose& last() const { return poses_.back(); }
  void turnTo(double yaw) { turnBy(angleDiff(yaw, last().yaw_rad)); }
  void turnBy(double angle, double tilt_up_rad = 0.0) {
    const double step = cfg_.turn_rate_rad_s / cfg_.frame_rate_hz;
    const int n = static_cast<int>(std::ceil(std::abs(angle) / step - 1e-9));
    const TourPose from = last();
    for (int i = 1; i <= n; ++i) push(from.xy, from.yaw_rad + angle * i / n, tilt_up_rad);
  }
  // The turn at a room's viewpoint: level, then (look_up_rad > 0) tilted up.
  void lookAround() {
    turnBy(cfg_.turn_in_place_rad);
    if (cfg_.look_up_rad > 0.0) turnBy(cfg_.turn_in_place_rad, cfg_.look_up_rad);
  }
  // The look at an object viewpoint: a sweep of object_look_rad centred on `yaw`, level, then
  // back tilted up (look_up_rad > 0).
  void lookAt(double yaw) {
    const double half = cfg_.object_look_rad / 2;
    turnTo(yaw - half);
    turnBy(cfg_.object_look_rad);
    if (cfg_.look_up_rad > 0.0) turnBy(-cfg_.object_look_rad, cfg_.look_up_rad);
  }
  void follow(const std::vector<Eigen::Vector2d>& path) {
    const double step = cfg_.speed_m_s / cfg_.frame_rate_hz;
    for (const auto& target : path) {
      const Eigen::Vector2d d = target - last().xy;
      const double len = d.norm();
      if (len < 1e-9) continue;
      turnTo(std::atan2(d.y(), d.x()));
      const int n = static_cast<int>(std::ceil(len / step - 1e-9));
      const Eigen::Vector2d from = last().xy;
      for (int i = 1; i <= n; ++i) push(from + d * (static_cast<double>(i) / n), last().yaw_rad);
    }
  }
  std::vector<TourPose> take() { return std::move(poses_); }

 private:
  void push(const Eigen::Vector2d& xy, double yaw, double tilt_up_rad = 0.0) {
    poses_.push_back({poses_.back().t_s + 1.0 / cfg_.frame_rate_hz, xy,
                      std::remainder(yaw, 2 * M_PI), tilt_up_rad});
  }
  TourConfig cfg_;
  std::vector<TourPose> poses_;
};

// Keeps the path's corners: drops cells that continue the previous step's direction.
std::vector<Eigen::Vector2d> simplify(const std::vector<Eigen::Vector2d>& path) {
  if (path.size() < 3) return path;
  std::vector<Eigen::Vector2d> out = {path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i] - path[i - 1], b = path[i + 1] - path[i];
    if ((a - b).norm() > 1e-9) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

// A place the tour stops at: a room's viewpoint (full turns) or an object's (a look at it).
struct Target {
  Eigen::Vector2d xy;
  std::optional<double> face_yaw_rad;  // set for an object viewpoint
};

// Whether the tour visits the room with this id.
bool visitsRoom(const GroundTruth& gt, int id, const TourConfig& config) {
  const GtRoom* room = gt.findRoom(id);
  return room && (room->counted || config.visit_uncounted_rooms);
}

// The navigable cell nearest `object` (horizontally, ties by cell index) within
// [object_view_min_m, object_view_max_m] from which it is visible; every other cell in x and y
// is tried (0.1 m at the usual 0.05 m resolution: enough for a viewpoint, a quarter the rays).
std::optional<Eigen::Vector2d> objectViewpoint(const NavigableFootprint& fp, const GtObject& object,
                                               const TourConfig& config, const ObjectVisibility& visible) {
  const Eigen::Vector2d c = object.centroid.head<2>();
  std::vector<std::pair<double, Eigen::Vector2d>> candidates;
  for (int y = 0; y < fp.height; y += 2)
    for (int x = 0; x < fp.width; x += 2) {
      if (!fp.cells[static_cast<std::size_t>(y) * fp.width + x]) continue;
      const Eigen::Vector2d p = centreOf(fp, x, y);
      const double d = (p - c).norm();
      if (d >= config.object_view_min_m && d <= config.object_view_max_m) candidates.push_back({d, p});
    }
  // Stable: equal distances keep the cells' row-major order.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [d, p] : candidates)
    if (visible(p, object)) return p;
  return std::nullopt;
}

// Object viewpoints for the GT objects of visited rooms that no room viewpoint sees, in the
// ground truth's order.
std::vector<Target> objectTargets(const GroundTruth& gt, const TourConfig& config,
                                  const std::vector<Target>& rooms, const ObjectVisibility& visible) {
  std::vector<Target> out;
  for (const auto& object : gt.objects) {
    if (object.room < 0 || !visitsRoom(gt, object.room, config)) continue;
    const bool seen = std::any_of(rooms.begin(), rooms.end(),
                                  [&](const Target& t) { return visible(t.xy, object); });
    if (seen) continue;
    if (auto p = objectViewpoint(gt.footprint, object, config, visible)) {
      const Eigen::Vector2d d = object.centroid.head<2>() - *p;
      out.push_back({*p, std::atan2(d.y(), d.x())});
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> footprintPath(const NavigableFootprint& fp, const Eigen::Vector2d& from,
                                           const Eigen::Vector2d& to) {
  const auto a = cellOf(fp, from), b = cellOf(fp, to);
  if (!a || !b) return {};
  std::vector<int> parent;
  const auto dist = distancesFrom(fp, *a, &parent);
  int i = b->y * fp.width + b->x;
  if (!std::isfinite(dist[i])) return {};
  std::vector<Eigen::Vector2d> path;
  for (; i >= 0; i = parent[i]) path.push_back(centreOf(fp, i % fp.width, i / fp.width));
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<TourPose> groundTruthTour(const GroundTruth& gt, const TourConfig& config,
                                      const ObjectVisibility& visible) {
  config::validateConfig(config, "tour");
  if (config.object_view_min_m > config.object_view_max_m)
    throw InputError("tour.object_view_min_m must not exceed tour.object_view_max_m");
  if (!gt.start) throw InputError("ground truth has no start pose: cannot plan a tour");
  if (gt.footprint.empty()) throw InputError("ground truth has no navigable footprint");
  const auto& fp = gt.footprint;
  // The start is a room viewpoint too (the tour turns there first).
  std::vector<Target> targets = {{gt.start->position.head<2>(), std::nullopt}};
  for (const auto& room : gt.rooms)
    if (room.counted || config.visit_uncounted_rooms)
      if (auto p = roomViewpoint(fp, room)) targets.push_back({*p, std::nullopt});
  if (visible && config.object_viewpoints) {
    const auto objects = objectTargets(gt, config, targets, visible);
    targets.insert(targets.end(), objects.begin(), objects.end());
  }
  targets.erase(targets.begin());  // the start: visited below
  TourBuilder tour(config, {0.0, gt.start->position.head<2>(), gt.start->yaw_rad});
  tour.lookAround();
  std::vector<bool> visited(targets.size(), false);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const auto here = cellOf(fp, tour.last().xy);
    if (!here) break;
    const auto dist = distancesFrom(fp, *here, nullptr);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < targets.size(); ++t) {
      if (visited[t]) continue;
      const auto c = cellOf(fp, targets[t].xy);
      const double d = c ? dist[c->y * fp.width + c->x] : std::numeric_limits<double>::infinity();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(t);
      }
    }
    if (best < 0) break;  // the rest are unreachable
    visited[best] = true;
    tour.follow(simplify(footprintPath(fp, tour.last().xy, targets[best].xy)));
    if (targets[best].face_yaw_rad) tour.lookAt(*targets[best].face_yaw_rad);
    else tour.lookAround();
  }
  return tour.take();
}

}  // namespace dsgx::mesh
