#include "dsgx/builder/dsg_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_locator.h"
#include "dsgx/rooms/passage_probe.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::builder {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
std::uint64_t toNs(double t_s) { return static_cast<std::uint64_t>(std::llround(t_s * 1e9)); }

DsgBuilderConfig validated(const DsgBuilderConfig& config) {
  config::validateConfig(config, "dsg");
  rooms::validateRoomsConfig(config.rooms, "dsg.rooms");
  try {
    config.agent_graph.validate();
  } catch (const spectral::PoseGraphError& e) {
    throw InputError(std::string("dsg.agent_graph: ") + e.what());
  }
  return config;
}

}  // namespace

dsg::NodeId keyframeId(std::size_t index) {
  return dsg::NodeSymbol(dsg::layout::kAgentPrefix, index).id();
}

DsgBuilder::DsgBuilder(const DsgBuilderConfig& config, core::Timings* timings)
    : config_(validated(config)),
      timings_(timings),
      places_(config_.places, timings),
      frontiers_(config_.frontiers, timings, "dsg.frontiers"),
      objects_(config_.objects),
      rooms_(config_.rooms, timings),
      agent_graph_(config_.agent_graph) {}

DsgUpdateStats DsgBuilder::update(const places::FrontEnd& front_end,
                                  const places::FrontEndFrameStats& frame_stats,
                                  const Eigen::Isometry3d& T_world_sensor, const AgentPose& robot,
                                  double time_s) {
  core::ScopedTimer total(timings_, "dsg/update");
  const auto t0 = Clock::now();
  DsgUpdateStats stats;
  const Eigen::Vector3d sensor = T_world_sensor.translation();
  const std::uint64_t stamp = toNs(time_s);
  const std::size_t frame = frame_stats.frame_index;
  if (const FootprintConfig& fp = config_.footprint; fp.radius_m > 0.0)
    places_.addFootprint({robot.xy.x(), robot.xy.y(), sensor.z() - fp.camera_height_m}, fp.radius_m);
  if (frame_stats.esdf_ran) {
    const auto t = Clock::now();
    stats.places = places_.update(front_end.esdf(), graph_, sensor, stamp);
    stats.places_ran = true;
    stats.places_s = since(t);
  }
  {
    const auto t = Clock::now();
    const double floor_z_m = std::isfinite(robot.floor_z_m)
                                 ? robot.floor_z_m
                                 : sensor.z() - config_.footprint.camera_height_m;
    updateFrontiers(front_end, floor_z_m, stamp, stats);
    stats.frontiers_s = since(t);
  }
  if (frame % static_cast<std::size_t>(config_.objects_every_n_frames) == 0) {
    const auto t = Clock::now();
    stats.objects = objects_.update(front_end.map(), graph_, sensor, timings_);
    stats.objects_ran = true;
    stats.objects_s = since(t);
  }
  {
    const auto t = Clock::now();
    updateAgent(robot, sensor.z(), time_s, stats);
    stats.agent_s = since(t);
  }
  if (frame % static_cast<std::size_t>(config_.rooms_every_n_frames) == 0) {
    const auto t = Clock::now();
    // Doorway or furniture gap: the live occupancy map tells (unobserved = wall).
    const rooms::VoxelMapPassageProbe probe(front_end.map());
    stats.rooms = rooms_.update(graph_, &probe);
    stats.rooms_ran = true;
    stats.rooms_s = since(t);
  }
  ++updates_;
  stats.total_s = since(t0);
  return stats;
}

