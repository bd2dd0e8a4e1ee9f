#pragma once
// The rooms and building layers of a DSG, kept up to date as the places layer grows.
//
// Every `resegment_every_n_updates`-th update (the first one included, and after
// requestResegmentation) runs the full distance filtration (room_segmentation.h) and matches
// the new rooms to the previous ones by child overlap (greedy, largest overlap first), so a
// room keeps its id 'R<n>' while it persists; unmatched segments get fresh ids and unmatched
// rooms are removed. The updates in between are bounded by what changed: new places (and
// places whose room parent was lost) join the room most of their placed neighbours belong to
// (BFS outwards from the placed ones, ties to the lower room id), removed places leave, and
// only the rooms so touched are rewritten. Finding what changed compares the place ids with
// the finder's own map (one sorted pass of O(N) lookups, no graph search).
//
// Written into the graph (dsgx_layout.h): room nodes 'R' in layout::kRoomLayer with
// RoomNodeAttributes (position = centroid of the child places snapped to the nearest child
// place, so it lies in free space; bounding_box = AABB of the child places' spheres; name,
// metadata "label" and semantic_class_probabilities from RoomLabeler), parent edges
// room -> place (ParentPolicy::kReplace), room-room edges where a place-place edge joins
// their children, and one building node 'B0' (SemanticNodeAttributes, name "building",
// position = mean of the room positions) parent of every room. Places that no room reaches
// (a component with no seed) keep no room parent. Labels of all rooms are recomputed every
// update (O(number of objects)), since objects move between places independently of rooms.
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/rooms/passage_probe.h"
#include "dsgx/rooms/room_labeler.h"
#include "dsgx/rooms/room_segmentation.h"
#include "dsgx/rooms/rooms_config.h"

namespace dsgx::rooms {

struct RoomUpdateStats {
  bool resegmented = false;
  std::size_t new_places = 0;      // places attached (or re-attached) this update
  std::size_t removed_places = 0;  // places gone from the graph
  std::size_t touched_rooms = 0;   // rooms whose nodes/edges were rewritten
  std::size_t num_rooms = 0;
  std::size_t unassigned_places = 0;
  std::optional<double> threshold_m;  // of the last segmentation
};

class RoomFinder {
 public:
  // Validates `config` (InputError naming the key under "rooms"). `timings` may be null.
  explicit RoomFinder(const RoomsConfig& config = {}, core::Timings* timings = nullptr);

  // One update of the rooms and building layers (timer "rooms/update"). `probe` (may be null:
  // clearance only) is the geometry behind the places (passage_probe.h: the live map's
  // VoxelMapPassageProbe, or a mesh's MeshPassageProbe), asked by a full resegmentation with
  // the persistence rule whether a passage is a doorway or a gap between furniture.
  RoomUpdateStats update(dsg::SceneGraph& graph, const PassageProbe* probe = nullptr);
  // Makes the next update a full resegmentation.
  void requestResegmentation() { force_resegment_ = true; }

  const RoomsConfig& config() const { return config_; }
  const RoomLabeler& labeler() const { return labeler_; }
  // The room a place belongs to, or nullopt.
  std::optional<dsg::NodeId> findRoomOf(dsg::NodeId place) const;
  // Room ids, sorted.
  std::vector<dsg::NodeId> roomIds() const;
  // The last full segmentation (its sweep shows the component count per threshold).
  const std::optional<Segmentation>& lastSegmentation() const { return last_segmentation_; }

  static dsg::NodeId buildingId();

 private:
  // Drops places gone from the graph; returns the places that need a room (new ones and
  // those whose room parent edge is missing), sorted.
  std::vector<dsg::NodeId> syncPlaces(const dsg::SceneGraph& graph, std::set<dsg::NodeId>& touched,
                                      RoomUpdateStats& stats);
  void resegment(dsg::SceneGraph& graph, std::set<dsg::NodeId>& touched,
                 const PassageProbe* probe);
  void attachNewPlaces(dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& pending,
                       std::set<dsg::NodeId>& touched, RoomUpdateStats& stats);
  void assignPlace(dsg::SceneGraph& graph, dsg::NodeId place, std::optional<dsg::NodeId> room,
                   std::set<dsg::NodeId>& touched);
  void writeRooms(dsg::SceneGraph& graph, const std::set<dsg::NodeId>& touched);
  void writeRoomNode(dsg::SceneGraph& graph, dsg::NodeId room);
  void writeRoomEdges(dsg::SceneGraph& graph, dsg::NodeId room);
  void writeBuilding(dsg::SceneGraph& graph);

  RoomsConfig config_;
  core::Timings* timings_;
  RoomLabeler labeler_;
  std::map<dsg::NodeId, dsg::NodeId> place_room_;              // place -> room
  std::map<dsg::NodeId, std::set<dsg::NodeId>> room_places_;   // room -> places
  std::optional<Segmentation> last_segmentation_;
  std::uint64_t next_room_index_ = 0;
  std::size_t num_updates_ = 0;
  bool force_resegment_ = false;
};

}  // namespace dsgx::rooms
