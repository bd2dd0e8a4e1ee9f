#include "dsg_planner_frontier.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "dsgx/planner/visibility.h"

namespace dsgx::planner::detail {

namespace {

// Observed with p < 0.5 (log-odds below the prior).
bool observedFree(const places::VoxelMap& map, const places::GlobalIndex& g) {
  const places::OccupancyVoxel* v = map.occupancy().findVoxel(g);
  return v != nullptr && v->observed && v->log_odds < 0.0f;
}

bool unobserved(const places::VoxelMap& map, const places::GlobalIndex& g) {
  const places::OccupancyVoxel* v = map.occupancy().findVoxel(g);
  return v == nullptr || !v->observed;
}

}  // namespace

std::size_t countFrontierVoxels(const places::VoxelMap& map, const Eigen::Vector3d& centre,
                                double radius_m, const FrontierBand& band) {
  const places::GridGeometry& grid = map.geometry();
  const double z_lo = std::max(centre.z() - radius_m, band.floor_z_m + band.min_height_m);
  const double z_hi = std::min(centre.z() + radius_m, band.floor_z_m + band.max_height_m);
  if (z_lo > z_hi || radius_m <= 0.0) return 0;
  const places::GlobalIndex lo =
      grid.globalIndexOf({centre.x() - radius_m, centre.y() - radius_m, z_lo});
  const places::GlobalIndex hi =
      grid.globalIndexOf({centre.x() + radius_m, centre.y() + radius_m, z_hi});
  const double r2 = radius_m * radius_m;
  std::size_t count = 0;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const places::GlobalIndex g(x, y, z);
        const Eigen::Vector3d c = grid.centerOf(g);
        if (c.z() < z_lo || c.z() > z_hi || (c - centre).squaredNorm() > r2) continue;
        if (!unobserved(map, g)) continue;
        if (observedFree(map, {x + 1, y, z}) || observedFree(map, {x - 1, y, z}) ||
            observedFree(map, {x, y + 1, z}) || observedFree(map, {x, y - 1, z}))
          ++count;
      }
  return count;
}

std::vector<FrontierPlace> frontierPlaces(const dsg::SceneGraph& graph,
                                          const places::VoxelMap& map,
                                          const std::vector<dsg::NodeId>& ids,
                                          const FrontierBand& band, std::size_t min_voxels) {
  std::vector<FrontierPlace> out;
  for (const dsg::NodeId id : ids) {
    const dsg::Node* node = graph.findNode(id);
    const auto* place = node ? node->as<dsg::PlaceNodeAttributes>() : nullptr;
    if (place == nullptr) continue;
    const std::size_t n = countFrontierVoxels(map, place->position, place->distance, band);
    if (n >= min_voxels) out.push_back({id, n});
  }
  return out;
}

std::vector<FrontierClusterTarget> attachFrontierClusters(
    const std::vector<places::FrontierCluster>& clusters, const PlaceGraphPaths& paths,
    const places::GridGeometry& geometry, double max_gap_m, double min_radius_m) {
  std::map<dsg::NodeId, FrontierClusterTarget> by_place;
  for (const places::FrontierCluster& c : clusters) {
    const std::optional<dsg::NodeId> place = paths.attachWithin(c.centroid.head<2>(), max_gap_m);
    if (!place) continue;
    auto it = by_place.find(*place);
    if (it != by_place.end() && it->second.voxels.size() >= c.voxels.size()) continue;
    double radius = 0.0;
    for (const places::GlobalIndex& g : c.voxels)
      radius = std::max(radius, (geometry.centerOf(g) - c.centroid).norm());
    radius = std::max(min_radius_m, radius + 0.5 * geometry.voxel_size_m);
    FrontierClusterTarget t;
    t.place = *place;
    t.view = ViewTarget::sphere(*place, c.centroid, radius);
    t.voxels = c.voxels;
    by_place[*place] = std::move(t);
  }
  std::vector<FrontierClusterTarget> out;
  for (auto& [id, t] : by_place) out.push_back(std::move(t));
  return out;
}

