#pragma once
// An exhaustive tour of a scene from its ground truth: visit every room the robot can reach
// (counted or not: a store room or a terrace holds objects too), turning in place at each,
// along shortest paths over the navigable footprint; optionally a second turn at each room
// with the camera tilted up (wall lamps, upper cabinets, pendant lamps are above a level
// camera's view from the middle of a room). It is the trajectory of the reference
// ("exhaustive") mapping run, and a fixed trajectory for benchmarks.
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
  }
};

struct TourPose {
  double t_s = 0.0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double tilt_up_rad = 0.0;  // camera tilt above the agent's own pitch (positive looks up)
};

// Starts at gt.start, visits the rooms (the counted ones, or all with visit_uncounted_rooms)
// in greedy nearest-first order of path length (rooms with no navigable cell are skipped). Throws InputError when the ground truth has no
// start pose or no footprint.
std::vector<TourPose> groundTruthTour(const GroundTruth& gt, const TourConfig& config);

// Shortest 8-connected path between two navigable points over the footprint (cell centres),
// empty when unreachable.
std::vector<Eigen::Vector2d> footprintPath(const NavigableFootprint& fp, const Eigen::Vector2d& from,
                                           const Eigen::Vector2d& to);

}  // namespace dsgx::mesh
