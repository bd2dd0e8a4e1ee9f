#pragma once
// Candidate viewpoints for DSG entities, by sectors (thesis Sec. 7.4.3, Figs. 7.8-7.9).
//
// The space around a target (a place's sphere, or an object's box through its enclosing
// sphere) is split into num_sectors equal angular sectors about the vertical through its
// centre; sector s spans bearings [s, s + 1) * 2 pi / k from +x. The sector nearest the robot is
// the one whose mid-bearing is angularly closest to the bearing target -> robot. In it, a
// bearing is drawn at random and the viewpoint is put at horizontal distance h from the centre,
// facing it, where h is the smallest distance at which the whole sphere lies in the camera
// frustum (both fields of view, the camera's height and pitch, min and max range).
// With the camera level with the centre and no pitch that is r / sin(vfov / 2) = 2.52 r for a
// 46.8 deg vertical FoV. h is capped by the sensor range and by the caller's cap (the room's
// extent); a capped viewpoint reports fully_in_view = false and the radius of the part of the
// sphere that is in view.
//
// Pitch: the camera tilts (builder::SimulatedAgent), so a viewpoint may also choose its pitch.
// For the targets that pitch_mode selects (objects by default: an object's box, or with `all`
// also a place high in a room, framed as a whole shows what sits above the driving pitch's
// view — wall lamps, upper cabinets, the tops of pipes; studio, seed 0: object coverage 0.55
// with the fixed pitch, 0.625 with objects only, 0.70 with all; but with `all`
// apartment_2bed's explorations stopped `unreachable` after 90-135 s in all three seeds, so
// `all` is not the default until that is understood), the pitch at
// distance h aims the optical axis at the centre, atan2(-dz, h) (positive down), clamped to
// [min_pitch_rad, max_pitch_rad]; then h is the smallest distance at which the sphere is in
// the frustum of that pitch (r / sin(vfov / 2) along the line of sight while unclamped), and
// the viewpoint carries the pitch. Other targets are seen at the fixed camera_pitch_rad.
// `needed` tilts for objects and for the places that the fixed pitch cannot frame within the
// cap (high in a room smaller than the ~8 m a level-ish camera needs to see 2.7 m): office_600,
// quick, 600 s: 14 rooms matched and 643 m³ observed, against 7 and 261 m³ with `objects`.
//
// Acceptance (traversability, Fig. 7.9A): the viewpoint must lie in observed free space, i.e.
// horizontally inside the sphere of some place other than the target, and (when an ESDF check
// is given) have the robot's clearance. After max_failures_per_sector rejected samples the
// sector is blacklisted for that target and the next nearest sector is tried.
//
// Passive visibility (Fig. 7.9B): when the robot visited a target's viewpoint and the target
// still has utility, nextSector marks the sector visited and samples in the next nearest sector
// that is neither visited nor blacklisted.
//
// Randomness is counter-based: a sample is a pure function of (seed, target id, sector,
// attempt), so results do not depend on the order in which targets are sampled.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/traversability.h"

namespace dsgx::planner {

struct ViewpointConfig {
  int num_sectors = 8;                 // k
  int max_failures_per_sector = 10;    // N rejected samples before a sector is blacklisted
  double horizontal_fov_deg = 60.0;    // render::CameraConfig default
  double vertical_fov_deg = 46.8;      // 640 x 480 at 60 deg horizontal
  double camera_height_m = 1.0;        // above the floor (agent config default)
  double camera_pitch_rad = 0.2;       // positive looks down (agent config default)
  std::string pitch_mode = "objects";  // targets that choose their pitch: fixed (none),
                                       // objects, needed (objects, and places the fixed
                                       // pitch cannot frame within the cap), all
  double min_pitch_rad = -0.6;         // chosen pitch range, positive down [rad]
  double max_pitch_rad = 0.6;
  double min_range_m = 0.1;            // sensor min range [m]
  double max_range_m = 10.0;           // sensor max range [m]: the whole sphere within it
  std::uint64_t seed = 1;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("num_sectors", num_sectors, "sectors around each target (k)", Range{1, 360});
    v.field("max_failures_per_sector", max_failures_per_sector,
            "rejected samples before a sector is blacklisted (N)", Range{1, 10000});
    v.field("horizontal_fov_deg", horizontal_fov_deg, "camera horizontal FoV [deg]",
            Range{1.0, 179.0});
    v.field("vertical_fov_deg", vertical_fov_deg, "camera vertical FoV [deg]", Range{1.0, 179.0});
    v.field("camera_height_m", camera_height_m, "camera height above the floor [m]",
            Range{0.0, 5.0});
    v.field("camera_pitch_rad", camera_pitch_rad, "camera pitch, positive down [rad]",
            Range{-1.5, 1.5});
    v.field("pitch_mode", pitch_mode, "targets whose viewpoint chooses the camera pitch",
            config::OneOf{{"fixed", "objects", "needed", "all"}});
    v.field("min_pitch_rad", min_pitch_rad, "lowest chosen pitch (looking up), positive down [rad]",
            Range{-1.5, 1.5});
    v.field("max_pitch_rad", max_pitch_rad, "highest chosen pitch, positive down [rad]",
            Range{-1.5, 1.5});
    v.field("min_range_m", min_range_m, "sensor min range [m]", Range{0.0, 100.0});
    v.field("max_range_m", max_range_m, "sensor max range [m]", Range{0.01, 1000.0});
    v.field("seed", seed, "seed of the sector sampling", Range{0, 1.8e19});
  }
};

