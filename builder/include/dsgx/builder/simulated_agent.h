#pragma once
// The simulated robot: a kinematic ground agent that follows a polyline path at bounded speed
// and turn rate and advances in fixed steps of simulated time (one step per sensor frame).
//
// Motion model (deterministic): the position stays on the path polyline, so a collision-checked
// path stays collision-free. The heading turns towards the direction of the current segment at
// most max_turn_rate_rad_s; the position advances along the segment at max_speed_m_s only while
// the heading error is below max_heading_error_rad (a camera looking roughly where it goes), and
// by the fraction of the step left after turning. At the path's end the agent turns to the goal
// heading, then is idle. The camera rides at camera_height_m above the floor on a tilt axis:
// while driving or turning in place it holds camera_pitch_rad (down, so that the floor ahead
// is seen); a path may end with a goal pitch (a viewpoint framing its target), to which the
// camera tilts at most max_tilt_rate_rad_s during the path's last part and the final turn.
// The agent is idle only once the goal heading and the goal pitch are both reached.
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dsgx/core/config.h"

namespace dsgx::builder {

struct AgentConfig {
  double max_speed_m_s = 1.0;
  double max_turn_rate_rad_s = 1.5;
  double frame_rate_hz = 5.0;        // steps (frames) per simulated second
  double max_heading_error_rad = 0.5;  // drive only when facing the segment within this
  double camera_height_m = 1.0;      // above the floor
  double camera_pitch_rad = 0.2;     // positive looks down; held while driving
  double max_tilt_rate_rad_s = 1.0;  // top tilt rate of the camera's pitch

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("max_speed_m_s", max_speed_m_s, "top speed along paths", Range{0.01, 5.0});
    v.field("max_turn_rate_rad_s", max_turn_rate_rad_s, "top turn rate", Range{0.01, 10.0});
    v.field("frame_rate_hz", frame_rate_hz, "frames per simulated second", Range{0.1, 100.0});
    v.field("max_heading_error_rad", max_heading_error_rad,
            "heading error below which the agent drives", Range{0.01, 3.1416});
    v.field("camera_height_m", camera_height_m, "camera height above the floor", Range{0.05, 3.0});
    v.field("camera_pitch_rad", camera_pitch_rad, "camera pitch, positive looks down",
            Range{-1.5, 1.5});
    v.field("max_tilt_rate_rad_s", max_tilt_rate_rad_s, "top tilt rate of the camera pitch",
            Range{0.01, 10.0});
  }
};

// Planar pose: position [m], heading [rad] (0 = +x, counter-clockwise), and the floor height
// under the robot [m] (SimulatedAgent sets it; NaN: unknown, the DSG builder then takes the
// camera height below the sensor).
struct AgentPose {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double floor_z_m = std::numeric_limits<double>::quiet_NaN();
};

class SimulatedAgent {
 public:
  // Throws InputError naming "agent.<key>" on a bad config or a non-finite start pose.
  SimulatedAgent(const AgentConfig& config, const AgentPose& start, double floor_z_m);

  // Replaces the current path. `path` starts anywhere (the agent first moves to path[0] in a
  // straight line if it is not there: pass paths that start at the agent). `goal_yaw_rad`, when
  // set, is the heading to turn to at the end; `goal_pitch_rad`, when set, the camera pitch to
  // tilt to there (positive down; else camera_pitch_rad). Non-finite values throw InputError.
  void setPath(std::vector<Eigen::Vector2d> path, std::optional<double> goal_yaw_rad,
               std::optional<double> goal_pitch_rad = std::nullopt);
  // A turn in place by `angle_rad` (signed; e.g. 2π for a full look-around), the camera at
  // camera_pitch_rad.
  void turnInPlace(double angle_rad);
  // Drops the path and any turn; the camera keeps its current pitch.
  void stop();

  // Advances one step of 1 / frame_rate_hz seconds.
  void step();
  // True when the path, any final turn and the final tilt are done.
  bool idle() const;

  const AgentPose& pose() const { return pose_; }
  // Current camera pitch [rad], positive down.
  double pitchRad() const { return pitch_rad_; }
  double timeS() const { return steps_ / config_.frame_rate_hz; }
  std::size_t steps() const { return steps_; }
  double stepS() const { return 1.0 / config_.frame_rate_hz; }
  double floorZ() const { return floor_z_m_; }
  double distanceTravelledM() const { return travelled_m_; }
  // The remaining path (current position first), for drawing and blocked-path checks.
  std::vector<Eigen::Vector2d> remainingPath() const;
  // T_world_sensor of the camera (optical frame, render/camera.h).
  Eigen::Isometry3d cameraPose() const;
  const AgentConfig& config() const { return config_; }

 private:
  // Turns towards `target_yaw` using at most `budget_s`; returns the time used.
  double turnTowards(double target_yaw, double budget_s);
  // Tilts the camera towards the pitch of the current phase for one step.
  void tilt();

  AgentConfig config_;
  AgentPose pose_;
  double floor_z_m_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t next_ = 0;  // index of the next path point to reach
  std::optional<double> goal_yaw_;
  double pending_turn_rad_ = 0.0;  // remaining in-place turn (signed)
  double pitch_rad_ = 0.0;         // current camera pitch, positive down
  double hold_pitch_rad_ = 0.0;    // pitch once the path is done (the goal's, or the default)
  std::size_t steps_ = 0;
  double travelled_m_ = 0.0;
};

// Wraps an angle to (-π, π].
double wrapAngle(double angle_rad);

}  // namespace dsgx::builder
