#include "dsgx/planner/navigator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <limits>

#include <fmt/format.h>

#include "dsgx/mesh/ground_truth.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "ompl_planner_2d.h"

namespace dsgx::planner {

namespace {

NavigationResult failure(NavigationStatus status, std::string message) {
  NavigationResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

// Drops interior points where the direction does not change (footprint cells on a line).
std::vector<Eigen::Vector2d> mergeCollinear(const std::vector<Eigen::Vector2d>& path) {
  if (path.size() < 3) return path;
  std::vector<Eigen::Vector2d> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i] - out.back(), b = path[i + 1] - path[i];
    if (std::abs(a.x() * b.y() - a.y() * b.x()) > 1e-9 || a.dot(b) < 0.0) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

}  // namespace

const char* toString(NavigationStatus status) {
  switch (status) {
    case NavigationStatus::kOk:
      return "ok";
    case NavigationStatus::kStartNotFree:
      return "start_not_free";
    case NavigationStatus::kGoalNotFree:
      return "goal_not_free";
    case NavigationStatus::kNoPlacePath:
      return "no_place_path";
    case NavigationStatus::kNoMotionPlan:
      return "no_motion_plan";
    case NavigationStatus::kNotTraversable:
      return "not_traversable";
    case NavigationStatus::kNoFootprintPath:
      return "no_footprint_path";
  }
  return "unknown";
}

double polylineLength(const std::vector<Eigen::Vector2d>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

Navigator::Navigator(NavigationConfig config, core::Timings* timings)
    : config_(std::move(config)), timings_(timings) {
  config::validateConfig(config_, "navigation");
}

NavigationResult Navigator::plan(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                 const NavigationMaps& maps) const {
  core::ScopedTimer timer(timings_, "planner/navigate");
  NavigationResult r = config_.mode == "ground_truth" ? planOnFootprint(from, to, maps)
                                                      : planOnMap(from, to, maps);
  if (r.ok()) r.length_m = polylineLength(r.waypoints);
  return r;
}

bool Navigator::onPlacesLayer(const std::vector<Eigen::Vector2d>& path,
                              const PlaceGraphPaths& places) const {
  for (std::size_t i = 0; i + 1 < path.size() || (i == 0 && path.size() == 1); ++i) {
    const Eigen::Vector2d a = path[i], b = path.size() == 1 ? path[i] : path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / config_.path_check_step_m)));
    for (int k = 0; k <= n; ++k)
      if (places.freeSpaceGap(a + (b - a) * (static_cast<double>(k) / n)) > config_.places_tolerance_m)
        return false;
  }
  return true;
}

NavigationResult Navigator::planOnFootprint(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                            const NavigationMaps& maps) const {
  if (!maps.ground_truth || maps.ground_truth->footprint.empty())
    return failure(NavigationStatus::kNoFootprintPath, "no ground-truth footprint given");
  std::vector<Eigen::Vector2d> cells = mesh::footprintPath(maps.ground_truth->footprint, from, to);
  if (cells.empty())
    return failure(NavigationStatus::kNoFootprintPath, "no path over the navigable footprint");
  NavigationResult r;
  r.status = NavigationStatus::kOk;
  r.waypoints.push_back(from);
  for (const Eigen::Vector2d& c : mergeCollinear(cells))
    if ((c - r.waypoints.back()).norm() > 1e-9) r.waypoints.push_back(c);
  if ((to - r.waypoints.back()).norm() > 1e-9) r.waypoints.push_back(to);
  r.message = "footprint path";
  return r;
}