DsgUpdateStats DsgBuilder::finish(const places::FrontEnd& front_end, double time_s) {
  core::ScopedTimer total(timings_, "dsg/finish");
  const auto t0 = Clock::now();
  DsgUpdateStats stats;
  auto t = Clock::now();
  stats.places = places_.extractAll(front_end.esdf(), graph_, toNs(time_s));
  stats.places_ran = true;
  stats.places_s = since(t);
  t = Clock::now();
  if (last_floor_z_m_) updateFrontiers(front_end, *last_floor_z_m_, toNs(time_s), stats);
  stats.frontiers_s = since(t);
  t = Clock::now();
  stats.objects = objects_.updateAll(front_end.map(), graph_, timings_);
  stats.objects_ran = true;
  stats.objects_s = since(t);
  t = Clock::now();
  // Every keyframe to its nearest place, now that the places are final.
  unattached_agents_.clear();
  for (std::size_t i = 0; i < agent_graph_.numKeyframes(); ++i)
    unattached_agents_.push_back(keyframeId(i));
  attachAgents();
  stats.agent_s = since(t);
  t = Clock::now();
  rooms_.requestResegmentation();
  const rooms::VoxelMapPassageProbe probe(front_end.map());
  stats.rooms = rooms_.update(graph_, &probe);
  stats.rooms_ran = true;
  stats.rooms_s = since(t);
  stats.total_s = since(t0);
  return stats;
}

void DsgBuilder::updateFrontiers(const places::FrontEnd& front_end, double floor_z_m,
                                 std::uint64_t stamp_ns, DsgUpdateStats& stats) {
  core::ScopedTimer timer(timings_, "dsg/frontiers");
  stats.frontiers = frontiers_.update(front_end.map(), floor_z_m, graph_, stamp_ns);
  last_floor_z_m_ = floor_z_m;
}

void DsgBuilder::updateAgent(const AgentPose& robot, double sensor_z_m, double time_s,
                             DsgUpdateStats& stats) {
  core::ScopedTimer timer(timings_, "dsg/agent");
  const std::size_t before = agent_graph_.numKeyframes();
  agent_graph_.addPose({robot.xy, robot.yaw_rad});
  for (std::size_t i = before; i < agent_graph_.numKeyframes(); ++i) {
    mirrorKeyframe(i, sensor_z_m, time_s);
    stats.new_keyframe = true;
  }
  // Edges (odometry and loop closures) appended by the agent graph since the last call.
  const auto& edges = agent_graph_.poseGraph().edges();
  for (; mirrored_edges_ < edges.size(); ++mirrored_edges_) {
    const spectral::Edge& e = edges[mirrored_edges_];
    dsg::EdgeAttributes attrs;
    attrs.weighted = true;
    attrs.weight = agent_graph_.edgeWeights()[mirrored_edges_];
    nlohmann::json info = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) info.push_back(e.information(r, c));
    attrs.metadata[dsg::layout::keys::kInformation] = std::move(info);
    attrs.metadata["loop_closure"] = !e.isOdometry(agent_graph_.poseGraph().nodes());
    graph_.addEdge(keyframeId(e.from), keyframeId(e.to), std::move(attrs));
  }
  attachAgents();
}

void DsgBuilder::mirrorKeyframe(std::size_t index, double sensor_z_m, double time_s) {
  const spectral::Keyframe& k = agent_graph_.keyframes()[index];
  dsg::AgentNodeAttributes attrs;
  attrs.position = {k.pose.xy.x(), k.pose.xy.y(), sensor_z_m};
  attrs.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(k.pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  attrs.timestamp_ns = static_cast<std::int64_t>(toNs(time_s));
  attrs.last_update_time_ns = toNs(time_s);
  attrs.external_key = index;
  attrs.metadata[dsg::layout::keys::kPose2] = {
      {"x", k.pose.xy.x()}, {"y", k.pose.xy.y()}, {"yaw", k.pose.yaw_rad}};
  attrs.metadata["travel_m"] = k.travel_m;
  const dsg::NodeId id = keyframeId(index);
  graph_.addNode(dsg::layout::kAgentLayer, id, std::move(attrs));
  unattached_agents_.push_back(id);
}

void DsgBuilder::attachAgents() {
  std::vector<dsg::NodeId> still;
  places::NearestPlaceBatch nearest(graph_, unattached_agents_.size());  // adds parent edges only
  for (const dsg::NodeId id : unattached_agents_) {
    const dsg::Node* node = graph_.findNode(id);
    if (node == nullptr) continue;
    const auto place = nearest.nearest(node->attributes().position);
    if (!place) {
      still.push_back(id);
      continue;
    }
    if (node->parent() != place->id)
      graph_.addEdge(place->id, id, {}, dsg::ParentPolicy::kReplace);
  }
  unattached_agents_ = std::move(still);
}

}  // namespace dsgx::builder
