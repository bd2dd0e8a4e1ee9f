#pragma once
// One mapping run's world: the simulated sensor, the perception front end and the scene-graph
// back end, fed one camera pose at a time. `dsgx map` (passive: along a given trajectory or the
// ground-truth tour) and the exploration loop (poses from a SimulatedAgent) both drive it, so
// the exhaustive reference and the explorers see exactly the same sensor, map and DSG stages.
//
// It also records what the outputs need: the trajectory (camera poses and times) and a coverage
// curve (observed volume, objects, rooms over simulated time).
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "dsgx/builder/dsg_builder.h"
#include "dsgx/builder/simulated_agent.h"
#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/mesh/scene.h"
#include "dsgx/places/front_end.h"
#include "dsgx/render/sensor.h"

namespace dsgx::builder {

struct SessionConfig {
  places::FrontEndConfig front_end;
  DsgBuilderConfig dsg;
  double coverage_period_s = 5.0;  // simulated time between coverage samples [s]

  template <class V>
  void declare(V& v) {
    v.section("front_end", front_end);
    v.section("dsg", dsg);
    v.field("coverage_period_s", coverage_period_s, "simulated time between coverage samples [s]",
            config::Range{0.1, 3600.0});
  }
};

struct TrajectorySample {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
};

struct CoverageSample {
  double t_s = 0.0;
  double observed_volume_m3 = 0.0;
  std::size_t objects = 0;  // object nodes in the DSG
  std::size_t rooms = 0;    // room nodes in the DSG
  std::size_t places = 0;
};

// Per-frame timing of the whole pipeline [s] (wall clock).
struct FrameTiming {
  double render_s = 0.0;
  double front_end_s = 0.0;
  double dsg_s = 0.0;
};

class MappingSession {
 public:
  // `scene` must outlive the session. Throws InputError on a bad configuration.
  MappingSession(const mesh::Scene& scene, const render::SensorConfig& sensor,
                 const SessionConfig& config, core::Timings* timings = nullptr);

  // Renders the frame seen from T_world_sensor at time t_s, integrates it and updates the DSG
  // (`robot` is the planar pose of the agent carrying the camera).
  FrameTiming processPose(const Eigen::Isometry3d& T_world_sensor, const AgentPose& robot,
                          double t_s);
  // Flushes the front end and runs the DSG's final full update; takes a last coverage sample.
  void finish();

  const places::FrontEnd& frontEnd() const { return front_end_; }
  DsgBuilder& dsg() { return builder_; }
  const DsgBuilder& dsg() const { return builder_; }
  const render::Sensor& sensor() const { return sensor_; }
  // The frame of the last processPose (empty before the first), for observers of the frames
  // the front end saw (planner::Planner::observe).
  const render::Frame& lastFrame() const { return last_frame_; }
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }
  const std::vector<CoverageSample>& coverage() const { return coverage_; }
  const std::vector<FrameTiming>& frameTimings() const { return frame_timings_; }
  std::size_t frames() const { return trajectory_.size(); }
  double lastTimeS() const { return trajectory_.empty() ? 0.0 : trajectory_.back().t_s; }
  const SessionConfig& config() const { return config_; }

 private:
  void sampleCoverage(double t_s);

  SessionConfig config_;
  core::Timings* timings_;
  render::Sensor sensor_;
  places::FrontEnd front_end_;
  DsgBuilder builder_;
  std::vector<TrajectorySample> trajectory_;
  std::vector<CoverageSample> coverage_;
  std::vector<FrameTiming> frame_timings_;
  AgentPose last_robot_;
  render::Frame last_frame_;
};

// The planar robot pose under a camera pose (position projected on the floor plane, heading of
// the optical axis projected on it).
AgentPose robotPoseOf(const Eigen::Isometry3d& T_world_sensor);

// The exploration scenario's sensor, shared by `dsgx map`, `dsgx explore`, `dsgx compare` and
// the benchmarks: σ = 0.0025 z² depth noise (a structured-light camera's quadratic model),
// 0.5 % dropout, and 10 % per-object, per-frame label confusion.
render::SensorConfig explorationSensorDefaults();

}  // namespace dsgx::builder