std::optional<Eigen::Vector2d> Navigator::findEscape(
    const Eigen::Vector2d& from, const NavigationMaps& maps,
    const std::function<bool(const Eigen::Vector2d&)>& free) const {
  const EsdfClearance& clear = *maps.clearance;
  const double z = maps.floor_z_m;
  const double voxel = clear.voxelSizeM();
  const double need = clear.config().robot_radius_m + clear.config().margin_m;
  // At the start the column may touch a surface's band (0) but not be inside it.
  const double floor_m = std::max(0.0, std::min(clear.observedClearance(from, z), need)) - 0.5 * voxel;
  auto noCloser = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * voxel))));
    for (int i = 1; i <= n; ++i) {
      const double c = clear.observedClearance(a + (b - a) * (static_cast<double>(i) / n), z);
      if (c < floor_m) return false;  // never into an obstacle (-inf), never closer than now
    }
    return true;
  };
  constexpr int kDirections = 16;
  for (double r = voxel; r <= config_.start_escape_radius_m + 1e-9; r += voxel)
    for (int k = 0; k < kDirections; ++k) {  // nearest ring first, fixed order: deterministic
      const double a = 2.0 * M_PI * k / kDirections;
      const Eigen::Vector2d p = from + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (free(p) && noCloser(from, p)) return p;
    }
  return std::nullopt;
}

NavigationResult Navigator::planOnMap(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                      const NavigationMaps& maps) const {
  if (!maps.places || !maps.clearance)
    return failure(NavigationStatus::kNoPlacePath, "map mode needs the places graph and the ESDF");
  const EsdfClearance& clear = *maps.clearance;
  const double z = maps.floor_z_m;
  const double r0 = config_.start_unknown_free_radius_m;
  // Free for the robot: clear in the ESDF, or, near the start, not known to be blocked.
  PlaceGraphPaths& graph_paths = *maps.places;
  auto free = [&](const Eigen::Vector2d& xy) {
    if (clear.isFree(xy, z)) return true;
    if (!clear.isFreeOrUnknown(xy, z)) return false;
    return (xy - from).norm() <= r0 || (config_.unknown_free_in_places && graph_paths.inFreeSpace(xy));
  };
  auto segmentFree = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double step = 0.5 * clear.voxelSizeM();
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int i = 0; i <= n; ++i)
      if (!free(a + (b - a) * (static_cast<double>(i) / n))) return false;
    return true;
  };
  if (!free(from)) {
    const auto escape = findEscape(from, maps, free);
    if (!escape)
      return failure(NavigationStatus::kStartNotFree,
                     fmt::format("start is not clear in the ESDF and no clear point within {} m",
                                 config_.start_escape_radius_m));
    NavigationResult r = planOnMap(*escape, to, maps);
    if (!r.ok()) return r;
    r.length_m += (*escape - from).norm();
    r.waypoints.insert(r.waypoints.begin(), from);
    r.message = fmt::format("escape {:.2f} m to a clear start, then {}", (*escape - from).norm(),
                            r.message);
    return r;
  }
  if (!clear.isFree(to, z)) return failure(NavigationStatus::kGoalNotFree, "goal is not clear in the ESDF");
  PlaceGraphPaths& places = *maps.places;
  const auto pa = places.attach(from), pb = places.attach(to);
  if (!pa || !pb) return failure(NavigationStatus::kNoPlacePath, "an end attaches to no place");
  std::optional<PlacePath> corridor = places.aStar(*pa, *pb);
  if (!corridor) return failure(NavigationStatus::kNoPlacePath, "no path over the places graph");
  NavigationResult r;
  if (segmentFree(from, to)) {
    r.corridor = corridor->nodes;
    r.waypoints = {from, to};
    r.message = "straight segment";
  } else {
    // Lazy edge checks: a corridor whose blocked place edges OMPL cannot get around is planned
    // again without them (max_corridor_reroutes times).
    PlaceGraphPaths::EdgeSet blocked;
    for (int reroute = 0;; ++reroute) {
      if (reroute > 0) corridor = places.aStar(*pa, *pb, blocked);
      if (!corridor) {
        r.message += fmt::format("; no other corridor without the {} blocked place edges",
                                 blocked.size());
        return r;
      }
      r = planInCorridor(from, to, *corridor, maps, free, segmentFree);
      if (r.ok() || reroute >= config_.max_corridor_reroutes) break;
      const std::size_t known = blocked.size();
      for (std::size_t i = 0; i + 1 < corridor->nodes.size(); ++i) {
        const dsg::NodeId a = corridor->nodes[i], b = corridor->nodes[i + 1];
        if (!segmentFree(places.findPlace(a)->xy, places.findPlace(b)->xy))
          blocked.insert({std::min(a, b), std::max(a, b)});
      }
      if (blocked.size() == known) break;  // the corridor's edges are clear: nothing to avoid
    }
    if (!r.ok()) return r;
  }
  if (config_.check_places_layer && !onPlacesLayer(r.waypoints, places)) {
    NavigationResult f = failure(NavigationStatus::kNotTraversable, "the path leaves the places layer");
    f.corridor = r.corridor;
    return f;
  }
  r.status = NavigationStatus::kOk;
  return r;
}

