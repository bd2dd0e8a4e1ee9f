#include "dsgx/rooms/room_finder.h"

#include <algorithm>
#include <deque>
#include <tuple>

#include "dsgx/core/color.h"
#include "dsgx/dsg/dsgx_layout.h"

namespace dsgx::rooms {
namespace {

using dsg::NodeId;

// Distinct, stable colours: golden-angle hues at value 0.95, saturation 0.8 / 0.95.
dsg::Color roomColor(std::uint64_t index) {
  const auto rgb = core::goldenAngleColor(index, 0.8 / 0.95, 0.95);
  return {rgb[0], rgb[1], rgb[2], 255};
}

}  // namespace

RoomFinder::RoomFinder(const RoomsConfig& config, core::Timings* timings)
    : config_(config), timings_(timings), labeler_(config) {}

NodeId RoomFinder::buildingId() { return dsg::NodeSymbol(dsg::layout::kBuildingPrefix, 0); }

std::optional<NodeId> RoomFinder::findRoomOf(NodeId place) const {
  auto it = place_room_.find(place);
  if (it == place_room_.end()) return std::nullopt;
  return it->second;
}

std::vector<NodeId> RoomFinder::roomIds() const {
  std::vector<NodeId> out;
  for (const auto& [room, places] : room_places_) out.push_back(room);
  return out;
}

RoomUpdateStats RoomFinder::update(dsg::SceneGraph& graph, const PassageProbe* probe) {
  core::ScopedTimer timer(timings_, "rooms/update");
  RoomUpdateStats stats;
  stats.resegmented = force_resegment_ ||
                      num_updates_ % static_cast<std::size_t>(config_.resegment_every_n_updates) == 0;
  ++num_updates_;
  force_resegment_ = false;
  std::set<NodeId> touched;
  const std::vector<NodeId> pending = syncPlaces(graph, touched, stats);
  if (stats.resegmented) {
    resegment(graph, touched, probe);
    stats.new_places = pending.size();
  } else {
    attachNewPlaces(graph, pending, touched, stats);
  }
  writeRooms(graph, touched);
  {
    core::ScopedTimer label_timer(timings_, "rooms/label");
    labeler_.applyAll(graph, place_room_, roomIds());
  }
  writeBuilding(graph);
  stats.touched_rooms = touched.size();
  stats.num_rooms = room_places_.size();
  stats.unassigned_places = graph.numNodes(dsg::layout::kPlaceLayer) - place_room_.size();
  if (last_segmentation_) stats.threshold_m = last_segmentation_->threshold_m;
  return stats;
}

std::vector<NodeId> RoomFinder::syncPlaces(const dsg::SceneGraph& graph, std::set<NodeId>& touched,
                                           RoomUpdateStats& stats) {
  std::vector<NodeId> pending;
  std::vector<NodeId> dropped;  // known places to forget (removed, or lost their room edge)
  auto known = place_room_.begin();
  for (NodeId id : graph.nodeIds(dsg::layout::kPlaceLayer)) {
    for (; known != place_room_.end() && known->first < id; ++known) {
      dropped.push_back(known->first);
      ++stats.removed_places;
    }
    if (known != place_room_.end() && known->first == id) {
      if (graph.parent(id) != known->second) {
        dropped.push_back(id);
        pending.push_back(id);
      }
      ++known;
    } else {
      pending.push_back(id);
    }
  }
  for (; known != place_room_.end(); ++known) {
    dropped.push_back(known->first);
    ++stats.removed_places;
  }
  for (NodeId id : dropped) {
    auto it = place_room_.find(id);
    touched.insert(it->second);
    room_places_[it->second].erase(id);
    place_room_.erase(it);
  }
  return pending;
}

void RoomFinder::assignPlace(dsg::SceneGraph& graph, NodeId place, std::optional<NodeId> room,
                             std::set<NodeId>& touched) {
  auto it = place_room_.find(place);
  if (it != place_room_.end()) {
    if (room && it->second == *room) return;
    touched.insert(it->second);
    room_places_[it->second].erase(place);
    if (!room) graph.removeEdge(it->second, place);
    place_room_.erase(it);
  }
  if (!room) return;
  if (!graph.hasNode(*room)) graph.addNode(dsg::layout::kRoomLayer, *room, dsg::RoomNodeAttributes{});
  graph.addEdge(*room, place, {}, dsg::ParentPolicy::kReplace);
  place_room_[place] = *room;
  room_places_[*room].insert(place);
  touched.insert(*room);
}

void RoomFinder::resegment(dsg::SceneGraph& graph, std::set<NodeId>& touched,
                           const PassageProbe* probe) {
  core::ScopedTimer timer(timings_, "rooms/segment");
  const PlaceGraph places = PlaceGraph::fromSceneGraph(graph);
  Segmentation seg = segmentPlaces(places, config_, probe);

  // Match segments to the current rooms by the number of shared places.
  std::map<std::pair<std::size_t, NodeId>, std::size_t> overlap;
  for (std::size_t j = 0; j < seg.rooms.size(); ++j)
    for (NodeId place : seg.rooms[j])
      if (auto it = place_room_.find(place); it != place_room_.end()) ++overlap[{j, it->second}];
  std::vector<std::tuple<std::size_t, NodeId, std::size_t>> pairs;
  for (const auto& [key, count] : overlap) pairs.emplace_back(count, key.second, key.first);
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::make_pair(std::get<1>(a), std::get<2>(a)) < std::make_pair(std::get<1>(b), std::get<2>(b));
  });
  std::vector<std::optional<NodeId>> room_of(seg.rooms.size());
  std::set<NodeId> used;
  for (const auto& [count, room, j] : pairs) {
    if (room_of[j] || used.count(room)) continue;
    room_of[j] = room;
    used.insert(room);
  }
  for (auto& id : room_of)
    if (!id) id = dsg::NodeSymbol(dsg::layout::kRoomPrefix, next_room_index_++);

  for (NodeId place : seg.unassigned) assignPlace(graph, place, std::nullopt, touched);
  for (std::size_t j = 0; j < seg.rooms.size(); ++j)
    for (NodeId place : seg.rooms[j]) assignPlace(graph, place, room_of[j], touched);
  for (const auto& [room, children] : room_places_) touched.insert(room);
  last_segmentation_ = std::move(seg);
}

