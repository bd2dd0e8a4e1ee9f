#pragma once
// The path of the leg the robot actually executes, in one of two navigation modes:
//
//  map (default): plan only on what was mapped. A* over the places graph gives a corridor of
//    place spheres from the place the start attaches to to the goal's. When every leg of the
//    corridor's own polyline (start, the places' centres, goal) is valid, that polyline,
//    shortcut greedily, is the path (place edges are observed-free straight lines; no
//    sampling). Otherwise OMPL's RRT-Connect plans in the plane inside that corridor (each
//    sphere widened by corridor_margin_m), a state
//    being valid when the ESDF column over it is observed and clear of the robot (EsdfClearance),
//    and OMPL's path simplifier shortens it. When the straight segment is valid it is used as is
//    (no sampling). The whole path is then checked for traversability over the places layer:
//    every point, at path_check_step_m, lies inside some place's sphere widened by
//    places_tolerance_m (the check the thesis left as future work). When OMPL fails, the
//    corridor's place edges whose straight line is not free are left out and A* is asked for
//    another corridor (max_corridor_reroutes; lazy edge checks as in Lazy PRM).
//  ground_truth: plan on the scene's true navigable footprint (as the thesis's simulator did):
//    the 8-connected shortest path of mesh::footprintPath, with collinear cells merged.
//
// Unreachable goals are statuses, never exceptions. Determinism: every OMPL object is made per
// call, the state sampler and the simplifier are seeded from `seed` with their own (local)
// generators and the nearest-neighbour structure is linear (no random pivots), so one input
// gives one path regardless of OMPL's global seed.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/traversability.h"

namespace dsgx::mesh {
struct GroundTruth;
}

namespace dsgx::planner {

struct NavigationConfig {
  std::string mode = "map";            // "map" | "ground_truth"
  double corridor_margin_m = 0.5;      // OMPL may leave the corridor's spheres by this much [m]
  // RRT-Connect stops at its first path, or after planning_iterations iterations: a count, not
  // a clock, so that a loaded machine plans the same paths as an idle one (same seed, same
  // trajectory). planning_time_s is only a safety cap on the wall time of one query [s].
  int planning_iterations = 5000;
  double planning_time_s = 5.0;
  double planner_range_m = 0.5;        // RRT-Connect's extension step [m]
  int simplify_steps = 200;            // vertex-reduction and shortcut attempts
  bool check_places_layer = true;      // map mode: check the whole path against the places
  double places_tolerance_m = 0.15;    // a path point may lie this far outside every sphere [m]
  double path_check_step_m = 0.05;     // spacing of the checked path points [m]
  // The robot's surroundings within this radius of the start count as free unless an observed
  // voxel says otherwise (EsdfClearance::isFreeOrUnknown): the camera, mounted above the robot
  // and pitched forward, never sees the floor column under and right around the robot [m].
  double start_unknown_free_radius_m = 1.0;
  // Under a place's sphere (observed free space at the sphere's height), unobserved voxels of
  // the column below count as free too, unless an observed voxel says otherwise: the camera
  // sees the floor band near the robot only from afar.
  bool unknown_free_in_places = true;
  // Map mode: when the start itself is not clear (the robot ended a leg a little closer to a
  // wall than the clearance, or noisy depth put an obstacle voxel next to it), the path begins
  // with a straight escape to the nearest clear point within this radius that never takes
  // the robot closer to an observed obstacle than it is; 0 turns the escape off [m].
  double start_escape_radius_m = 0.6;
  // Map mode: when OMPL finds no way through a corridor, its place edges whose straight line
  // is not free for the robot (the ESDF learnt of an obstacle after the places graph linked
  // them) are left out and A* gives another corridor, up to this many times (lazy edge
  // checks). apartment_3bed, quick, seed 1: four decisions in a row whose four legs all
  // failed `no_motion_plan` from one spot ended the run at 236 s; 0: off.
  int max_corridor_reroutes = 3;
  std::uint64_t seed = 1;