NavigationResult Navigator::planInCorridor(
    const Eigen::Vector2d& from, const Eigen::Vector2d& to, const PlacePath& corridor,
    const NavigationMaps& maps, const std::function<bool(const Eigen::Vector2d&)>& free,
    const std::function<bool(const Eigen::Vector2d&, const Eigen::Vector2d&)>& segmentFree) const {
  const PlaceGraphPaths& places = *maps.places;
  NavigationResult r;
  r.corridor = corridor.nodes;
  std::vector<const PathPlace*> spheres;
  Eigen::Vector2d lo = from.cwiseMin(to), hi = from.cwiseMax(to);
  for (dsg::NodeId id : corridor.nodes) {
    const PathPlace* p = places.findPlace(id);
    spheres.push_back(p);
    const double reach = p->radius_m + config_.corridor_margin_m;
    lo = lo.cwiseMin(p->xy - Eigen::Vector2d::Constant(reach));
    hi = hi.cwiseMax(p->xy + Eigen::Vector2d::Constant(reach));
  }
  // The places corridor itself, shortcut greedily: place edges are observed-free straight
  // lines, so this is usually valid and much cheaper than sampling.
  std::vector<Eigen::Vector2d> pts{from};
  for (const PathPlace* p : spheres) pts.push_back(p->xy);
  pts.push_back(to);
  bool polyline_free = true;
  for (std::size_t i = 1; i < pts.size() && polyline_free; ++i)
    polyline_free = segmentFree(pts[i - 1], pts[i]);
  if (polyline_free) {
    r.waypoints = {pts.front()};
    std::size_t i = 0;
    while (i + 1 < pts.size()) {
      std::size_t j = pts.size() - 1;
      while (j > i + 1 && !segmentFree(pts[i], pts[j])) --j;
      r.waypoints.push_back(pts[j]);
      i = j;
    }
    r.status = NavigationStatus::kOk;
    r.message = "places corridor";
    return r;
  }
  auto inCorridor = [&](const Eigen::Vector2d& xy) {
    for (const PathPlace* p : spheres)
      if ((p->xy - xy).norm() <= p->radius_m + config_.corridor_margin_m) return true;
    return (xy - from).norm() <= config_.corridor_margin_m || (xy - to).norm() <= config_.corridor_margin_m;
  };
  core::ScopedTimer ompl_timer(timings_, "planner/navigate_ompl");
  detail::OmplQuery q;
  q.lo = lo;
  q.hi = hi;
  q.start = from;
  q.goal = to;
  q.valid = [&](const Eigen::Vector2d& xy) { return inCorridor(xy) && free(xy); };
  q.check_resolution_m = 0.5 * maps.clearance->voxelSizeM();
  q.range_m = config_.planner_range_m;
  q.max_iterations = static_cast<unsigned>(config_.planning_iterations);
  q.time_limit_s = config_.planning_time_s;
  q.simplify_steps = config_.simplify_steps;
  q.seed = static_cast<std::uint32_t>(config_.seed);
  auto path = detail::planOmpl2d(q);
  if (!path) {
    NavigationResult f = failure(
        NavigationStatus::kNoMotionPlan,
        fmt::format("OMPL found no path in the corridor of {} places from ({:.2f}, {:.2f}), "
                    "{:.2f} m clear, to ({:.2f}, {:.2f})",
                    spheres.size(), from.x(), from.y(),
                    maps.clearance->observedClearance(from, maps.floor_z_m), to.x(), to.y()));
    f.corridor = r.corridor;
    return f;
  }
  r.waypoints = std::move(*path);
  r.used_sampling = true;
  r.status = NavigationStatus::kOk;
  r.message = "corridor + RRT-Connect";
  return r;
}

}  // namespace dsgx::planner
