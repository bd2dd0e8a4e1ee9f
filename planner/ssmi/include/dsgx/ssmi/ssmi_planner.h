#pragma once
// The SSMI baseline (Asgharivaskasi & Atanasov): exploration by semantic Shannon mutual
// information over a multi-class semantic octree. It shares the sensor, front end, DSG and
// navigation with dsgx's planner; only the decision differs, and it keeps its own map: every
// frame the loop integrates is also integrated into the semantic octree (observe()).
//
// The loop follows the published exploration node (ExistentialRobotics/SSMI,
// SSMI-Planning/src/ssmi_exploration/semantic_exploration_node.py and params/
// exploration_params.yaml; planner/ssmi/README.md says what is followed and what is not).
//
// One decision (plan()):
//  1. Frontiers: the octree projected on the 2D grid of the robot's height band, frontier
//     contours (frontier_grid.h) cut into pieces of max_frontier_cells, recomputed from the
//     map at every decision: a frontier lives as long as its cells are frontier cells. Each
//     gets one goal: its centroid snapped to the nearest grid-free cell within
//     goal_snap_radius_m where the robot fits (EsdfClearance, the navigation's own check).
//     A goal whose navigation failed on the way (goalFinished with reached = false away from
//     it) is blacklisted around blacklist_radius_m for blacklist_retry_s of simulated time,
//     and for good after max_goal_failures failures. Nothing else removes a frontier.
//  2. Paths: the shared Navigator (map mode: A* over places + OMPL; ground_truth mode: the
//     footprint) plans a path to each goal; unreachable goals are skipped for this decision
//     (tried again at the next, as the published node does), paths not longer than
//     min_candidate_path_m are no candidates (the published 0.2 m).
//  3. Information: camera poses along the path backwards from the goal every pose_spacing_m
//     (the published skip_pose: every 1000th A* cell, 500 m at its 0.5 m map, so in a
//     building the goal pose alone), heading along the path's leg (the goal's = its last
//     leg, as the published oriented A*); from each pose, rays through every
//     mi_pixel_stride-th pixel, in raster order, of the top mi_image_fraction of the image
//     (the published parameters: every 50th pixel of the top half) up to the sensor's range;
//     I(path) = sum of the rays' closed-form MI (mutual_information.h), evaluated on
//     run-length-encoded octree segments (use_rle; per cell otherwise).
//  4. Choice: score = I / max(path length, min_path_length_m) [nats / m]; the highest score
//     wins. This follows the paper, which chooses the path of maximum information per cost;
//     the published code divides by the pose count and takes the minimum of its score
//     instead — we do not follow it there. Cost is path length [m].
// Re-planning (shouldReplan): when the robot is within goal_check_radius_m of its goal (the
// published goal_check_radius), besides the loop's own triggers (the robot idle, an observed
// obstacle on the path ahead — the published node's "collision ahead").
// Status: kNoCandidates only when the map has no frontier left; when frontiers exist but none
// gives a candidate, the published fail-safe: a path to a random free grid cell (seeded by
// `seed` and the decision index), kUnreachable when that fails too.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/planner/navigator.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/traversability.h"
#include "dsgx/render/camera.h"
#include "dsgx/ssmi/frontier_grid.h"
#include "dsgx/ssmi/semantic_octree.h"

