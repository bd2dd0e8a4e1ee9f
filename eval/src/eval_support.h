#pragma once
// Helpers shared by the metric groups (private to eval/).
#include <cstddef>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/eval/eval_config.h"
#include "dsgx/eval/observed_floor.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::eval::detail {

// num / den, or 0 when den is 0.
inline double ratio(std::size_t num, std::size_t den) {
  return den ? static_cast<double>(num) / static_cast<double>(den) : 0.0;
}

// True when p is inside the room's polygon and z-range widened by tol_m.
inline bool insideRoom(const mesh::GtRoom& room, const Eigen::Vector3d& p, double tol_m) {
  return room.polygon.size() >= 3 && p.z() >= room.z_min_m - tol_m &&
         p.z() <= room.z_max_m + tol_m && mesh::pointInPolygon(room.polygon, p.head<2>());
}

// The id of the first counted GT room (file order) containing p, or -1.
inline int countedRoomAt(const mesh::GroundTruth& gt, const Eigen::Vector3d& p, double tol_m) {
  for (const auto& r : gt.rooms)
    if (r.counted && insideRoom(r, p, tol_m)) return r.id;
  return -1;
}

// Place nodes of the places layer that are real places (not frontier placeholders), sorted.
inline std::vector<dsg::NodeId> realPlaces(const dsg::SceneGraph& graph) {
  std::vector<dsg::NodeId> out;
  for (const dsg::NodeId id : graph.nodeIds(dsg::LayerKey(dsg::LayerId::kPlaces))) {
    const auto* p = graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    if (p && p->real_place) out.push_back(id);
  }
  return out;
}

// Ids of the counted GT rooms whose observed floor fraction reaches the threshold.
inline std::set<int> exploredRooms(const mesh::GroundTruth& gt, const ObservedFloor& observed,
                                   const EvalConfig& cfg) {
  std::set<int> out;
  for (const auto& r : gt.rooms)
    if (r.counted && observed.fraction(r.id) >= cfg.explored_min_floor_fraction) out.insert(r.id);
  return out;
}

}  // namespace dsgx::eval::detail
