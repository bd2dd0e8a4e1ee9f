#pragma once
// The interface every exploration strategy implements (dsgx's scene-graph planner and the
// baselines), so that the exploration loop, `dsgx explore` and `dsgx compare` treat them alike:
// the loop owns the world (sensor, front end, scene graph, agent) and hands a planner a
// read-only view of it; the planner returns a status and, when it found one, a goal and the
// path to it. Only the decision differs between strategies.
//
// As in OMPL, a planner is given a termination condition that it polls while deciding; it
// returns kAborted when the condition fired before it decided.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/esdf_integrator.h"
#include "dsgx/places/frontier_layer.h"
#include "dsgx/places/mesh_integrator.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/spectral/agent_graph.h"

namespace dsgx::mesh {
struct GroundTruth;
}
namespace dsgx::render {
struct Frame;
}

namespace dsgx::planner {

// A ground robot's pose on the floor: position [m] and heading [rad], world frame.
struct Pose2 {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

// A place to go and look from: the robot pose and the entity it is meant to observe.
struct Viewpoint {
  Pose2 pose;
  dsg::NodeId target = 0;  // the DSG entity (place, object, room) it serves; 0 when none
  double utility = 0.0;    // the target's utility when chosen
};

// What a planner may read when deciding. Pointers are never null except `ground_truth`,
// which is set only in the `ground_truth` navigation mode, `agent_graph` (the robot's
// pose graph, for the trajectory term), null when the loop keeps none, and `mesh` (the front
// end's reconstructed mesh, current after every meshing frame), null when none is kept.
struct PlannerState {
  const dsg::SceneGraph* graph = nullptr;
  const places::VoxelMap* map = nullptr;
  const places::EsdfIntegrator* esdf = nullptr;
  const mesh::GroundTruth* ground_truth = nullptr;
  const spectral::AgentGraph* agent_graph = nullptr;
  const places::MeshIntegrator* mesh = nullptr;
  // The voxels behind the graph's frontier nodes (layout::kFrontierLayer); null: none.
  const places::FrontierLayer* frontiers = nullptr;
  Pose2 robot;
  double floor_z_m = 0.0;        // floor height under the robot [m]
  double sim_time_s = 0.0;       // simulated time since the start [s]
  std::uint64_t decision_index = 0;  // 0 for the first decision of a run
};

// Polled while deciding; true = stop now (e.g. the decision's CPU-time budget ran out).
using TerminationCondition = std::function<bool()>;

enum class PlannerStatus {
  kGoalFound,     // `goal` and `path` are set
  kNoCandidates,  // nothing left worth visiting: exploration is complete for this planner
  kUnreachable,   // candidates exist but none can be reached from the robot
  kAborted,       // the termination condition fired before a decision
};

const char* toString(PlannerStatus status);

struct PlanResult {
  PlannerStatus status = PlannerStatus::kNoCandidates;
  Viewpoint goal;
  // Waypoints from the robot's position to the goal (inclusive), collision-checked by the
  // planner for its navigation mode.
  std::vector<Eigen::Vector2d> path;
  // The planner's intended order of further goals after `goal` (may be empty); drawn in map.png.
  std::vector<Viewpoint> tour;
  std::string message;  // why, in a sentence, for logs and summary.json
  // Camera pitch to look from the goal [rad], positive down (the agent tilts to it on
  // arrival); nullopt = the agent's fixed driving pitch (agent.camera_pitch_rad).
  std::optional<double> goal_pitch_rad;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual PlanResult plan(const PlannerState& state, const TerminationCondition& stop) = 0;
  // Called when the robot reached (reached = true) or gave up on (false) the last goal.
  virtual void goalFinished(const PlannerState& state, bool reached) {}
  // Polled by the loop while the robot travels to the current goal (about once per simulated
  // second): true when the goal is no longer worth reaching (e.g. its target was observed on
  // the way), which triggers a new decision. Counted as decision time.
  virtual bool shouldReplan(const PlannerState& state) { return false; }
  // Called by the loop after every frame the front end integrated, with that frame (its pose
  // is frame.T_world_sensor): for strategies that keep a map of their own (SSMI's semantic
  // octree). Not counted as decision time.
  virtual void observe(const render::Frame& frame) {}
  // Of the decision time so far, the deciding thread's CPU time spent on the strategy's own
  // map work that its published system does per map update, outside the decision (SSMI's
  // octree projected onto the 2D grid; its mapping node publishes that grid after every
  // cloud) [s]. Still counted as decision time; reported apart so both accountings can be
  // read (summary.json `decision_map_time_s`). Zero for planners without such work.
  virtual double decisionMapCpuS() const { return 0.0; }
};

}  // namespace dsgx::planner