std::optional<ViewpointSample> observableViewpoint(
    ViewpointSampler& sampler, const ViewTarget& target,
    const std::vector<places::GlobalIndex>& voxels, const places::VoxelMap& map,
    const Eigen::Vector2d& robot_xy, double floor_z_m, double max_distance_m, bool revisit,
    const ClusterSight& sight, const std::optional<Eigen::Vector2d>& place_xy) {
  const std::vector<places::GlobalIndex> scored = subsample(voxels, sight.max_scored_voxels);
  const std::size_t needed = static_cast<std::size_t>(sight.min_visible_voxels);
  std::optional<ViewpointSample> s =
      revisit ? sampler.nextSector(target, robot_xy, floor_z_m, max_distance_m)
              : sampler.sample(target, robot_xy, floor_z_m, max_distance_m);
  while (s && needed > 0) {
    const CameraModel camera(sampler.config(), s->viewpoint.pose, floor_z_m, s->camera_pitch_rad);
    if (visibleVoxels(map, camera, scored).size() >= needed) return s;
    s = sampler.nextSector(target, robot_xy, floor_z_m, max_distance_m);
  }
  if (s || !place_xy || needed == 0) return s;
  const Eigen::Vector2d to = target.centre.head<2>() - *place_xy;
  ViewpointSample at;
  at.viewpoint.pose = {*place_xy, std::atan2(to.y(), to.x())};
  at.viewpoint.target = target.id;
  at.viewpoint.utility = target.utility;
  at.sector = -1;  // no sector: the place itself
  const CameraModel camera(sampler.config(), at.viewpoint.pose, floor_z_m);
  if (visibleVoxels(map, camera, scored).size() >= needed) return at;
  return std::nullopt;
}

std::optional<Opening> openingOf(const std::vector<places::GlobalIndex>& voxels,
                                 const places::VoxelMap& map, const Eigen::Vector2d& from_xy) {
  if (voxels.empty()) return std::nullopt;
  const places::GridGeometry& grid = map.geometry();
  Opening out;
  out.direction = Eigen::Vector2d::Zero();  // the sum of the offsets to unobserved neighbours
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  constexpr int kSideways[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const places::GlobalIndex& g : voxels) {
    centroid += grid.centerOf(g);
    for (const auto& d : kSideways)
      if (unobserved(map, {g.x + d[0], g.y + d[1], g.z})) out.direction += Eigen::Vector2d(d[0], d[1]);
  }
  centroid /= static_cast<double>(voxels.size());
  out.centroid = centroid.head<2>();
  out.z_m = centroid.z();
  if (out.direction.norm() < 1e-9) out.direction = out.centroid - from_xy;
  if (out.direction.norm() < 1e-9) return std::nullopt;
  out.direction.normalize();
  return out;
}

std::optional<Pose2> openingPose(const std::vector<places::GlobalIndex>& voxels,
                                 const places::VoxelMap& map, const EsdfClearance& clearance,
                                 double floor_z_m, const Eigen::Vector2d& from_xy,
                                 const OpeningRule& rule) {
  const std::optional<Opening> opening = openingOf(voxels, map, from_xy);
  if (!opening) return std::nullopt;
  const Eigen::Vector2d& centroid = opening->centroid;
  const double yaw = std::atan2(opening->direction.y(), opening->direction.x());
  // Back from the opening first; then towards the attached place (the way the robot came, when
  // a door jamb stands behind the cluster).
  std::vector<Eigen::Vector2d> backs{-opening->direction};
  if ((from_xy - centroid).norm() > 1e-9) backs.push_back((from_xy - centroid).normalized());
  for (const Eigen::Vector2d& back : backs)
    for (double s = 0.0; s <= rule.max_setback_m + 1e-9; s += rule.step_m) {
      const Eigen::Vector2d xy = centroid + s * back;
      if (clearance.isFree(xy, floor_z_m)) return Pose2{xy, yaw};
    }
  return std::nullopt;
}

std::size_t unobservedBehind(const Opening& opening, const places::VoxelMap& map,
                             const BehindRule& rule) {
  const places::GridGeometry& grid = map.geometry();
  const double step = grid.voxel_size_m;
  const double mid = std::atan2(opening.direction.y(), opening.direction.x());
  std::size_t count = 0;
  for (int k = 0; k < rule.rays; ++k) {
    const double a = rule.rays == 1 ? mid
                                    : mid - rule.half_angle_rad +
                                          2.0 * rule.half_angle_rad * k / (rule.rays - 1);
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    std::optional<places::GlobalIndex> last;
    for (double s = step; s <= rule.max_distance_m + 1e-9; s += step) {
      const Eigen::Vector2d xy = opening.centroid + s * u;
      const places::GlobalIndex g = grid.globalIndexOf({xy.x(), xy.y(), opening.z_m});
      if (last && *last == g) continue;
      last = g;
      const places::OccupancyVoxel* v = map.occupancy().findVoxel(g);
      if (v == nullptr || !v->observed) {
        ++count;
      } else if (v->log_odds >= 0.0f) {
        break;  // a surface: what lies beyond is another room's
      }
    }
  }
  return count;
}

std::vector<std::size_t> gainPerCostOrder(const TspProblem& problem, double offset_m) {
  const std::size_t n = problem.utility.size() - 1;
  std::vector<double> gain(n + 1, 0.0);
  std::vector<std::size_t> order;
  for (std::size_t i = 1; i <= n; ++i) {
    gain[i] = problem.utility[i] / (problem.cost(0, i) + offset_m);
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&gain](std::size_t a, std::size_t b) { return gain[a] > gain[b]; });
  return order;
}

}  // namespace dsgx::planner::detail
