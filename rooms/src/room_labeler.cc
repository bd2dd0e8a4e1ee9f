#include "dsgx/rooms/room_labeler.h"

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::rooms {

RoomLabeler::RoomLabeler(const RoomsConfig& config)
    : model_((validateRoomsConfig(config), makeObjectRoomModel(config))) {
  const auto& rooms = model_.roomClasses();
  prior_ = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rooms.size()));
  for (const auto& [room, weight] : config.label_prior)
    prior_[static_cast<Eigen::Index>(*model_.findRoomIndex(room))] = weight;
  if (!(prior_.sum() > 0.0))
    throw InputError("config key 'rooms.label_prior': the weights sum to 0");
  prior_ /= prior_.sum();
  other_index_ = *model_.findObjectIndex("other");
}

Eigen::VectorXd RoomLabeler::objectClassDistribution(const dsg::ObjectNodeAttributes& object) const {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model_.objectClasses().size()));
  auto add = [&](const std::string& cls, double mass) {
    const auto index = model_.findObjectIndex(cls);
    p[static_cast<Eigen::Index>(index ? *index : other_index_)] += mass;
  };
  const auto it = object.metadata.find(dsg::layout::keys::kClassProbabilities);
  if (it != object.metadata.end() && it->is_object()) {
    for (const auto& [cls, value] : it->items())
      if (value.is_number() && value.get<double>() > 0.0) add(cls, value.get<double>());
  }
  if (!(p.sum() > 0.0)) add(object.name, 1.0);
  return p / p.sum();
}

RoomLabel RoomLabeler::labelFromObjects(const std::vector<Eigen::VectorXd>& object_class_probs) const {
  RoomLabel out;
  out.num_objects = object_class_probs.size();
  const Eigen::VectorXd post = model_.roomPosterior(object_class_probs, prior_);
  const auto& rooms = model_.roomClasses();
  Eigen::Index best = 0;
  for (Eigen::Index r = 0; r < post.size(); ++r) {
    out.probabilities[rooms[static_cast<std::size_t>(r)]] = post[r];
    if (post[r] > post[best]) best = r;  // first maximum: ties to the alphabetically first
  }
  out.label = object_class_probs.empty() ? kUnknownLabel : rooms[static_cast<std::size_t>(best)];
  return out;
}

RoomLabel RoomLabeler::labelRoom(const dsg::SceneGraph& graph, dsg::NodeId room) const {
  std::vector<Eigen::VectorXd> objects;
  for (dsg::NodeId place : graph.children(room)) {
    if (!dsg::layout::isPlace(place)) continue;
    for (dsg::NodeId child : graph.children(place)) {
      if (!dsg::layout::isObject(child)) continue;
      if (const auto* attrs = graph.getNode(child).as<dsg::ObjectNodeAttributes>())
        objects.push_back(objectClassDistribution(*attrs));
    }
  }
  return labelFromObjects(objects);
}

namespace {

void writeLabel(dsg::SceneGraph& graph, dsg::NodeId room, const RoomLabel& label) {
  auto* attrs = graph.getNode(room).as<dsg::RoomNodeAttributes>();
  if (!attrs)
    throw NotFoundError("room labeler: " + dsg::symbolName(room) + " has no RoomNodeAttributes");
  attrs->name = label.label;
  attrs->metadata[dsg::layout::keys::kRoomLabel] = label.label;
  attrs->semantic_class_probabilities = label.probabilities;
}

}  // namespace

RoomLabel RoomLabeler::apply(dsg::SceneGraph& graph, dsg::NodeId room) const {
  graph.getNode(room);  // NotFoundError for a missing node
  RoomLabel label = labelRoom(graph, room);
  writeLabel(graph, room, label);
  return label;
}

void RoomLabeler::applyAll(dsg::SceneGraph& graph,
                           const std::map<dsg::NodeId, dsg::NodeId>& place_room,
                           const std::vector<dsg::NodeId>& rooms) const {
  std::map<dsg::NodeId, std::vector<Eigen::VectorXd>> objects;
  for (dsg::NodeId room : rooms) objects[room];
  for (dsg::NodeId id : graph.nodeIds(dsg::layout::kObjectLayer)) {
    if (!dsg::layout::isObject(id)) continue;
    const dsg::Node& node = graph.getNode(id);
    const auto* attrs = node.as<dsg::ObjectNodeAttributes>();
    if (!attrs || !node.parent()) continue;
    auto it = place_room.find(*node.parent());
    if (it == place_room.end()) continue;
    objects[it->second].push_back(objectClassDistribution(*attrs));
  }
  for (const auto& [room, probs] : objects) writeLabel(graph, room, labelFromObjects(probs));
}

}  // namespace dsgx::rooms
