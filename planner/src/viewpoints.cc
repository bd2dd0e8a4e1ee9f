#include "dsgx/planner/viewpoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dsgx::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from (seed, target, sector, attempt).
double uniform(std::uint64_t seed, dsg::NodeId target, int sector, int attempt) {
  std::uint64_t h = splitmix(seed);
  h = splitmix(h ^ target);
  h = splitmix(h ^ static_cast<std::uint64_t>(sector));
  h = splitmix(h ^ static_cast<std::uint64_t>(attempt));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double angleDistance(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2.0 * M_PI);
  return d > M_PI ? 2.0 * M_PI - d : d;
}

}  // namespace

ViewTarget ViewTarget::sphere(dsg::NodeId id, const Eigen::Vector3d& centre, double radius_m,
                              double utility) {
  return {id, centre, radius_m, utility};
}

ViewTarget ViewTarget::box(dsg::NodeId id, const Eigen::Vector3d& centre,
                           const Eigen::Vector3d& dimensions_m, double utility) {
  return {id, centre, 0.5 * dimensions_m.norm(), utility, true};
}

ViewpointSampler::ViewpointSampler(ViewpointConfig config, const PlaceGraphPaths* free_space,
                                   const EsdfClearance* clearance)
    : config_(config), free_space_(free_space), clearance_(clearance) {
  config::validateConfig(config_, "viewpoints");
  if (!free_space_) throw InputError("viewpoints: the free-space (places) graph is required");
  if (config_.min_range_m >= config_.max_range_m)
    throw InputError("config key 'viewpoints.min_range_m': must be below viewpoints.max_range_m");
  if (config_.min_pitch_rad > config_.max_pitch_rad)
    throw InputError("config key 'viewpoints.min_pitch_rad': must not exceed viewpoints.max_pitch_rad");
  const double th = config_.camera_pitch_rad;
  const double a = 0.5 * config_.horizontal_fov_deg * M_PI / 180.0;
  const double b = 0.5 * config_.vertical_fov_deg * M_PI / 180.0;
  trig_ = {std::sin(th), std::cos(th), std::sin(a), std::sin(b), std::cos(b)};
}

// Radius of the largest sphere about the target centre that is wholly in view from horizontal
// distance h (camera facing the centre in yaw, pitched down by the pitch of `t`): the smallest
// signed distance from the centre to the four side planes, the near plane and the far sphere.
double ViewpointSampler::inViewRadius(double h, double dz, const Trig& t) const {
  const double forward = h * t.cos_pitch - dz * t.sin_pitch;  // along the optical axis
  const double up = h * t.sin_pitch + dz * t.cos_pitch;       // camera-frame vertical
  const double side = forward * t.sin_half_h;                 // lateral offset is zero
  const double vertical = forward * t.sin_half_v - std::abs(up) * t.cos_half_v;
  const double near = forward - config_.min_range_m;
  const double far = config_.max_range_m - std::hypot(h, dz);
  return std::min({side, vertical, near, far});
}

bool ViewpointSampler::choosesPitch(const ViewTarget& target) const {
  return config_.pitch_mode == "all" ||
         ((config_.pitch_mode == "objects" || config_.pitch_mode == "needed") && target.object);
}

double ViewpointSampler::pitchAt(double h, double dz, bool choose_pitch) const {
  if (!choose_pitch) return config_.camera_pitch_rad;
  return std::clamp(std::atan2(-dz, h), config_.min_pitch_rad, config_.max_pitch_rad);
}

double ViewpointSampler::inViewRadiusAt(double h, double dz, bool choose_pitch) const {
  if (!choose_pitch) return inViewRadius(h, dz, trig_);
  Trig t = trig_;
  const double pitch = pitchAt(h, dz, true);
  t.sin_pitch = std::sin(pitch);
  t.cos_pitch = std::cos(pitch);
  return inViewRadius(h, dz, t);
}

