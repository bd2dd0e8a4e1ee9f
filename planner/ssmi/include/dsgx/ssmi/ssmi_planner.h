#pragma once
// The SSMI baseline (Asgharivaskasi & Atanasov): exploration by semantic Shannon mutual
// information over a multi-class semantic octree. It shares the sensor, front end, DSG and
// navigation with dsgx's planner; only the decision differs, and it keeps its own map: every
// frame the loop integrates is also integrated into the semantic octree (observe()).
//
// One decision (plan()):
//  1. Frontiers: the octree projected on the 2D grid of the robot's height band, frontier
//     contours (frontier_grid.h) cut into pieces of max_frontier_cells; the largest
//     max_candidates, one goal each: the frontier's
//     centroid snapped to the nearest grid-free cell within goal_snap_radius_m where the robot
//     fits (EsdfClearance, the navigation's own check). Frontiers whose goal lies within
//     visited_radius_m of a goal already reached, or of one that failed max_goal_failures
//     times, are dropped (their unknown cells are not observable from where the robot stands).
//  2. Paths: the shared Navigator (map mode: A* over places + OMPL; ground_truth mode: the
//     footprint) plans a path to each goal; unreachable goals are skipped.
//  3. Information: camera poses along the path every pose_spacing_m (heading along the path)
//     and at the goal with goal_yaw_count headings (the best one counts and becomes the goal's
//     heading); from each pose, rays through every mi_pixel_stride-th pixel of the top
//     mi_image_fraction of the image (the published parameters: every 50th pixel, top half) up
//     to the sensor's range; I(path) = sum of the rays' closed-form MI (mutual_information.h),
//     evaluated on run-length-encoded octree segments (use_rle; per cell otherwise).
//  4. Choice: score = I / max(path length, min_path_length_m) [nats / m]; the highest score
//     wins. This follows the paper, which chooses the path of maximum information per cost;
//     the published code takes the minimum of its score instead — we do not follow it there.
//     Cost is path length [m], so that the decision-time comparison is not a matter of tuning.
// Status: kNoCandidates when no frontier (with a goal and I >= min_information_nats) is
// left; kUnreachable when frontiers exist but no goal could be reached.
#include <cstddef>
#include <memory>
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
  int max_candidates = 20;           // frontiers evaluated per decision, largest first
  double goal_snap_radius_m = 1.0;   // a goal is searched this far from a frontier's centroid [m]
  int mi_pixel_stride = 50;          // published: rays from every 50th pixel ...
  double mi_image_fraction = 0.5;    // ... of the top half of the image
  double pose_spacing_m = 1.0;       // camera poses along a path [m]
  int goal_yaw_count = 8;            // headings evaluated at the goal
  double min_reach_probability = 1e-4;  // a ray's evaluation stops below this P(reach) [-]
  double min_information_nats = 1.0;    // candidates below carry no information [nats]
  double min_path_length_m = 0.5;    // cost floor of the information per cost [m]
  double visited_radius_m = 0.5;     // frontier goals this close to a visited goal are dropped [m]
  int max_goal_failures = 2;         // failed navigations near a spot before it is dropped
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
    v.field("max_candidates", max_candidates, "frontiers evaluated per decision", Range{1, 1000});
    v.field("goal_snap_radius_m", goal_snap_radius_m, "goal search radius around a frontier [m]",
            Range{0.0, 10.0});
    v.field("mi_pixel_stride", mi_pixel_stride, "MI rays from every n-th pixel", Range{1, 4096});
    v.field("mi_image_fraction", mi_image_fraction, "MI rays from this top fraction of the image",
            Range{0.01, 1.0});
    v.field("pose_spacing_m", pose_spacing_m, "camera poses along a path [m]", Range{0.05, 100.0});
    v.field("goal_yaw_count", goal_yaw_count, "headings evaluated at the goal", Range{1, 64});
    v.field("min_reach_probability", min_reach_probability,
            "a ray's evaluation stops below this reach probability", Range{0.0, 1.0});
    v.field("min_information_nats", min_information_nats, "least information of a candidate [nats]",
            Range{0.0, 1e9});
    v.field("min_path_length_m", min_path_length_m, "cost floor [m]", Range{0.01, 100.0});
    v.field("visited_radius_m", visited_radius_m, "drop frontier goals near visited goals [m]",
            Range{0.0, 10.0});
    v.field("max_goal_failures", max_goal_failures, "failed navigations before a spot is dropped",
            Range{1, 1000});
    v.field("use_rle", use_rle, "evaluate MI on run-length-encoded octree segments");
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
  std::size_t dropped = 0;       // near a visited or failed goal
  std::size_t unreachable = 0;   // navigation failed
  std::size_t rays = 0;          // MI rays cast in the decision
  std::vector<SsmiCandidate> candidates;  // evaluated, by decreasing score
};

// The camera rays of one pose: from the camera through every stride-th pixel of the top
// `fraction` of the image, to the range's z-depth, in the world.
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
  void goalFinished(const planner::PlannerState& state, bool reached) override;
  // Integrates the frame into the semantic octree (timer "ssmi/integrate").
  void observe(const render::Frame& frame) override;

  // Information of one pose [nats] and the number of rays cast.
  double poseInformation(const planner::Pose2& pose, double floor_z_m, std::size_t* rays = nullptr) const;
  // Information of a path (step 3) [nats]; sets `goal` (the path's end, best heading) and adds
  // the rays cast to `rays`.
  double pathInformation(const std::vector<Eigen::Vector2d>& path, double floor_z_m,
                         planner::Pose2& goal, std::size_t& rays) const;

  const SemanticOctree& octree() const { return octree_; }
  const SsmiDecisionInfo& lastDecision() const { return last_; }
  const SsmiConfig& config() const { return config_; }

 private:
  struct Spot {
    Eigen::Vector2d xy;
    int failures = 0;
    bool reached = false;
  };
  bool dropped(const Eigen::Vector2d& goal) const;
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
  std::vector<Spot> spots_;
  std::optional<planner::Pose2> current_goal_;
  SsmiDecisionInfo last_;
};

}  // namespace dsgx::ssmi
