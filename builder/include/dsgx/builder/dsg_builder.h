#pragma once
// The scene-graph back end: after each front-end frame it brings the DSG up to date, layer by
// layer, from the bottom up —
//   places   (places::PlaceExtractor) after every ESDF run, around the sensor; the robot's
//            footprint (every frame) counts as observed floor for the places' support test;
//   objects  (objects::ObjectExtractor) every objects_every_n_frames frames, around the sensor,
//            attached to their nearest place;
//   frontiers (places::FrontierLayer) every frame: the driving-height voxel frontier's clusters
//            as frontier nodes (layer 3, partition 1), the DSG planner's fallback candidates;
//   agent    (spectral::AgentGraph) every frame: SE(2) keyframes every d metres or θ radians,
//            odometry edges with the eq. 5.1 information and simulated loop closures, mirrored
//            as 'a' nodes in layer 2 (dsgx_layout.h) with their parent = nearest place;
//   rooms    (rooms::RoomFinder) every rooms_every_n_frames frames: incremental attachment of
//            new places, full filtration every rooms.resegment_every_n_updates updates, labels
//            and the building node.
// Each stage touches only what changed near the sensor (or a bounded schedule), so the time per
// frame is bounded; `finish()` runs every stage over the whole map once (the final graph).
//
// Timers: "dsg/update" per call with the stages' own timers ("places/place_update",
// "dsg/frontiers", "objects/update", "rooms/update", "dsg/agent") inside.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "dsgx/builder/simulated_agent.h"
#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/objects/object_extractor.h"
#include "dsgx/places/front_end.h"
#include "dsgx/places/frontier_layer.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/rooms/room_finder.h"
#include "dsgx/spectral/agent_graph.h"

namespace dsgx::builder {

// The robot's footprint, fed to the places' support test (places::PlaceExtractor::addFootprint)
// after every frame: a disk of radius_m on the floor under the robot, camera_height_m below the
// camera. The robot proves the floor it stands on, which its camera never sees.
struct FootprintConfig {
  double radius_m = 0.20;        // robot body radius (GroundTruth's robot default); 0 = none [m]
  double camera_height_m = 1.0;  // camera above the floor; the app copies agent.camera_height_m [m]

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("radius_m", radius_m, "robot disk whose floor counts as support (0 = none) [m]",
            Range{0.0, 5.0});
    v.field("camera_height_m", camera_height_m,
            "camera above the floor (the app sets agent.camera_height_m) [m]",
            Range{0.0, 10.0});
  }
};

struct DsgBuilderConfig {
  places::PlacesConfig places;
  places::FrontierLayerConfig frontiers;  // the app copies the band from planner.clearance
  FootprintConfig footprint;
  objects::ObjectsConfig objects;
  rooms::RoomsConfig rooms;
  spectral::AgentGraphConfig agent_graph;
  int objects_every_n_frames = 1;  // object update period [frames]
  int rooms_every_n_frames = 5;    // room update period [frames]

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.section("places", places);
    v.section("frontiers", frontiers);
    v.section("footprint", footprint);
    v.section("objects", objects);
    v.section("rooms", rooms);
    v.section("agent_graph", agent_graph);
    v.field("objects_every_n_frames", objects_every_n_frames, "object update period [frames]",
            Range{1, 1000});
    v.field("rooms_every_n_frames", rooms_every_n_frames, "room update period [frames]",
            Range{1, 1000});
  }
};

// What one update did and how long each stage took [s].
struct DsgUpdateStats {
  bool places_ran = false;
  places::FrontierLayerStats frontiers;
  bool objects_ran = false;
  bool rooms_ran = false;
  bool new_keyframe = false;
  places::PlaceUpdateStats places;
  objects::ObjectUpdateStats objects;
  rooms::RoomUpdateStats rooms;
  double places_s = 0.0;
  double frontiers_s = 0.0;
  double objects_s = 0.0;
  double rooms_s = 0.0;
  double agent_s = 0.0;
  double total_s = 0.0;
};

class DsgBuilder {
 public:
  // Validates every section (InputError naming "dsg.<section>.<key>"). `timings` may be null.
  explicit DsgBuilder(const DsgBuilderConfig& config = {}, core::Timings* timings = nullptr);

  // Call once after each FrontEnd::processFrame with the stats it returned, the camera pose
  // of the frame, the robot's planar pose and the simulated time [s].
  DsgUpdateStats update(const places::FrontEnd& front_end,
                        const places::FrontEndFrameStats& frame_stats,
                        const Eigen::Isometry3d& T_world_sensor, const AgentPose& robot,
                        double time_s);
  // After the last frame (and FrontEnd::flush): every stage over the whole map, every object
  // and keyframe re-attached, a full room segmentation.
  DsgUpdateStats finish(const places::FrontEnd& front_end, double time_s);

  const dsg::SceneGraph& graph() const { return graph_; }
  dsg::SceneGraph& graph() { return graph_; }
  const spectral::AgentGraph& agentGraph() const { return agent_graph_; }
  const rooms::RoomFinder& roomFinder() const { return rooms_; }
  const objects::ObjectExtractor& objectExtractor() const { return objects_; }
  const places::PlaceExtractor& placeExtractor() const { return places_; }
  // The voxels behind the graph's frontier nodes.
  const places::FrontierLayer& frontierLayer() const { return frontiers_; }
  const DsgBuilderConfig& config() const { return config_; }
  std::size_t updates() const { return updates_; }

 private:
  // The frontier nodes from the live map, the band above `floor_z_m` [m].
  void updateFrontiers(const places::FrontEnd& front_end, double floor_z_m, std::uint64_t stamp_ns,
                       DsgUpdateStats& stats);
  void updateAgent(const AgentPose& robot, double floor_z_m, double time_s, DsgUpdateStats& stats);
  void mirrorKeyframe(std::size_t index, double floor_z_m, double time_s);
  void attachAgents();

  DsgBuilderConfig config_;
  core::Timings* timings_;
  dsg::SceneGraph graph_;
  places::PlaceExtractor places_;
  places::FrontierLayer frontiers_;
  objects::ObjectExtractor objects_;
  rooms::RoomFinder rooms_;
  spectral::AgentGraph agent_graph_;
  std::size_t mirrored_edges_ = 0;         // agent-graph edges already in graph_
  std::vector<dsg::NodeId> unattached_agents_;  // keyframes still without a parent place
  std::size_t updates_ = 0;
  std::optional<double> last_floor_z_m_;  // of the last frontier update (finish() reuses it)
};

// The keyframe node id of agent-graph keyframe `index` ('a' symbol).
dsg::NodeId keyframeId(std::size_t index);

}  // namespace dsgx::builder