void RoomFinder::attachNewPlaces(dsg::SceneGraph& graph, const std::vector<NodeId>& pending,
                                 std::set<NodeId>& touched, RoomUpdateStats& stats) {
  core::ScopedTimer timer(timings_, "rooms/attach");
  std::set<NodeId> waiting(pending.begin(), pending.end());
  std::deque<NodeId> queue;
  for (NodeId place : pending)
    for (NodeId n : graph.neighbours(place))
      if (place_room_.count(n)) {
        queue.push_back(place);
        break;
      }
  while (!queue.empty()) {
    const NodeId place = queue.front();
    queue.pop_front();
    if (!waiting.count(place)) continue;
    std::map<NodeId, std::size_t> votes;
    for (NodeId n : graph.neighbours(place))
      if (auto it = place_room_.find(n); it != place_room_.end()) ++votes[it->second];
    if (votes.empty()) continue;
    const auto best = std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
      return a.second < b.second;  // first maximum: the lower room id
    });
    assignPlace(graph, place, best->first, touched);
    waiting.erase(place);
    ++stats.new_places;
    for (NodeId n : graph.neighbours(place))
      if (waiting.count(n)) queue.push_back(n);
  }
}

void RoomFinder::writeRooms(dsg::SceneGraph& graph, const std::set<NodeId>& touched) {
  for (NodeId room : touched) {
    auto it = room_places_.find(room);
    if (it == room_places_.end() || it->second.empty()) {
      if (it != room_places_.end()) room_places_.erase(it);
      graph.removeNode(room);
      continue;
    }
    writeRoomNode(graph, room);
  }
  for (NodeId room : touched)
    if (room_places_.count(room)) writeRoomEdges(graph, room);
}

void RoomFinder::writeRoomNode(dsg::SceneGraph& graph, NodeId room) {
  if (!graph.hasNode(room)) graph.addNode(dsg::layout::kRoomLayer, room, dsg::RoomNodeAttributes{});
  const std::set<NodeId>& children = room_places_.at(room);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (NodeId place : children) {
    graph.addEdge(room, place, {}, dsg::ParentPolicy::kReplace);  // no-op when present
    const auto& attrs = graph.getNode(place).attributes();
    const double r = [&] {
      const auto* p = graph.getNode(place).as<dsg::PlaceNodeAttributes>();
      return p ? p->distance : 0.0;
    }();
    sum += attrs.position;
    lo = lo.cwiseMin(attrs.position - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(attrs.position + Eigen::Vector3d::Constant(r));
  }
  const Eigen::Vector3d centroid = sum / static_cast<double>(children.size());
  // Snap into free space: the child place nearest to the centroid (first in id order on ties).
  Eigen::Vector3d snapped = centroid;
  double best = std::numeric_limits<double>::infinity();
  for (NodeId place : children) {
    const Eigen::Vector3d& p = graph.getNode(place).attributes().position;
    const double d = (p - centroid).squaredNorm();
    if (d < best) {
      best = d;
      snapped = p;
    }
  }
  auto* attrs = graph.getNode(room).as<dsg::RoomNodeAttributes>();
  attrs->position = snapped;
  attrs->color = roomColor(dsg::NodeSymbol(room).index());
  attrs->bounding_box.type = dsg::BoundingBox::Type::kAabb;
  attrs->bounding_box.center = 0.5 * (lo + hi);
  attrs->bounding_box.dimensions = hi - lo;
  attrs->bounding_box.rotation = Eigen::Quaterniond::Identity();
}

void RoomFinder::writeRoomEdges(dsg::SceneGraph& graph, NodeId room) {
  std::set<NodeId> adjacent;
  for (NodeId place : room_places_.at(room))
    for (NodeId n : graph.neighbours(place))
      if (auto it = place_room_.find(n); it != place_room_.end() && it->second != room)
        adjacent.insert(it->second);
  for (NodeId other : graph.neighbours(room))
    if (dsg::layout::isRoom(other) && !adjacent.count(other)) graph.removeEdge(room, other);
  for (NodeId other : adjacent) graph.addEdge(room, other);
}

void RoomFinder::writeBuilding(dsg::SceneGraph& graph) {
  const NodeId building = buildingId();
  if (room_places_.empty()) {
    graph.removeNode(building);
    return;
  }
  if (!graph.hasNode(building)) {
    dsg::SemanticNodeAttributes attrs;
    attrs.name = "building";
    graph.addNode(dsg::layout::kBuildingLayer, building, std::move(attrs));
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& [room, places] : room_places_) {
    graph.addEdge(building, room, {}, dsg::ParentPolicy::kReplace);
    sum += graph.getNode(room).attributes().position;
  }
  graph.getNode(building).attributes().position = sum / static_cast<double>(room_places_.size());
}

}  // namespace dsgx::rooms
