#pragma once
// Places on the driving-height frontier: where observed free space continues, unobserved, at
// the robot's body height (DsgPlanner's fallback before it declares no_candidates). Private to
// planner/src.
//
// Why: a candidate is an entity whose utility exceeds ε (50 nats = 72 unobserved voxels), and a
// place's sphere of influence is as wide as its distance to the nearest obstacle. A place in a
// doorway has a 0.3-0.45 m sphere (about 110-380 voxels of 0.10 m), and what lies beyond the
// door is no place yet (places grow only in observed free space), so a doorway into a room
// never seen holds 20-30 nats and is no candidate. Generated 60 m² office, `needed`, seed 0:
// the robot ended `no_candidates` at 123 s with the doorway places of Bathroom 1 at 20-28
// nats; with `objects` it entered that room at 186 s through a doorway place that happened to
// hold 52 nats. A frontier place is a candidate whatever its place's utility (worth its own
// frontier utility, DsgPlannerConfig::frontier_above_epsilon), so the planner does not stop
// while a passage leads to unobserved space at the height the robot drives in.
//
// A place is on the frontier when at least `min_voxels` voxels inside its sphere, at heights
// [floor + min_height_m, floor + max_height_m] (the robot's body, traversability.h's band),
// are unobserved and have an observed free face neighbour in x or y (log-odds below the prior,
// p < 0.5); a voxel centre is inside when within the radius of the centre. Only sideways
// neighbours count: the tall free space of a room leaves unobserved voxels above and below
// observed ones that no camera in the room sees (README, exploration) and that no robot drives
// into.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/traversability.h"
#include "dsgx/planner/tsp.h"
#include "dsgx/planner/viewpoints.h"

