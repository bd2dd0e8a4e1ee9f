#pragma once
// An exhaustive tour of a scene from its ground truth: visit every room the robot can reach
// (counted or not: a store room or a terrace holds objects too), turning in place at each,
// along shortest paths over the navigable footprint; optionally a second turn at each room
// with the camera tilted up (wall lamps, upper cabinets, pendant lamps are above a level
// camera's view from the middle of a room). It is the trajectory of the reference
// ("exhaustive") mapping run, and a fixed trajectory for benchmarks.
//
// Object viewpoints (optional, given an ObjectVisibility built from the scene's geometry): a GT
// object inside a room that no room viewpoint sees (a chair behind a table from the room's
// centre, a lamp in an alcove round a corner) gets a viewpoint of its own: the navigable cell
// nearest it, at least object_view_min_m away (the object fits in the frame), from which it is
// seen; the tour faces it there and sweeps object_look_rad level and tilted up. Objects seen
// from no cell within object_view_max_m (inside a cabinet, outside the windows) get none.
#include <functional>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::mesh {

struct TourConfig {
  double speed_m_s = 1.0;           // robot speed along paths
  double turn_rate_rad_s = 1.5;     // turning speed in place
  double frame_rate_hz = 5.0;       // one pose per frame
  double turn_in_place_rad = 6.2832;  // full turn at each room's viewpoint
  // After the level turn, a second turn of turn_in_place_rad with the camera tilted up by this
  // angle (TourPose::tilt_up_rad); 0 = no second turn.
  double look_up_rad = 0.5;
  bool visit_uncounted_rooms = true;  // rooms the ground truth does not count are visited too
  bool object_viewpoints = true;      // a viewpoint for each GT object no room viewpoint sees
  double object_view_min_m = 0.8;     // an object viewpoint's least distance to the object
  double object_view_max_m = 3.0;     // and its largest (horizontal, to the GT centroid)
  double object_look_rad = 1.0;       // yaw sweep centred on the object, level then tilted up
  // A viewpoint sees an object only this near (the map integrates to 5 m, but far surfaces
  // leave few voxels, each needing two fused labels); ObjectVisibility's range.
  double object_seen_range_m = 4.0;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("speed_m_s", speed_m_s, "speed along paths", Range{0.01, 5.0});
    v.field("turn_rate_rad_s", turn_rate_rad_s, "turn speed", Range{0.01, 10.0});
    v.field("frame_rate_hz", frame_rate_hz, "poses per second", Range{0.1, 100.0});
    v.field("turn_in_place_rad", turn_in_place_rad, "turn at each room", Range{0.0, 20.0});
    v.field("look_up_rad", look_up_rad, "camera tilt of a second turn at each room (0 = none)",
            Range{0.0, 1.5});
    v.field("visit_uncounted_rooms", visit_uncounted_rooms, "visit rooms the GT does not count");
    v.field("object_viewpoints", object_viewpoints, "a viewpoint for each object no room viewpoint sees");
    v.field("object_view_min_m", object_view_min_m, "least distance of an object viewpoint", Range{0.0, 10.0});
    v.field("object_view_max_m", object_view_max_m, "largest distance of an object viewpoint", Range{0.1, 20.0});
    v.field("object_look_rad", object_look_rad, "yaw sweep centred on the object", Range{0.0, 6.3});
    v.field("object_seen_range_m", object_seen_range_m, "farthest distance at which a viewpoint sees an object",
            Range{0.1, 100.0});
  }
};

struct TourPose {
  double t_s = 0.0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double tilt_up_rad = 0.0;  // camera tilt above the agent's own pitch (positive looks up)
};

// Whether a camera at the robot position `xy` turning in place (level, then tilted up as the
// tour does) sees some part of `object`. The caller that holds the scene's geometry supplies
// it (render::tourVisibility casts rays); the tour itself knows only the ground truth.
using ObjectVisibility = std::function<bool(const Eigen::Vector2d& xy, const GtObject& object)>;

// Starts at gt.start, visits the rooms (the counted ones, or all with visit_uncounted_rooms)
// and, given `visible` and object_viewpoints, the object viewpoints of the GT objects in
// those rooms that no room viewpoint sees, in greedy nearest-first order of path length
// (rooms with no navigable cell are skipped). Throws InputError when the ground truth has no
// start pose or no footprint, or when object_view_min_m > object_view_max_m.
std::vector<TourPose> groundTruthTour(const GroundTruth& gt, const TourConfig& config,
                                      const ObjectVisibility& visible = {});

// Shortest 8-connected path between two navigable points over the footprint (cell centres),
// empty when unreachable.
std::vector<Eigen::Vector2d> footprintPath(const NavigableFootprint& fp, const Eigen::Vector2d& from,
                                           const Eigen::Vector2d& to);

}  // namespace dsgx::mesh
