#pragma once
// The voxel-frontier baseline (FUEL-like): frontier voxels of the occupancy map (FrontierExtractor),
// clustered and split (clusterFrontiers), one viewpoint per cluster on rings around it scored by
// the frontier voxels it sees (bestViewpoint); then
//   mode "cost_utility": the viewpoint maximising gain * exp(-lambda_per_m * path length), the
//     path length over the places graph (straight line x 1.5 where no place path exists);
//   mode "tsp": an open TSP tour from the robot over the clusters' viewpoints (leg costs from
//     the places graph, planner::tourProblem; plain shortest path, utility weight 0, as FUEL's
//     global tour), the first viewpoint of the tour.
// Viewpoints are tried in that order until the Navigator (shared with the DSG planner) finds a
// path. A frontier voxel that a goal was meant to observe and that is still a frontier after
// max_visits_per_voxel goals (reached or given up on) is ignored from then on: it cannot be seen
// from where the robot can stand (e.g. under furniture), and would otherwise attract it forever.
// Clusters are considered nearest first (straight-line distance of their centroid), at most
// max_clusters per decision, to bound the decision time on large maps.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/baselines/baseline_navigation.h"
#include "dsgx/baselines/frontier_viewpoints.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/planner/planner.h"

namespace dsgx::baselines {

struct VoxelFrontierConfig {
  std::string mode = "cost_utility";   // "cost_utility" | "tsp"
  double lambda_per_m = 0.25;          // path-length discount of cost_utility [1/m]
  int max_clusters = 40;               // clusters given a viewpoint per decision (nearest first)
  int max_navigation_attempts = 6;     // viewpoints tried in order until one is reachable
  int max_visits_per_voxel = 2;        // goals aimed at a frontier voxel before it is ignored
  // shouldReplan: re-decide when fewer than this fraction of the goal's seen voxels are still
  // frontiers (observed on the way).
  double replan_remaining_fraction = 0.25;
  places::FrontierConfig frontier;
  FrontierViewConfig views;

  template <class V>
  void declare(V& v) {
    using config::OneOf;
    using config::Range;
    v.field("mode", mode, "how the next cluster is chosen", OneOf{{"cost_utility", "tsp"}});
    v.field("lambda_per_m", lambda_per_m, "cost-utility path-length discount [1/m]",
            Range{0.0, 100.0});
    v.field("max_clusters", max_clusters, "clusters given a viewpoint per decision",
            Range{1, 100000});
    v.field("max_navigation_attempts", max_navigation_attempts,
            "viewpoints tried until one is reachable", Range{1, 1000});
    v.field("max_visits_per_voxel", max_visits_per_voxel,
            "goals aimed at a frontier voxel before it is ignored", Range{1, 1000});
    v.field("replan_remaining_fraction", replan_remaining_fraction,
            "re-decide below this fraction of the goal's frontier left", Range{0.0, 1.0});
    v.section("frontier", frontier);
    v.section("views", views);
  }
};

// One cluster's viewpoint as a candidate goal.
struct FrontierCandidate {
  ClusterViewpoint view;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::size_t cluster_voxels = 0;
  double path_length_m = 0.0;  // estimate from the robot (BaselineNavigation::pathLengthM)
  double score = 0.0;          // gain * exp(-lambda * path length)
};

// What the last decision saw.
struct FrontierDecisionInfo {
  places::FrontierUpdateStats extraction;
  std::size_t frontier_voxels = 0;  // after dropping ignored voxels
  std::size_t clusters = 0;
  std::size_t candidates = 0;       // clusters with a viewpoint
  std::size_t navigation_attempts = 0;
};

class VoxelFrontierPlanner : public planner::Planner {
 public:
  // Throws InputError naming "voxel_frontier.<key>" (or the shared sections' keys).
  VoxelFrontierPlanner(const VoxelFrontierConfig& config, const SharedSetup& shared,
                       core::Timings* timings = nullptr);

  std::string name() const override { return "voxel-frontier"; }
  planner::PlanResult plan(const planner::PlannerState& state,
                           const planner::TerminationCondition& stop) override;
  void goalFinished(const planner::PlannerState& state, bool reached) override;
  bool shouldReplan(const planner::PlannerState& state) override;

  // Extraction, clustering and one viewpoint per cluster (unordered scores filled in), by
  // cluster order. Used by plan() and by the random baseline.
  std::vector<FrontierCandidate> candidates(const planner::PlannerState& state,
                                            const planner::TerminationCondition& stop);
  // Tries the candidates in `order` (indices into `cands`) with the Navigator; the first
  // reachable one is the goal. Unreachable ones count as visits of their voxels.
  planner::PlanResult navigateInOrder(const planner::PlannerState& state,
                                      const std::vector<FrontierCandidate>& cands,
                                      const std::vector<std::size_t>& order, int max_attempts,
                                      const planner::TerminationCondition& stop);
  void countVisit(const std::vector<places::GlobalIndex>& seen);

  const VoxelFrontierConfig& config() const { return config_; }
  const FrontierDecisionInfo& lastDecision() const { return last_; }
  const places::FrontierExtractor& extractor() const { return extractor_; }

 private:
  std::vector<std::size_t> tspOrder(const planner::PlannerState& state,
                                    const std::vector<FrontierCandidate>& cands);

  VoxelFrontierConfig config_;
  core::Timings* timings_;
  BaselineNavigation navigation_;
  places::FrontierExtractor extractor_;
  std::map<places::GlobalIndex, int> visits_;  // goals aimed at each frontier voxel
  std::optional<FrontierCandidate> current_;
  FrontierDecisionInfo last_;
};

}  // namespace dsgx::baselines