namespace dsgx::planner::detail {

struct FrontierBand {
  double floor_z_m = 0.0;
  double min_height_m = 0.3;  // above the floor [m]
  double max_height_m = 1.2;
};

// Driving-height frontier voxels inside the sphere (centre, radius_m).
std::size_t countFrontierVoxels(const places::VoxelMap& map, const Eigen::Vector3d& centre,
                                double radius_m, const FrontierBand& band);

struct FrontierPlace {
  dsg::NodeId id = 0;
  std::size_t voxels = 0;  // driving-height frontier voxels in its sphere
};

// The places of `graph` among `ids` with at least `min_voxels` frontier voxels, sorted by id.
std::vector<FrontierPlace> frontierPlaces(const dsg::SceneGraph& graph,
                                          const places::VoxelMap& map,
                                          const std::vector<dsg::NodeId>& ids,
                                          const FrontierBand& band, std::size_t min_voxels);

// A frontier cluster as a fallback target (DsgPlanner's frontier_source "clusters").
struct FrontierClusterTarget {
  dsg::NodeId place = 0;  // the place it attaches to: the candidate's node
  ViewTarget view;        // id = place; the sphere about the cluster's voxel centres
  std::vector<places::GlobalIndex> voxels;
};

// Each cluster attaches to paths.attachWithin(centroid, max_gap_m) (the place whose sphere
// holds the centroid horizontally, else the one whose sphere is nearest); per place the largest
// cluster is kept (ties: the first). The view sphere is centred on the centroid with the
// largest distance of a voxel centre from it plus half a voxel as radius, at least
// min_radius_m. Sorted by place id.
std::vector<FrontierClusterTarget> attachFrontierClusters(
    const std::vector<places::FrontierCluster>& clusters, const PlaceGraphPaths& paths,
    const places::GridGeometry& geometry, double max_gap_m, double min_radius_m);

// Which viewpoints of a frontier cluster count (frontier_source "clusters").
struct ClusterSight {
  int min_visible_voxels = 4;   // scored voxels the viewpoint's camera must see (0: any viewpoint)
  int max_scored_voxels = 150;  // the cluster's voxels are subsampled evenly to this many
};

// The first viewpoint the sampler gives `target` (the sector nearest the robot first; with
// `revisit` the last sector is passed over first, as ViewpointSampler::nextSector) whose camera
// (at the viewpoint's pitch, else the fixed one) sees at least sight.min_visible_voxels of the
// cluster's scored voxels (visibility.h: frustum, and a ray no occupied voxel blocks). A sector
// whose viewpoint sees fewer is marked visited. When no sector is left, `place_xy` (the
// attached place's centre, observed free space with the place's clearance), facing the
// target's centre at the fixed pitch, if its camera sees the cluster: a room seen only
// obliquely through its door is frontier no sector outside it sees, but the doorway place
// does. Nullopt otherwise: frontier that no viewpoint clears (behind furniture, under a
// table, in a gap between obstacles).
std::optional<ViewpointSample> observableViewpoint(
    ViewpointSampler& sampler, const ViewTarget& target,
    const std::vector<places::GlobalIndex>& voxels, const places::VoxelMap& map,
    const Eigen::Vector2d& robot_xy, double floor_z_m, double max_distance_m, bool revisit,
    const ClusterSight& sight, const std::optional<Eigen::Vector2d>& place_xy = std::nullopt);

// Where a frontier cluster opens onto unobserved space, looked into from the cluster itself
// (DsgPlanner's frontier_revisit "opening"). A cluster seen once from outside whose frontier
// persists is usually a doorway into a room never entered, looked at obliquely from the
// corridor: every sector's viewpoint stays in the corridor, and the room behind stays unseen.
// The opening's direction is the sum over the cluster's voxels of the offsets to their
// unobserved sideways neighbours (x, y), normalised; without any it is the direction
// `from_xy` (the attached place) -> the cluster's centroid. The pose faces that direction
// from the first point on the line centroid - s x direction, s = 0, step_m, ... up to
// max_setback_m [m] (back into the observed space), else on the line from the centroid towards
// `from_xy` (a door jamb behind a cluster just inside a room), where the robot fits
// (EsdfClearance::isFree); nullopt when none does.
struct Opening {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();   // of the cluster's voxel centres [m]
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit, towards the unobserved side
  double z_m = 0.0;                                      // the voxel centres' mean height [m]
};
// The cluster's opening (nullopt: no voxels, or no direction at all).
std::optional<Opening> openingOf(const std::vector<places::GlobalIndex>& voxels,
                                 const places::VoxelMap& map, const Eigen::Vector2d& from_xy);
struct OpeningRule {
  double step_m = 0.25;
  double max_setback_m = 1.0;
};
std::optional<Pose2> openingPose(const std::vector<places::GlobalIndex>& voxels,
                                 const places::VoxelMap& map, const EsdfClearance& clearance,
                                 double floor_z_m, const Eigen::Vector2d& from_xy,
                                 const OpeningRule& rule = {});

// How much unobserved space lies behind an opening (DsgPlanner's frontier_rank "opening"):
// `rays` horizontal rays at the opening's height, spread evenly over direction +- half_angle_rad
// (one ray: the direction itself), each walked in steps of one voxel from the centroid up to
// max_distance_m; the distinct unobserved voxels a ray crosses count, observed free ones are
// passed, the first occupied one ends the ray. A doorway into a room never seen counts most of
// its rays' length (13 rays x 30 voxels at 3 m); a hole under a table, closed by observed floor
// and furniture beyond, a few voxels per ray.
struct BehindRule {
  int rays = 13;
  double half_angle_rad = 1.5707963267948966;  // pi / 2: the half-plane in front
  double max_distance_m = 3.0;
};
std::size_t unobservedBehind(const Opening& opening, const places::VoxelMap& map,
                             const BehindRule& rule = {});

// The frontier fallback's order with frontier_order "gain_per_cost" (as the voxel-frontier
// baseline ranks its clusters): the viewpoints 1..n of `problem` by decreasing utility / (leg
// cost from the robot, node 0, + offset_m) (ties: the lower index). Unlike the TSP's open path,
// whose first leg may head for the far end of a sweep, the robot goes where the frontier pays
// most for its way: a doorway place beside it is not passed over for 1 500 s (office_600,
// seed 1, README).
std::vector<std::size_t> gainPerCostOrder(const TspProblem& problem, double offset_m);

}  // namespace dsgx::planner::detail
