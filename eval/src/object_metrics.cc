// Objects layer: one-to-one matches of DSG objects to GT objects of the same class whose
// centroids are within a distance (optimal assignment per class), and their centroid errors.
#include <algorithm>
#include <map>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/assignment.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/mesh/labels.h"
#include "eval_support.h"

namespace dsgx::eval {
namespace {

struct DsgObject {
  std::string class_name;
  Eigen::Vector3d centre;
};

// The node's `name` when it is a class of the label set, else the most probable class of its
// class_probabilities, else the name as it is (which matches no GT class).
std::string objectClass(const dsg::ObjectNodeAttributes& o) {
  if (mesh::findClass(o.name)) return o.name;
  const auto it = o.metadata.find(dsg::layout::keys::kClassProbabilities);
  if (it == o.metadata.end() || !it->is_object()) return o.name;
  std::string best = o.name;
  double best_p = -1.0;
  for (const auto& [name, p] : it->items())  // sorted keys: ties go to the first name
    if (p.is_number() && p.get<double>() > best_p) {
      best_p = p.get<double>();
      best = name;
    }
  return best;
}

// The bounding box's centre when it has one (the GT centroid is the centre of the bounds),
// else the `aabb` metadata's centre, else the node's position.
Eigen::Vector3d objectCentre(const dsg::ObjectNodeAttributes& o) {
  if (o.bounding_box.type != dsg::BoundingBox::Type::kInvalid) return o.bounding_box.center;
  const auto it = o.metadata.find(dsg::layout::keys::kAabb);
  if (it != o.metadata.end() && it->is_object() && it->contains("min") && it->contains("max")) {
    const auto& lo = (*it)["min"];
    const auto& hi = (*it)["max"];
    if (lo.is_array() && hi.is_array() && lo.size() == 3 && hi.size() == 3) {
      Eigen::Vector3d c;
      for (int k = 0; k < 3; ++k) c[k] = 0.5 * (lo[k].get<double>() + hi[k].get<double>());
      return c;
    }
  }
  return o.position;
}

std::vector<DsgObject> dsgObjects(const dsg::SceneGraph& graph) {
  std::vector<DsgObject> out;
  for (const dsg::NodeId id : graph.nodeIds(dsg::layout::kObjectLayer))
    if (const auto* o = graph.getNode(id).as<dsg::ObjectNodeAttributes>())
      out.push_back({objectClass(*o), objectCentre(*o)});
  return out;
}

}  // namespace

ObjectMetrics evaluateObjects(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                              const ObservedFloor& observed, const EvalConfig& cfg) {
  config::validateConfig(cfg, "eval");
  ObjectMetrics m;
  const std::vector<DsgObject> found = dsgObjects(graph);
  const std::set<int> explored = detail::exploredRooms(gt, observed, cfg);
  m.count = found.size();
  m.gt_count = gt.objects.size();
  std::vector<bool> gt_explored(gt.objects.size());
  for (std::size_t j = 0; j < gt.objects.size(); ++j) {
    const auto& o = gt.objects[j];
    const int room = o.room >= 0 ? o.room : detail::countedRoomAt(gt, o.centroid, cfg.room_z_tolerance_m);
    gt_explored[j] = explored.count(room) != 0;
    m.explored_gt_count += gt_explored[j];
  }
  // Per class (sorted), the indices of both sides.
  std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> by_class;
  for (std::size_t i = 0; i < found.size(); ++i) by_class[found[i].class_name].first.push_back(i);
  for (std::size_t j = 0; j < gt.objects.size(); ++j)
    by_class[gt.objects[j].class_name].second.push_back(j);

  std::size_t explored_matched = 0;
  double total_m = 0.0;
  for (const auto& [name, sides] : by_class) {
    const auto& [left, right] = sides;
    if (left.empty() || right.empty()) continue;
    CostMatrix cost(left.size(), std::vector<std::optional<double>>(right.size()));
    for (std::size_t a = 0; a < left.size(); ++a)
      for (std::size_t b = 0; b < right.size(); ++b) {
        const double d = (found[left[a]].centre - gt.objects[right[b]].centroid).norm();
        if (d <= cfg.object_match_max_distance_m) cost[a][b] = d;
      }
    for (const auto& [a, b] : optimalAssignment(cost)) {
      const double d = *cost[a][b];
      ++m.matched;
      explored_matched += gt_explored[right[b]];
      total_m += d;
      m.max_error_m = std::max(m.max_error_m, d);
    }
  }
  m.precision = detail::ratio(m.matched, m.count);
  m.coverage = detail::ratio(m.matched, m.gt_count);
  m.recall = detail::ratio(explored_matched, m.explored_gt_count);
  m.mean_error_m = m.matched ? total_m / static_cast<double>(m.matched) : 0.0;
  return m;
}

}  // namespace dsgx::eval
