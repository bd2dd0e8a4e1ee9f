#include "dsgx/builder/mapping_session.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::builder {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::size_t countPrefix(const dsg::SceneGraph& g, const dsg::LayerKey& layer, char prefix) {
  std::size_t n = 0;
  for (const dsg::NodeId id : g.nodeIds(layer))
    if (dsg::NodeSymbol(id).prefix() == prefix) ++n;
  return n;
}

}  // namespace

AgentPose robotPoseOf(const Eigen::Isometry3d& T_world_sensor) {
  const Eigen::Vector3d forward = T_world_sensor.linear().col(2);  // optical z
  return {T_world_sensor.translation().head<2>(), std::atan2(forward.y(), forward.x())};
}

MappingSession::MappingSession(const mesh::Scene& scene, const render::SensorConfig& sensor,
                               const SessionConfig& config, core::Timings* timings)
    : config_(config),
      timings_(timings),
      sensor_(scene, sensor),
      front_end_(config.front_end, timings),
      builder_(config.dsg, timings) {
  config::validateConfig(config_, "session");
}

FrameTiming MappingSession::processPose(const Eigen::Isometry3d& T_world_sensor,
                                        const AgentPose& robot, double t_s) {
  FrameTiming timing;
  auto t0 = Clock::now();
  render::Frame frame = sensor_.render(T_world_sensor, trajectory_.size(), timings_);
  timing.render_s = since(t0);
  t0 = Clock::now();
  const places::FrontEndFrameStats stats = front_end_.processFrame(frame, timings_);
  timing.front_end_s = since(t0);
  t0 = Clock::now();
  builder_.update(front_end_, stats, T_world_sensor, robot, t_s);
  timing.dsg_s = since(t0);
  const bool first = trajectory_.empty();
  trajectory_.push_back({t_s, T_world_sensor});
  frame_timings_.push_back(timing);
  last_robot_ = robot;
  last_frame_ = std::move(frame);
  if (first || t_s >= coverage_.back().t_s + config_.coverage_period_s - 1e-9) sampleCoverage(t_s);
  return timing;
}

void MappingSession::finish() {
  front_end_.flush(timings_);
  builder_.finish(front_end_, lastTimeS());
  if (!trajectory_.empty()) sampleCoverage(lastTimeS());
}

void MappingSession::sampleCoverage(double t_s) {
  const double voxel = front_end_.map().config().voxel_size_m;
  const dsg::SceneGraph& g = builder_.graph();
  CoverageSample s;
  s.t_s = t_s;
  s.observed_volume_m3 = static_cast<double>(front_end_.map().observedVoxelCount()) * voxel * voxel * voxel;
  s.objects = countPrefix(g, dsg::layout::kObjectLayer, dsg::layout::kObjectPrefix);
  s.rooms = g.numNodes(dsg::layout::kRoomLayer);
  s.places = g.numNodes(dsg::layout::kPlaceLayer);
  if (!coverage_.empty() && coverage_.back().t_s == t_s)
    coverage_.back() = s;
  else
    coverage_.push_back(s);
}

render::SensorConfig explorationSensorDefaults() {
  render::SensorConfig c;
  c.noise.depth_noise_coeff_per_m = 0.0025;
  c.noise.dropout_probability = 0.005;
  c.noise.label_confusion_probability = 0.10;
  return c;
}

}  // namespace dsgx::builder
