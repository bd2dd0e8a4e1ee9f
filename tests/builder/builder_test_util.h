#pragma once
// Shared by the builder tests: the scene-graph back end end to end, the studio through the
// Embree sensor, the front end and every DSG stage along the ground-truth tour. Checks the structure the rest of dsgx relies on
// (dsgx_layout.h), not the quality figures (tests of each module and `dsgx map` measure those).
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "dsgx/builder/dsg_builder.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/render/sensor.h"
#include "dsgx/rooms/rooms_config.h"

namespace dsgx::builder {

namespace layout = dsg::layout;

struct MappedGraph {
  dsg::SceneGraph graph;
  std::size_t keyframes = 0;
};

inline MappedGraph mapStudio(std::size_t max_frames) {
  const mesh::Scene scene = mesh::loadScene("studio", {});
  const render::Sensor sensor(scene, {});
  places::FrontEnd front_end;
  DsgBuilder builder;
  const auto tour = mesh::groundTruthTour(scene.ground_truth, {});
  const double floor_z = scene.ground_truth.start->position.z();
  const AgentConfig agent;
  std::size_t n = 0;
  for (const auto& p : tour) {
    if (n == max_frames) break;
    const Eigen::Isometry3d T = render::sensorPose(
        {p.xy.x(), p.xy.y(), floor_z + agent.camera_height_m}, p.yaw_rad, agent.camera_pitch_rad);
    const auto stats = front_end.processFrame(sensor.render(T, n));
    builder.update(front_end, stats, T, {p.xy, p.yaw_rad}, p.t_s);
    ++n;
  }
  front_end.flush();
  builder.finish(front_end, tour[n - 1].t_s);
  EXPECT_GT(front_end.mesh().vertices.size(), 1000u);
  return {builder.graph(), builder.agentGraph().numKeyframes()};
}

inline void expectLayout(const dsg::SceneGraph& g, std::size_t keyframes) {
  const auto places = g.nodeIds(layout::kPlaceLayer);
  std::size_t objects = 0, agents = 0;
  for (const dsg::NodeId id : g.nodeIds(layout::kObjectLayer)) {
    if (layout::isObject(id)) {
      ++objects;
      const dsg::Node& n = g.getNode(id);
      ASSERT_NE(n.as<dsg::ObjectNodeAttributes>(), nullptr);
      ASSERT_TRUE(n.parent().has_value()) << dsg::symbolName(id) << " has no place";
      EXPECT_TRUE(layout::isPlace(*n.parent()));
    } else {
      ASSERT_TRUE(layout::isAgent(id)) << dsg::symbolName(id);
      ++agents;
      const dsg::Node& n = g.getNode(id);
      ASSERT_NE(n.as<dsg::AgentNodeAttributes>(), nullptr);
      ASSERT_TRUE(n.parent().has_value()) << dsg::symbolName(id) << " has no place";
      EXPECT_TRUE(layout::isPlace(*n.parent()));
    }
  }
  EXPECT_GT(places.size(), 10u);
  EXPECT_GT(objects, 3u);
  EXPECT_EQ(agents, keyframes);
  // Keyframes form a chain of odometry edges.
  for (std::size_t i = 1; i < keyframes; ++i)
    EXPECT_TRUE(g.hasEdge(keyframeId(i - 1), keyframeId(i))) << i;
  const auto rooms = g.nodeIds(layout::kRoomLayer);
  EXPECT_GE(rooms.size(), 1u);
  const auto buildings = g.nodeIds(layout::kBuildingLayer);
  ASSERT_EQ(buildings.size(), 1u);
  for (const dsg::NodeId r : rooms) EXPECT_EQ(g.parent(r), buildings[0]);
  // Places of a fragment of the places graph smaller than rooms.min_isolated_room_places keep
  // no room (rooms/README.md); of the others, most must have one.
  const std::size_t min_fragment = static_cast<std::size_t>(rooms::RoomsConfig{}.min_isolated_room_places);
  std::set<dsg::NodeId> seen;
  std::size_t in_rooms_graph = 0, with_room = 0;
  for (const dsg::NodeId start : places) {
    if (!seen.insert(start).second) continue;
    std::vector<dsg::NodeId> component{start};
    for (std::size_t i = 0; i < component.size(); ++i)
      for (const dsg::NodeId q : g.neighbours(component[i]))
        if (seen.insert(q).second) component.push_back(q);
    if (component.size() < min_fragment) continue;
    in_rooms_graph += component.size();
    for (const dsg::NodeId p : component)
      if (auto parent = g.parent(p); parent && layout::isRoom(*parent)) ++with_room;
  }
  EXPECT_GT(in_rooms_graph, places.size() / 2);
  EXPECT_GT(with_room, in_rooms_graph * 8 / 10);
}

}  // namespace dsgx::builder