// What to look at: a sphere (a place) or the sphere enclosing a box (an object).
struct ViewTarget {
  dsg::NodeId id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world [m]
  double radius_m = 0.0;
  double utility = 0.0;
  bool object = false;  // built from an object's box (pitch_mode "objects")

  static ViewTarget sphere(dsg::NodeId id, const Eigen::Vector3d& centre, double radius_m,
                           double utility = 0.0);
  // Box of edge lengths `dimensions_m` (any orientation): enclosing sphere = half the diagonal.
  static ViewTarget box(dsg::NodeId id, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& dimensions_m, double utility = 0.0);
};

// Geometry of viewing one sphere.
struct ViewGeometry {
  double required_distance_m = 0.0;  // smallest horizontal distance with the sphere in view; inf if none
  double distance_m = 0.0;           // the distance used: min(required, cap)
  bool fully_in_view = true;         // false when the cap bound (or no distance works)
  double in_view_radius_m = 0.0;     // radius of the concentric sphere in view at distance_m
  double pitch_rad = 0.0;            // camera pitch at distance_m, positive down
};

struct ViewpointSample {
  Viewpoint viewpoint;   // pose facing the target; target id and utility
  std::optional<double> camera_pitch_rad;  // the chosen pitch (positive down); nullopt = fixed
  int sector = 0;
  int attempts = 0;      // samples drawn in this sector until acceptance
  ViewGeometry geometry;
};

struct SectorState {
  std::set<int> blacklisted;
  std::set<int> visited;
  std::optional<int> last_sector;  // sector of the last returned sample
};

class ViewpointSampler {
 public:
  // `free_space` (required) answers "inside another place's sphere"; `clearance` (may be null)
  // adds the ESDF robot-clearance check. Both must outlive the sampler. Throws InputError (key
  // "viewpoints.<field>") on a bad config.
  ViewpointSampler(ViewpointConfig config, const PlaceGraphPaths* free_space,
                   const EsdfClearance* clearance = nullptr);

  // A viewpoint in the nearest usable sector, or nullopt when every sector is blacklisted or
  // visited. `max_distance_m` caps the view distance (e.g. the room's extent).
  std::optional<ViewpointSample> sample(const ViewTarget& target, const Eigen::Vector2d& robot_xy,
                                        double floor_z_m,
                                        double max_distance_m = std::numeric_limits<double>::infinity());
  // After a visit left utility: the last sector becomes visited, then sample() again.
  std::optional<ViewpointSample> nextSector(const ViewTarget& target, const Eigen::Vector2d& robot_xy,
                                            double floor_z_m,
                                            double max_distance_m = std::numeric_limits<double>::infinity());

  // The view distance for a sphere of `radius_m` whose centre is `dz_m` above the camera, at
  // the fixed camera_pitch_rad or (choose_pitch) at the pitch aimed at the centre.
  ViewGeometry viewGeometry(double radius_m, double dz_m, double max_distance_m,
                            bool choose_pitch = false) const;
  // The pitch a viewpoint at horizontal distance `h_m` uses (see the header comment).
  double pitchAt(double h_m, double dz_m, bool choose_pitch) const;
  // Whether `target`'s viewpoints choose their pitch (pitch_mode).
  bool choosesPitch(const ViewTarget& target) const;
  // Sectors in order of angular distance from the bearing target -> robot (ties: lower index).
  std::vector<int> sectorsByProximity(const Eigen::Vector2d& target_xy,
                                      const Eigen::Vector2d& robot_xy) const;
  // Nullptr when the target was never sampled.
  const SectorState* findSectors(dsg::NodeId target) const;
  // Forgets a target's sectors (e.g. when the entity changed a lot).
  void reset(dsg::NodeId target) { sectors_.erase(target); }
  const ViewpointConfig& config() const { return config_; }

 private:
  // The camera's angles, computed once (inViewRadius runs thousands of times per target).
  struct Trig {
    double sin_pitch = 0.0, cos_pitch = 1.0, sin_half_h = 0.0, sin_half_v = 0.0, cos_half_v = 1.0;
  };
  double inViewRadius(double h, double dz, const Trig& t) const;
  // Radius in view at distance h with the pitch pitchAt(h, dz, choose_pitch).
  double inViewRadiusAt(double h, double dz, bool choose_pitch) const;
  bool accept(const Eigen::Vector2d& xy, dsg::NodeId target, double floor_z_m) const;

  ViewpointConfig config_;
  Trig trig_;
  const PlaceGraphPaths* free_space_;
  const EsdfClearance* clearance_;
  std::map<dsg::NodeId, SectorState> sectors_;
};

}  // namespace dsgx::planner
