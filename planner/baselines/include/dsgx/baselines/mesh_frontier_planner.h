#pragma once
// The mesh-frontier baseline (the thesis's "cost-utility" agent). Per decision:
//  1. the mesh: the front end's reconstructed mesh (PlannerState::mesh, the same mesh every
//     planner's run writes as mesh.ply), welded — it is shared, not rebuilt, so the baseline's
//     decision time holds only its own work;
//  2. frontier points: vertices on boundary edges of the mesh welded within weld_epsilon_m
//     (mesh_frontier.h; the deviation from the thesis's "vertices in one triangle" is explained
//     there), at min_height_m..max_height_m above the floor;
//  3. Euclidean clusters of those points (cluster_tolerance_m, min_cluster_points);
//  4. choice: the cluster maximising  size - lambda_points_per_m * path length  (path length over
//     the places graph, straight line x 1.5 when the places do not join). We use the difference
//     rather than size / cost: a ratio explodes for clusters next to the robot (cost -> 0), so
//     small nearby slivers would always win; the difference trades points for metres at a fixed
//     rate, which is what "cost-utility" weighs;
//  5. goal: a viewpoint looking at the cluster's centroid, on rings around it (view_radii_m),
//     in observed free space with the robot's clearance, with the centroid in the camera's
//     frustum and in line of sight; the nearest such ring point to the robot. Clusters without
//     one are skipped; candidates are tried in score order until the Navigator finds a path.
// Frontier points a goal was meant to observe and that are still on the border after
// max_visits_per_point goals are ignored (keyed by the voxel that contains them).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/baselines/baseline_navigation.h"
#include "dsgx/baselines/mesh_frontier.h"
#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/places/index.h"
#include "dsgx/planner/planner.h"

namespace dsgx::baselines {

struct MeshFrontierConfig {
  double weld_epsilon_m = 1e-4;        // vertices closer than this are one vertex [m]
  double min_height_m = 0.1;           // frontier points at these heights above the floor [m]
  double max_height_m = 2.0;
  double cluster_tolerance_m = 0.15;   // Euclidean clustering distance [m]
  int min_cluster_points = 10;         // smaller clusters are dropped
  double lambda_points_per_m = 5.0;    // points one metre of path is worth
  std::vector<double> view_radii_m = {1.0, 1.5, 2.0, 2.5};  // goal rings around the centroid [m]
  int samples_per_ring = 12;
  int max_clusters = 40;               // clusters given a viewpoint per decision (best first)
  int max_navigation_attempts = 6;
  int max_visits_per_point = 2;
  std::uint64_t seed = 1;              // ring phases

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("weld_epsilon_m", weld_epsilon_m, "vertex weld distance [m]", Range{0.0, 1.0});
    v.field("min_height_m", min_height_m, "lowest frontier point above the floor [m]",
            Range{-1.0, 10.0});
    v.field("max_height_m", max_height_m, "highest frontier point above the floor [m]",
            Range{-1.0, 10.0});
    v.field("cluster_tolerance_m", cluster_tolerance_m, "Euclidean clustering distance [m]",
            Range{1e-3, 10.0});
    v.field("min_cluster_points", min_cluster_points, "smallest kept cluster", Range{1, 1000000});
    v.field("lambda_points_per_m", lambda_points_per_m, "frontier points one metre is worth",
            Range{0.0, 1e6});
    v.field("view_radii_m", view_radii_m, "goal ring radii around a centroid [m]",
            Range{0.05, 100.0});
    v.field("samples_per_ring", samples_per_ring, "goal samples per ring", Range{1, 360});
    v.field("max_clusters", max_clusters, "clusters given a viewpoint per decision",
            Range{1, 100000});
    v.field("max_navigation_attempts", max_navigation_attempts,
            "goals tried until one is reachable", Range{1, 1000});
    v.field("max_visits_per_point", max_visits_per_point,
            "goals aimed at a frontier point before it is ignored", Range{1, 1000});
    v.field("seed", seed, "seed of the ring phases", Range{0, 1.8e19});
  }
};

struct MeshFrontierCluster {
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

// Steps 1-3 on a mesh: boundary points in the height band, clustered.
std::vector<MeshFrontierCluster> meshFrontierClusters(const IndexedMesh& mesh,
                                                      const MeshFrontierConfig& config,
                                                      double floor_z_m);

class MeshFrontierPlanner : public planner::Planner {
 public:
  // Throws InputError naming "mesh_frontier.<key>".
  MeshFrontierPlanner(const MeshFrontierConfig& config, const SharedSetup& shared,
                      core::Timings* timings = nullptr);

  std::string name() const override { return "mesh-frontier"; }
  planner::PlanResult plan(const planner::PlannerState& state,
                           const planner::TerminationCondition& stop) override;
  void goalFinished(const planner::PlannerState& state, bool reached) override;

  const MeshFrontierConfig& config() const { return config_; }

 private:
  IndexedMesh currentMesh(const planner::PlannerState& state);
  std::optional<planner::Pose2> viewpointFor(const MeshFrontierCluster& cluster,
                                             const planner::PlannerState& state);
  places::GlobalIndex keyOf(const Eigen::Vector3d& p) const;

  MeshFrontierConfig config_;
  core::Timings* timings_;
  BaselineNavigation navigation_;
  double voxel_size_m_ = 0.1;
  std::map<places::GlobalIndex, int> visits_;
  std::vector<places::GlobalIndex> current_keys_;
};

}  // namespace dsgx::baselines