  template <class V>
  void declare(V& v) {
    using config::OneOf;
    using config::Range;
    v.field("mode", mode, "plan on the map or on the GT footprint",
            OneOf{{"map", "ground_truth"}});
    v.field("corridor_margin_m", corridor_margin_m, "OMPL region beyond the corridor [m]",
            Range{0.0, 10.0});
    v.field("planning_iterations", planning_iterations, "RRT-Connect iteration limit",
            Range{1, 10000000});
    v.field("planning_time_s", planning_time_s, "RRT-Connect wall-time safety cap [s]",
            Range{0.001, 600.0});
    v.field("planner_range_m", planner_range_m, "RRT-Connect extension step [m]",
            Range{0.01, 10.0});
    v.field("simplify_steps", simplify_steps, "simplifier attempts", Range{0, 100000});
    v.field("check_places_layer", check_places_layer, "check paths against the places layer");
    v.field("places_tolerance_m", places_tolerance_m,
            "distance a path point may lie outside every place sphere [m]", Range{0.0, 5.0});
    v.field("path_check_step_m", path_check_step_m, "spacing of checked path points [m]",
            Range{0.001, 1.0});
    v.field("unknown_free_in_places", unknown_free_in_places,
            "unobserved column voxels under a place sphere count as free");
    v.field("start_unknown_free_radius_m", start_unknown_free_radius_m,
            "around the start, unobserved space counts as free [m]", Range{0.0, 5.0});
    v.field("start_escape_radius_m", start_escape_radius_m,
            "escape to a clear point this near when the start is not clear (0: off) [m]",
            Range{0.0, 3.0});
    v.field("max_corridor_reroutes", max_corridor_reroutes,
            "corridors planned again without their blocked place edges (0: off)", Range{0, 100});
    v.field("seed", seed, "seed of OMPL's sampler and simplifier", Range{0, 4.2e9});
  }
};

enum class NavigationStatus {
  kOk,
  kStartNotFree,    // map: the start's ESDF column is not clear and no escape is found
  kGoalNotFree,     // map: the goal's ESDF column is not clear
  kNoPlacePath,     // map: an end attaches to no place, or no place path joins them
  kNoMotionPlan,    // map: OMPL found no valid path in the corridor in time
  kNotTraversable,  // map: the path leaves the places layer
  kNoFootprintPath, // ground_truth: no footprint path (or no ground truth given)
};

const char* toString(NavigationStatus status);

struct NavigationResult {
  NavigationStatus status = NavigationStatus::kNoPlacePath;
  std::vector<Eigen::Vector2d> waypoints;  // from start to goal inclusive; empty unless kOk
  double length_m = 0.0;
  std::vector<dsg::NodeId> corridor;       // map mode: the place path used
  bool used_sampling = false;              // map mode: OMPL ran (the straight line was blocked)
  std::string message;

  bool ok() const { return status == NavigationStatus::kOk; }
};

// What a plan reads; pointers that the mode needs must be non-null (`places` and `clearance`
// for map, `ground_truth` for ground_truth).
struct NavigationMaps {
  PlaceGraphPaths* places = nullptr;
  const EsdfClearance* clearance = nullptr;
  const mesh::GroundTruth* ground_truth = nullptr;
  double floor_z_m = 0.0;
};

class Navigator {
 public:
  // Throws InputError (key "navigation.<field>") on a bad config. Timers "planner/navigate",
  // "planner/navigate_ompl".
  explicit Navigator(NavigationConfig config, core::Timings* timings = nullptr);

  NavigationResult plan(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                        const NavigationMaps& maps) const;

  // Every point of the polyline, at path_check_step_m, lies within places_tolerance_m of a
  // place sphere (horizontally).
  bool onPlacesLayer(const std::vector<Eigen::Vector2d>& path, const PlaceGraphPaths& places) const;

  const NavigationConfig& config() const { return config_; }

 private:
  NavigationResult planOnMap(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             const NavigationMaps& maps) const;
  // Map mode, one corridor: its polyline shortcut greedily when every leg is free, else
  // RRT-Connect inside its spheres widened by corridor_margin_m (kNoMotionPlan on failure).
  NavigationResult planInCorridor(
      const Eigen::Vector2d& from, const Eigen::Vector2d& to, const PlacePath& corridor,
      const NavigationMaps& maps, const std::function<bool(const Eigen::Vector2d&)>& free,
      const std::function<bool(const Eigen::Vector2d&, const Eigen::Vector2d&)>& segmentFree)
      const;
  // Map mode: the nearest clear point within start_escape_radius_m of `from` reachable by a
  // straight line that never comes closer to an observed obstacle than `from` is.
  std::optional<Eigen::Vector2d> findEscape(const Eigen::Vector2d& from, const NavigationMaps& maps,
                                            const std::function<bool(const Eigen::Vector2d&)>& free) const;
  NavigationResult planOnFootprint(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                   const NavigationMaps& maps) const;

  NavigationConfig config_;
  core::Timings* timings_;
};

// Length of a polyline [m].
double polylineLength(const std::vector<Eigen::Vector2d>& path);

}  // namespace dsgx::planner
