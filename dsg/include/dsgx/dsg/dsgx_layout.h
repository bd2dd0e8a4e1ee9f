#pragma once
// Where dsgx puts each kind of entity in a SceneGraph, and the metadata keys it uses: the one
// contract between the modules that write the graph (places/, objects/, rooms/, builder/) and
// those that read it (eval/, planner/, the viewer). Spark-DSG's default layout (layer.h):
//
//   layer 5 BUILDINGS  'B'  SemanticNodeAttributes   parent of every room
//   layer 4 ROOMS      'R'  RoomNodeAttributes       name = room label; room-room sibling edges
//   layer 3 PLACES     'p'  PlaceNodeAttributes      place-place sibling edges, weighted,
//                                                    weight = min clearance along the edge [m]
//   layer 3 partition 1 'F' PlaceNodeAttributes      frontier nodes (real_place false,
//           (FRONTIERS)                              places/frontier_layer.h); an edge to the
//                                                    nearest place, not a parent edge
//   layer 2 OBJECTS    'O'  ObjectNodeAttributes     parent = nearest place
//   layer 2 AGENTS     'a'  AgentNodeAttributes      keyframes; odometry sibling edges;
//                                                    parent = nearest place
//
// Parent/child edges run from the higher layer to the lower one (building -> room -> place ->
// object / agent keyframe); each node has at most one parent.
#include "dsgx/dsg/layer.h"
#include "dsgx/dsg/node_symbol.h"

namespace dsgx::dsg::layout {

inline constexpr char kBuildingPrefix = 'B';
inline constexpr char kRoomPrefix = 'R';
inline constexpr char kPlacePrefix = 'p';
inline constexpr char kObjectPrefix = 'O';
inline constexpr char kAgentPrefix = 'a';
inline constexpr char kFrontierPrefix = 'F';

inline constexpr LayerKey kBuildingLayer{LayerId::kBuildings};
inline constexpr LayerKey kRoomLayer{LayerId::kRooms};
inline constexpr LayerKey kPlaceLayer{LayerId::kPlaces};
inline constexpr LayerKey kObjectLayer{LayerId::kObjects};
inline constexpr LayerKey kAgentLayer{LayerId::kAgents};
inline constexpr LayerKey kFrontierLayer{LayerId::kPlaces, 1};
inline constexpr const char* kFrontierLayerName = "FRONTIERS";

inline bool isPlace(NodeId id) { return NodeSymbol(id).prefix() == kPlacePrefix; }
inline bool isObject(NodeId id) { return NodeSymbol(id).prefix() == kObjectPrefix; }
inline bool isAgent(NodeId id) { return NodeSymbol(id).prefix() == kAgentPrefix; }
inline bool isRoom(NodeId id) { return NodeSymbol(id).prefix() == kRoomPrefix; }
inline bool isFrontier(NodeId id) { return NodeSymbol(id).prefix() == kFrontierPrefix; }

// Attribute metadata keys written by dsgx (values in SI units).
namespace keys {
// Objects: {"<class name>": probability, ...} summing to 1 over the listed classes plus
// "other" for the remainder.
inline constexpr const char* kClassProbabilities = "class_probabilities";
// Objects: axis-aligned box {"min": [x, y, z], "max": [x, y, z]} [m].
inline constexpr const char* kAabb = "aabb";
// Objects: number of voxels / points in the cluster.
inline constexpr const char* kNumPoints = "num_points";
// Rooms: the room label (also the node's `name`).
inline constexpr const char* kRoomLabel = "label";
// Agents: SE(2) keyframe pose {"x", "y", "yaw"} [m, rad]; odometry edge information matrix,
// row-major 3x3 over (x, y, yaw) in the frame of the edge's source keyframe.
inline constexpr const char* kPose2 = "pose2";
inline constexpr const char* kInformation = "information";
// Any node: planner values (set by planner/, absent before it runs).
inline constexpr const char* kUtility = "utility";
inline constexpr const char* kEntropy = "entropy";
}  // namespace keys

}  // namespace dsgx::dsg::layout
