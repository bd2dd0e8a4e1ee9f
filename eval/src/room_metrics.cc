// Rooms layer: one-to-one matches of DSG rooms to counted GT rooms through their child places,
// room-room edges against the GT adjacency, labels of the matched rooms.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <utility>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/assignment.h"
#include "dsgx/eval/metrics.h"
#include "eval_support.h"

namespace dsgx::eval {
namespace {

using RoomPair = std::pair<int, int>;  // GT room ids, smaller first

RoomPair roomPair(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// Lower case, spaces and hyphens as underscores: "Living room" == "living_room".
std::string normaliseLabel(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (c == ' ' || c == '-') c = '_';
  }
  return s;
}

std::string dsgRoomLabel(const dsg::Node& node) {
  if (const auto* s = node.as<dsg::SemanticNodeAttributes>(); s && !s->name.empty()) return s->name;
  const auto& md = node.attributes().metadata;
  const auto it = md.find(dsg::layout::keys::kRoomLabel);
  return it != md.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// GT room id matched to each matched DSG room.
std::map<dsg::NodeId, int> matchRooms(const dsg::SceneGraph& graph,
                                      const std::vector<dsg::NodeId>& rooms,
                                      const std::vector<const mesh::GtRoom*>& counted,
                                      const EvalConfig& cfg) {
  const auto places = detail::realPlaces(graph);
  const std::set<dsg::NodeId> place_set(places.begin(), places.end());
  CostMatrix cost(rooms.size(), std::vector<std::optional<double>>(counted.size()));
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    std::vector<Eigen::Vector3d> centres;
    for (const dsg::NodeId c : graph.children(rooms[i]))
      if (place_set.count(c)) centres.push_back(graph.getNode(c).attributes().position);
    if (centres.empty()) continue;
    for (std::size_t j = 0; j < counted.size(); ++j) {
      std::size_t in = 0;
      for (const auto& p : centres) in += detail::insideRoom(*counted[j], p, cfg.room_z_tolerance_m);
      const double fraction = detail::ratio(in, centres.size());
      if (fraction >= cfg.room_match_min_fraction) cost[i][j] = 1.0 - fraction;
    }
  }
  std::map<dsg::NodeId, int> match;
  for (const auto& [i, j] : optimalAssignment(cost)) match[rooms[i]] = counted[j]->id;
  return match;
}

}  // namespace

RoomMetrics evaluateRooms(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                          const ObservedFloor& observed, const EvalConfig& cfg) {
  config::validateConfig(cfg, "eval");
  RoomMetrics m;
  const std::vector<dsg::NodeId> rooms = graph.nodeIds(dsg::layout::kRoomLayer);
  std::vector<const mesh::GtRoom*> counted;
  for (const auto& r : gt.rooms)
    if (r.counted) counted.push_back(&r);
  const std::set<int> explored = detail::exploredRooms(gt, observed, cfg);
  const auto match = matchRooms(graph, rooms, counted, cfg);

  m.count = rooms.size();
  m.gt_count = counted.size();
  m.explored_gt_count = explored.size();
  m.matched = match.size();
  std::size_t explored_matched = 0, labels_right = 0;
  for (const auto& [node, gt_id] : match) {
    explored_matched += explored.count(gt_id);
    labels_right += normaliseLabel(dsgRoomLabel(graph.getNode(node))) ==
                    normaliseLabel(gt.findRoom(gt_id)->label);
  }
  m.precision = detail::ratio(m.matched, m.count);
  m.coverage = detail::ratio(m.matched, m.gt_count);
  m.recall = detail::ratio(explored_matched, m.explored_gt_count);
  m.label_accuracy = detail::ratio(labels_right, m.matched);

  // GT edges: passable adjacencies between two distinct counted rooms.
  std::set<RoomPair> gt_edges;
  for (const auto& a : gt.adjacency) {
    const auto* ra = gt.findRoom(a.room_a);
    const auto* rb = gt.findRoom(a.room_b);
    if (a.passable && ra && rb && ra->counted && rb->counted && a.room_a != a.room_b)
      gt_edges.insert(roomPair(a.room_a, a.room_b));
  }
  const auto dsg_edges = graph.intraLayerEdges(dsg::layout::kRoomLayer);
  std::set<RoomPair> found;
  std::size_t between_matched = 0, correct = 0;
  for (const auto& e : dsg_edges) {
    const auto a = match.find(e.lo), b = match.find(e.hi);
    if (a == match.end() || b == match.end()) continue;
    ++between_matched;
    const RoomPair p = roomPair(a->second, b->second);
    if (gt_edges.count(p)) {
      ++correct;
      found.insert(p);
    }
  }
  std::size_t gt_explored = 0, found_explored = 0;
  for (const auto& p : gt_edges) {
    if (!explored.count(p.first) || !explored.count(p.second)) continue;
    ++gt_explored;
    found_explored += found.count(p);
  }
  m.edges = dsg_edges.size();
  m.gt_edges = gt_edges.size();
  m.connectivity_precision = detail::ratio(correct, between_matched);
  m.connectivity_recall = detail::ratio(found_explored, gt_explored);
  return m;
}

}  // namespace dsgx::eval