namespace dsgx::ssmi {

struct SsmiConfig {
  SemanticOctreeConfig octree;
  int integration_pixel_stride = 4;  // frames are integrated at every n-th pixel (rows, columns)
  double grid_min_height_m = 0.30;   // height band of the 2D projection, above the floor [m]
  double grid_max_height_m = 1.20;
  int min_frontier_cells = 5;        // smaller frontier contours are noise
  int max_frontier_cells = 30;       // longer contours are cut into pieces (0: never)
  int max_candidates = 0;            // frontiers evaluated per decision, largest first (0: all,
                                     // as published)
  double goal_snap_radius_m = 1.0;   // a goal is searched this far from a frontier's centroid [m]
  int mi_pixel_stride = 50;          // published: rays from every 50th pixel (raster order) ...
  double mi_image_fraction = 0.5;    // ... of the top half of the image
  double pose_spacing_m = 500.0;     // poses back from the goal along a path [m] (published:
                                     // 1000 A* cells of 0.5 m)
  double min_reach_probability = 1e-4;  // a ray's evaluation stops below this P(reach) [-]
  double min_information_nats = 0.0;    // candidates below carry no information [nats]
  double min_path_length_m = 0.5;    // cost floor of the information per cost [m]
  double min_candidate_path_m = 0.2; // shorter paths are no candidates (published) [m]
  double goal_check_radius_m = 0.5;  // the goal counts as reached this close (published) [m]
  double blacklist_radius_m = 0.5;   // goals this close to a failed one are blacklisted [m]
  double blacklist_retry_s = 30.0;   // a failed goal is retried after this simulated time [s]
  int max_goal_failures = 3;         // failures after which a goal is blacklisted for good
  bool failsafe_random_goal = true;  // published fail-safe: a random free cell when frontiers
                                     // exist but none is a candidate
  int failsafe_samples = 20;         // random cells tried by the fail-safe
  std::uint64_t seed = 0;            // of the fail-safe's cells (with the decision index)
  bool use_rle = true;               // evaluate MI on run-length-encoded segments

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.section("octree", octree);
    v.field("integration_pixel_stride", integration_pixel_stride,
            "integrate every n-th pixel of a frame", Range{1, 64});
    v.field("grid_min_height_m", grid_min_height_m, "lowest height of the 2D projection [m]",
            Range{0.0, 5.0});
    v.field("grid_max_height_m", grid_max_height_m, "highest height of the 2D projection [m]",
            Range{0.0, 5.0});
    v.field("min_frontier_cells", min_frontier_cells, "smallest frontier contour [cells]",
            Range{1, 100000});
    v.field("max_frontier_cells", max_frontier_cells, "longest frontier piece, 0 = uncut [cells]",
            Range{0, 100000});
    v.field("max_candidates", max_candidates, "frontiers evaluated per decision, 0 = all",
            Range{0, 100000});
    v.field("goal_snap_radius_m", goal_snap_radius_m, "goal search radius around a frontier [m]",
            Range{0.0, 10.0});
    v.field("mi_pixel_stride", mi_pixel_stride, "MI rays from every n-th pixel (raster order)",
            Range{1, 1 << 24});
    v.field("mi_image_fraction", mi_image_fraction, "MI rays from this top fraction of the image",
            Range{0.01, 1.0});
    v.field("pose_spacing_m", pose_spacing_m, "poses back from the goal along a path [m]",
            Range{0.05, 1e6});
    v.field("min_reach_probability", min_reach_probability,
            "a ray's evaluation stops below this reach probability", Range{0.0, 1.0});
    v.field("min_information_nats", min_information_nats, "least information of a candidate [nats]",
            Range{0.0, 1e9});
    v.field("min_path_length_m", min_path_length_m, "cost floor [m]", Range{0.01, 100.0});
    v.field("min_candidate_path_m", min_candidate_path_m, "shortest candidate path [m]",
            Range{0.0, 100.0});
    v.field("goal_check_radius_m", goal_check_radius_m, "goal reached this close: re-plan [m]",
            Range{0.0, 10.0});
    v.field("blacklist_radius_m", blacklist_radius_m, "blacklist radius around a failed goal [m]",
            Range{0.0, 10.0});
    v.field("blacklist_retry_s", blacklist_retry_s, "a failed goal is retried after this [s]",
            Range{0.0, 1e9});
    v.field("max_goal_failures", max_goal_failures, "failures before a goal is blacklisted for good",
            Range{1, 1000});
    v.field("failsafe_random_goal", failsafe_random_goal,
            "a random free cell when frontiers exist but none is a candidate");
    v.field("failsafe_samples", failsafe_samples, "random cells tried by the fail-safe",
            Range{1, 10000});
    v.field("seed", seed, "seed of the fail-safe's random cells", Range{0, 4.2e9});
    v.field("use_rle", use_rle, "evaluate MI on run-length-encoded segments");
  }
};

// The camera the MI rays are cast from (the factory fills it from the sensor and agent sections).
struct SsmiCamera {
  render::Intrinsics intrinsics;
  double max_range_m = 10.0;
  double camera_height_m = 1.0;   // above the floor [m]
  double camera_pitch_rad = 0.2;  // positive looks down
};

// What the planner shares with dsgx's (plannerConfig's sections).
struct SsmiNavigation {
  planner::NavigationConfig navigation;
  planner::PlaceGraphConfig place_graph;
  planner::ClearanceConfig clearance;
};

