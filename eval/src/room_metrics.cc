// Rooms layer: one-to-one matches of DSG rooms to counted GT rooms through their child places,
// room-room edges against the GT adjacency, labels of the matched rooms.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <utility>
#include <vector>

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

// Centres of each DSG room's child places (real places only), in the order of `rooms`.
std::vector<std::vector<Eigen::Vector3d>> placeCentres(const dsg::SceneGraph& graph,
                                                       const std::vector<dsg::NodeId>& rooms) {
  const auto places = detail::realPlaces(graph);
  const std::set<dsg::NodeId> place_set(places.begin(), places.end());
  std::vector<std::vector<Eigen::Vector3d>> out(rooms.size());
  for (std::size_t i = 0; i < rooms.size(); ++i)
    for (const dsg::NodeId c : graph.children(rooms[i]))
      if (place_set.count(c)) out[i].push_back(graph.getNode(c).attributes().position);
  return out;
}

// Fraction of `centres` inside GT room `r` (0 for no centres).
double fractionInside(const mesh::GtRoom& r, const std::vector<Eigen::Vector3d>& centres,
                      const EvalConfig& cfg) {
  std::size_t in = 0;
  for (const auto& p : centres) in += detail::insideRoom(r, p, cfg.room_z_tolerance_m);
  return detail::ratio(in, centres.size());
}

// GT room id matched to each matched DSG room.
std::map<dsg::NodeId, int> matchRooms(const std::vector<dsg::NodeId>& rooms,
                                      const std::vector<std::vector<Eigen::Vector3d>>& centres_of,
                                      const std::vector<const mesh::GtRoom*>& counted,
                                      const EvalConfig& cfg) {
  CostMatrix cost(rooms.size(), std::vector<std::optional<double>>(counted.size()));
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    const auto& centres = centres_of[i];
    if (centres.empty()) continue;
    for (std::size_t j = 0; j < counted.size(); ++j) {
      const double fraction = fractionInside(*counted[j], centres, cfg);
      if (fraction >= cfg.room_match_min_fraction) cost[i][j] = 1.0 - fraction;
    }
  }
  std::map<dsg::NodeId, int> match;
  for (const auto& [i, j] : optimalAssignment(cost)) match[rooms[i]] = counted[j]->id;
  return match;
}

// Unmatched DSG rooms that lie in a room the ground truth does not count (a terrace behind a
// door, a hall): at least `room_match_min_fraction` of their places inside one uncounted GT
// room. Such a room is neither right nor wrong, so it leaves precision's denominator, as the
// uncounted GT room leaves coverage's.
std::size_t countInUncounted(const std::vector<dsg::NodeId>& rooms,
                             const std::vector<std::vector<Eigen::Vector3d>>& centres_of,
                             const std::map<dsg::NodeId, int>& match, const mesh::GroundTruth& gt,
                             const EvalConfig& cfg) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    if (match.count(rooms[i])) continue;
    const auto& centres = centres_of[i];
    if (centres.empty()) continue;
    n += std::any_of(gt.rooms.begin(), gt.rooms.end(), [&](const mesh::GtRoom& r) {
      return !r.counted && fractionInside(r, centres, cfg) >= cfg.room_match_min_fraction;
    });
  }
  return n;
}

// GT edges: pairs of distinct counted rooms joined by a passable door or opening, directly or
// through uncounted rooms only (a hall or a balcony the ground truth does not count: a DSG
// that absorbs the hall into its neighbours rightly joins the rooms on either side of it).
std::set<RoomPair> gtRoomEdges(const mesh::GroundTruth& gt) {
  std::map<int, std::set<int>> passable;  // room id -> neighbours through passable openings
  for (const auto& a : gt.adjacency) {
    if (!a.passable || a.room_a == a.room_b) continue;
    if (!gt.findRoom(a.room_a) || !gt.findRoom(a.room_b)) continue;
    passable[a.room_a].insert(a.room_b);
    passable[a.room_b].insert(a.room_a);
  }
  const auto counted = [&](int id) { return gt.findRoom(id)->counted; };
  std::set<RoomPair> edges;
  for (const auto& r : gt.rooms) {
    if (!r.counted) continue;
    std::set<int> seen{r.id};
    std::vector<int> frontier{r.id};
    while (!frontier.empty()) {  // flood over uncounted rooms; stop at counted ones
      const int at = frontier.back();
      frontier.pop_back();
      for (const int next : passable[at]) {
        if (!seen.insert(next).second) continue;
        if (counted(next))
          edges.insert(roomPair(r.id, next));
        else
          frontier.push_back(next);
      }
    }
  }
  return edges;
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
  const auto centres_of = placeCentres(graph, rooms);
  const auto match = matchRooms(rooms, centres_of, counted, cfg);

  m.count = rooms.size();
  m.gt_count = counted.size();
  m.explored_gt_count = explored.size();
  m.matched = match.size();
  m.in_uncounted = countInUncounted(rooms, centres_of, match, gt, cfg);
  std::size_t explored_matched = 0, labels_right = 0;
  for (const auto& [node, gt_id] : match) {
    explored_matched += explored.count(gt_id);
    labels_right += normaliseLabel(dsgRoomLabel(graph.getNode(node))) ==
                    normaliseLabel(gt.findRoom(gt_id)->label);
  }
  m.precision = detail::ratio(m.matched, m.count - m.in_uncounted);
  m.coverage = detail::ratio(m.matched, m.gt_count);
  m.recall = detail::ratio(explored_matched, m.explored_gt_count);
  m.label_accuracy = detail::ratio(labels_right, m.matched);

  const std::set<RoomPair> gt_edges = gtRoomEdges(gt);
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
