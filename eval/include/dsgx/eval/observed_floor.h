#pragma once
// Which part of each GT room's floor a run observed, derived from the files alone: the
// reconstructed mesh (the DSG's top-level `mesh` key, or the `mesh.ply` the front end writes)
// is projected from above onto a grid over each room polygon (definition in eval/README.md).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/eval/eval_config.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::eval {

// A triangle mesh in world coordinates [m] with an optional class per vertex.
struct ObservedMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
  // mesh::ClassId value per vertex (parallel to vertices), or empty; kUnlabelled = none.
  std::vector<std::uint16_t> classes;
  static constexpr std::uint16_t kUnlabelled = 0xFFFF;

  bool empty() const { return faces.empty(); }
};

// The DSG's mesh (labels read as mesh::ClassId values), or nullopt when it has none.
std::optional<ObservedMesh> observedMeshFromDsg(const dsg::SceneGraph& graph);

// Observed fraction in [0, 1] of each counted GT room's floor, by GT room id.
struct ObservedFloor {
  std::map<int, double> fraction_by_room;
  // 0 for a room that is absent.
  double fraction(int room_id) const;
};

// Rasterises `mesh` onto every counted room of `gt` (cells of cfg.floor_cell_m).
ObservedFloor observeFloor(const ObservedMesh& mesh, const mesh::GroundTruth& gt,
                           const EvalConfig& cfg);

}  // namespace dsgx::eval