// One evaluated candidate of the last decision.
struct SsmiCandidate {
  Eigen::Vector2d frontier_centroid = Eigen::Vector2d::Zero();
  planner::Pose2 goal;
  std::vector<Eigen::Vector2d> path;
  double path_length_m = 0.0;
  double information_nats = 0.0;
  double score = 0.0;  // information per metre [nats / m]
  std::size_t rays = 0;
};

struct SsmiDecisionInfo {
  std::size_t frontiers = 0;
  std::size_t no_goal = 0;       // no free, clear cell near the centroid
  std::size_t blacklisted = 0;   // near a goal whose navigation failed (blacklist)
  std::size_t unreachable = 0;   // navigation failed
  std::size_t too_close = 0;     // path not longer than min_candidate_path_m
  bool failsafe = false;         // the goal is the fail-safe's random cell
  std::size_t rays = 0;          // MI rays cast in the decision
  std::vector<SsmiCandidate> candidates;  // evaluated, by decreasing score
};

// The camera rays of one pose: from the camera through every stride-th pixel, in raster
// order (row-major index 0, stride, 2 stride, ...), of the top floor(fraction x height) rows
// of the image, to the range's z-depth, in the world.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> informationRays(
    const SsmiCamera& camera, const planner::Pose2& pose, double floor_z_m, int stride, double fraction);

class SsmiPlanner : public planner::Planner {
 public:
  // Throws InputError naming "ssmi.<key>" (and the navigation sections' own prefixes).
  SsmiPlanner(const SsmiConfig& config, const SsmiCamera& camera, const SsmiNavigation& navigation,
              core::Timings* timings = nullptr);
  ~SsmiPlanner() override;

  std::string name() const override { return "ssmi"; }
  planner::PlanResult plan(const planner::PlannerState& state,
                           const planner::TerminationCondition& stop) override;
  // A goal left farther than goal_check_radius_m from the robot counts as failed.
  void goalFinished(const planner::PlannerState& state, bool reached) override;
  // True when the robot is within goal_check_radius_m of the current goal.
  bool shouldReplan(const planner::PlannerState& state) override;
  // Integrates the frame into the semantic octree (timer "ssmi/integrate").
  void observe(const render::Frame& frame) override;
  // CPU time of the octree's projection onto the 2D grid at the decisions so far [s]: the
  // published mapping node's work (it publishes the grid after every cloud), done here only
  // when a decision needs it.
  double decisionMapCpuS() const override { return projection_cpu_s_; }

  // Information of one pose [nats] and the number of rays cast.
  double poseInformation(const planner::Pose2& pose, double floor_z_m, std::size_t* rays = nullptr) const;
  // Information of a path (step 3) [nats]; sets `goal` (the path's end, heading of its last
  // leg) and adds the rays cast to `rays`.
  double pathInformation(const std::vector<Eigen::Vector2d>& path, double floor_z_m,
                         planner::Pose2& goal, std::size_t& rays) const;

  const SemanticOctree& octree() const { return octree_; }
  const SsmiDecisionInfo& lastDecision() const { return last_; }
  const SsmiConfig& config() const { return config_; }

 private:
  struct FailedGoal {
    Eigen::Vector2d xy;
    int failures = 0;
    double last_failure_s = 0.0;  // simulated time of the last failure [s]
  };
  bool blacklisted(const Eigen::Vector2d& goal, double sim_time_s) const;
  // The fail-safe: a path to a random free, clear grid cell; nullopt when none was found.
  std::optional<SsmiCandidate> failsafeGoal(const planner::PlannerState& state,
                                            const OccupancyGrid2D& grid,
                                            const planner::NavigationMaps& maps);
  std::optional<Eigen::Vector2d> snapGoal(const OccupancyGrid2D& grid, const Eigen::Vector2d& centroid,
                                          double floor_z_m) const;

  SsmiConfig config_;
  SsmiCamera camera_;
  SsmiNavigation navigation_config_;
  core::Timings* timings_;
  SemanticOctree octree_;
  planner::PlaceGraphPaths place_paths_;
  planner::Navigator navigator_;
  std::unique_ptr<planner::EsdfClearance> clearance_;
  const places::EsdfIntegrator* clearance_esdf_ = nullptr;
  std::vector<FailedGoal> failed_;
  std::optional<planner::Pose2> current_goal_;
  SsmiDecisionInfo last_;
  double projection_cpu_s_ = 0.0;
};

}  // namespace dsgx::ssmi
