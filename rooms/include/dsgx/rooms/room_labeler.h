#pragma once
// Room labels from the objects a room contains (thesis eq. 7.22 with independent objects):
// P(r | O) ∝ P(r) prod_i sum_o P(o_i = o) P(o | r), with P(o | r) from ObjectRoomModel and
// each object's class distribution from its metadata "class_probabilities" ({class: p}; the
// mass of classes outside the model's object classes goes to "other") or, when that is
// absent, from its `name` taken as its class (one-hot; an unknown name counts as "other").
// The label is the argmax class; a room without objects gets the prior and the label
// "unknown" (there is no evidence to name it, and the planner treats it as unlabelled).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/rooms/object_room_model.h"
#include "dsgx/rooms/rooms_config.h"

namespace dsgx::rooms {

struct RoomLabel {
  std::string label;                          // argmax class, or kUnknownLabel
  std::map<std::string, double> probabilities;  // over model.roomClasses(), sums to 1
  std::size_t num_objects = 0;
};

class RoomLabeler {
 public:
  static constexpr const char* kUnknownLabel = "unknown";

  // Validates the config (prefix "rooms") and builds the model from its table.
  explicit RoomLabeler(const RoomsConfig& config = {});

  const ObjectRoomModel& model() const { return model_; }
  // The normalised prior over model().roomClasses().
  const Eigen::VectorXd& prior() const { return prior_; }

  // Class distribution of one object over model().objectClasses().
  Eigen::VectorXd objectClassDistribution(const dsg::ObjectNodeAttributes& object) const;
  // Label from object class distributions (empty: prior + "unknown").
  RoomLabel labelFromObjects(const std::vector<Eigen::VectorXd>& object_class_probs) const;
  // Label of a room node from the objects that are children of its child places.
  RoomLabel labelRoom(const dsg::SceneGraph& graph, dsg::NodeId room) const;
  // labelRoom, written into the room's RoomNodeAttributes: name, metadata "label",
  // semantic_class_probabilities. Throws NotFoundError when `room` is not a room node.
  RoomLabel apply(dsg::SceneGraph& graph, dsg::NodeId room) const;
  // Labels every room of `place_room` (place -> room) in one pass over the objects layer,
  // O(objects + rooms) instead of visiting every place; rooms listed in `rooms` without
  // objects get the prior. Writes as apply() does.
  void applyAll(dsg::SceneGraph& graph, const std::map<dsg::NodeId, dsg::NodeId>& place_room,
                const std::vector<dsg::NodeId>& rooms) const;

 private:
  ObjectRoomModel model_;
  Eigen::VectorXd prior_;
  std::size_t other_index_ = 0;
};

}  // namespace dsgx::rooms