ViewGeometry ViewpointSampler::viewGeometry(double radius_m, double dz_m, double max_distance_m,
                                            bool choose_pitch) const {
  ViewGeometry g;
  const double h_max = config_.max_range_m;
  const double step = 0.005;
  double lo = 0.0, found = kInf;
  for (double h = 0.0; h <= h_max; h += step) {
    if (inViewRadiusAt(h, dz_m, choose_pitch) >= radius_m) {
      found = h;
      break;
    }
    lo = h;
  }
  if (found < kInf && found > 0.0) {  // refine the first crossing
    double hi = found;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (inViewRadiusAt(mid, dz_m, choose_pitch) >= radius_m ? hi : lo) = mid;
    }
    found = hi;
  }
  g.required_distance_m = found;
  // Cap: the caller's (room extent) and the range, beyond which the centre leaves the sensor.
  const double range_cap = std::sqrt(std::max(0.0, h_max * h_max - dz_m * dz_m));
  const double cap = std::min(max_distance_m, range_cap);
  if (found <= cap) {
    g.distance_m = found;
    g.fully_in_view = true;
  } else {
    // The best we can do within the cap: the distance in [0, cap] with the most in view.
    double best_h = cap, best_r = inViewRadiusAt(cap, dz_m, choose_pitch);
    for (double h = 0.0; h < cap; h += step) {
      const double r = inViewRadiusAt(h, dz_m, choose_pitch);
      if (r > best_r) {
        best_r = r;
        best_h = h;
      }
    }
    g.distance_m = best_h;
    g.fully_in_view = false;
  }
  g.pitch_rad = pitchAt(g.distance_m, dz_m, choose_pitch);
  g.in_view_radius_m = std::clamp(inViewRadiusAt(g.distance_m, dz_m, choose_pitch), 0.0, radius_m);
  return g;
}

std::vector<int> ViewpointSampler::sectorsByProximity(const Eigen::Vector2d& target_xy,
                                                      const Eigen::Vector2d& robot_xy) const {
  const Eigen::Vector2d d = robot_xy - target_xy;
  const double bearing = d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0;
  const int k = config_.num_sectors;
  const double width = 2.0 * M_PI / k;
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> dist(order.size());
  for (int s = 0; s < k; ++s) dist[static_cast<std::size_t>(s)] = angleDistance((s + 0.5) * width, bearing);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return dist[static_cast<std::size_t>(a)] < dist[static_cast<std::size_t>(b)] - 1e-12;
  });
  return order;
}

bool ViewpointSampler::accept(const Eigen::Vector2d& xy, dsg::NodeId target, double floor_z_m) const {
  if (!free_space_->inFreeSpace(xy, target)) return false;
  return !clearance_ || clearance_->isFree(xy, floor_z_m);
}

std::optional<ViewpointSample> ViewpointSampler::sample(const ViewTarget& target,
                                                        const Eigen::Vector2d& robot_xy,
                                                        double floor_z_m, double max_distance_m) {
  SectorState& state = sectors_[target.id];
  const Eigen::Vector2d c = target.centre.head<2>();
  const double dz = target.centre.z() - (floor_z_m + config_.camera_height_m);
  bool choose_pitch = choosesPitch(target);
  ViewGeometry geometry = viewGeometry(target.radius_m, dz, max_distance_m, choose_pitch);
  if (!choose_pitch && config_.pitch_mode == "needed" && !geometry.fully_in_view) {
    // The driving pitch cannot frame this place within the cap: tilt when that shows more.
    const ViewGeometry tilted = viewGeometry(target.radius_m, dz, max_distance_m, true);
    if (tilted.fully_in_view || tilted.in_view_radius_m > geometry.in_view_radius_m) {
      geometry = tilted;
      choose_pitch = true;
    }
  }
  const double width = 2.0 * M_PI / config_.num_sectors;
  for (int s : sectorsByProximity(c, robot_xy)) {
    if (state.blacklisted.count(s) || state.visited.count(s)) continue;
    for (int attempt = 0; attempt < config_.max_failures_per_sector; ++attempt) {
      const double phi = (s + uniform(config_.seed, target.id, s, attempt)) * width;
      const Eigen::Vector2d xy = c + geometry.distance_m * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      if (!accept(xy, target.id, floor_z_m)) continue;
      ViewpointSample out;
      out.viewpoint.pose.xy = xy;
      out.viewpoint.pose.yaw_rad = std::atan2(-std::sin(phi), -std::cos(phi));  // face the centre
      out.viewpoint.target = target.id;
      out.viewpoint.utility = target.utility;
      if (choose_pitch) out.camera_pitch_rad = geometry.pitch_rad;
      out.sector = s;
      out.attempts = attempt + 1;
      out.geometry = geometry;
      state.last_sector = s;
      return out;
    }
    state.blacklisted.insert(s);
  }
  return std::nullopt;
}

std::optional<ViewpointSample> ViewpointSampler::nextSector(const ViewTarget& target,
                                                            const Eigen::Vector2d& robot_xy,
                                                            double floor_z_m, double max_distance_m) {
  SectorState& state = sectors_[target.id];
  if (state.last_sector) state.visited.insert(*state.last_sector);
  return sample(target, robot_xy, floor_z_m, max_distance_m);
}

const SectorState* ViewpointSampler::findSectors(dsg::NodeId target) const {
  auto it = sectors_.find(target);
  return it == sectors_.end() ? nullptr : &it->second;
}

}  // namespace dsgx::planner
