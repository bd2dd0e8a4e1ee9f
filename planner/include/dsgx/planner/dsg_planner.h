#pragma once
// dsgx's exploration strategy: the robot decides where to go by reasoning over the scene graph
// itself (thesis Chapter 7); a frontier test of its places is only the fallback of step 6.
//
// One decision (plan()):
//  1. Utility: UtilityEvaluator::update over the DSG and the occupancy map (incremental); the
//     candidates are the places and objects whose own utility exceeds ε.
//  2. Room (hierarchical choice): candidates are grouped by room (a candidate's room is its
//     place's parent room; an object's is its place's; candidates without a room form one
//     group). room_choice "myopic" takes the group of the highest aggregated utility; "tsp"
//     orders the groups by a TSP over group utilities and distances (beyond the thesis) and
//     takes the first. With finish_room, the group of the previous goal is kept while it has
//     candidates.
//  3. Viewpoints: for the max_viewpoints best candidates of the group, ViewpointSampler puts a
//     viewpoint in the sector nearest the robot (capped at the room's extent); a target the
//     robot already visited that still has utility gets the next sector (passive visibility);
//     a target whose sectors are all used or blacklisted, or that was given
//     max_visits_per_target viewpoints (its remaining voxels are not observable from where the
//     robot can stand), is dropped for good. Visits, sectors and drops are kept by where the
//     target is, not by its node id (target_memory.h): re-extraction gives places new ids at
//     the same spot, and id-keyed visits let the robot revisit one room's unobservable voxels
//     until the budget ran out.
//  4. Order: TSP (Held–Karp up to tsp.exact_max_nodes) over the robot and the viewpoints; leg
//     costs from shortest paths over the places graph (PlaceGraphPaths, cached) plus turning;
//     with w_trajectory > 0 each viewpoint's utility gains w_trajectory × the relative D-opt
//     change of the agent pose graph along the path to it (spectral module, low-rank update).
//  5. Path: the Navigator plans the first leg only (map mode: A* over places + OMPL in the
//     ESDF; ground_truth mode: the footprint). If it fails, the next viewpoint in the order is
//     tried (max_navigation_attempts); the failed target's sector is blacklisted.
//  Stalled rooms (opt-in, room_stall_window_s > 0, room_progress.h): a room whose utility fell by
//     less than room_stall_min_drop_fraction over room_stall_window_s of simulated time spent
//     in it is tried only after the other rooms and the fallback of step 6 (its residue is
//     what no reachable viewpoint removes), until its utility regrows.
//  6. Fallback (frontier_fallback): when no candidate above ε gives a reachable viewpoint, the
//     driving-height frontier (free space continuing unobserved at the robot's body height)
//     gives candidates whatever their place's utility, each worth its own frontier utility
//     (frontier_above_epsilon: above ε): by default (frontier_source "clusters") the
//     DSG's frontier nodes (places/frontier_layer.h: the map's driving-height frontier voxels
//     clustered by the DSG builder), each attached to its nearest place and looked at as the
//     sphere about its voxels, from a viewpoint whose camera sees at least
//     frontier_min_visible_voxels of them (else from the place itself, else the cluster is
//     dropped; visibility.h); with "places" the places with frontier inside their sphere
//     (dsg_planner_frontier.h). They go through steps 3-5 in one group ranked by their
//     frontier voxels (frontier_rank "voxels"; "room": through step 2 by their own utility);
//     such a goal is replanned once its cluster (or place) no longer borders unobserved space. Only when none is left is
//     the answer no_candidates: a doorway place into a room never seen holds 20-30 nats,
//     under ε, and a run stopped there.
//  Coarse pass (coarse_epsilon_nats, dsgx's addition): steps 2-5 run first over the candidates
//     above the coarse threshold only, then the fallback over the places at or under it, then
//     steps 2-5 over the candidates between ε and the threshold: new space before residues.
//  Retry (retry_min_growth_fraction): before answering no_candidates, once the map has grown
//     since the last retry, the dropped targets, visit counts and sector blacklists are
//     forgotten and the decision is made again.
// The chosen goal and the rest of the order are returned (PlanResult::tour).
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/places/frontier_layer.h"
#include "dsgx/places/index.h"
#include "dsgx/planner/navigator.h"
#include "dsgx/planner/place_paths.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/traversability.h"
#include "dsgx/planner/tsp.h"
#include "dsgx/planner/utility.h"
#include "dsgx/planner/viewpoints.h"
#include "dsgx/spectral/hallucination.h"

namespace dsgx::planner {

namespace detail {
class TargetMemory;    // target_memory.h
struct FrontierBand;   // dsg_planner_frontier.h
class RoomProgress;    // room_progress.h
}

struct DsgPlannerConfig {
  UtilityConfig utility;
  ViewpointConfig viewpoints;
  TspConfig tsp;
  NavigationConfig navigation;
  PlaceGraphConfig place_graph;
  ClearanceConfig clearance;
  spectral::HallucinationConfig hallucination;
  std::string room_choice = "myopic";  // "myopic" | "tsp"
  bool finish_room = false;            // keep the current room while it has candidates
  int max_viewpoints = 12;             // viewpoints ordered per decision
  int max_navigation_attempts = 4;     // viewpoints tried in order until one is reachable
  int max_visits_per_target = 1;       // viewpoints given to one entity before it is dropped
  // A candidate is the target of an earlier visit (same kind: place or object) when their
  // centres are closer than target_match_distance_m or than target_match_radius_fraction x
  // the smaller radius (1: each centre inside the other's sphere); 0.5 m = the places'
  // compression distance, within which re-extraction moves a place. Generated 80 m² office,
  // quick profile, 300 s: with 1, 104 s in the room that took 240 s with id-keyed visits,
  // three rooms entered instead of two, objects coverage 0.52 -> 0.70 (0.52 with 0.5).
  double target_match_distance_m = 0.5;
  double target_match_radius_fraction = 1.0;
  // Before declaring no_candidates, the driving-height frontier (frontier_source) gives
  // candidates whatever their place's utility: a doorway place into a room never seen holds
  // 20-30 nats, under ε (dsg_planner_frontier.h), while its frontier is worth more.
  // frontier_min_voxels: frontier voxels that make a place a frontier place ("places"), and
  // that keep a frontier goal alive.
  bool frontier_fallback = true;
  int frontier_min_voxels = 5;
  // A frontier candidate's own utility [nats]: log 2 for each of its driving-height frontier
  // voxels (each borders unobserved space), plus with frontier_rank "opening" log 2 for each
  // unobserved voxel behind its opening. With frontier_above_epsilon it must exceed
  // utility.epsilon, like every candidate (issue 5: candidates are DSG entities with utility
  // > ε); without, any frontier node or place is one.
  bool frontier_above_epsilon = true;
  // How the fallback ranks its places. "voxels": one group over every frontier place (rooms
  // ignored), each worth its driving-height frontier voxels x log 2 [nats], so the widest
  // openings into unobserved space come first; "room": grouped by room like the candidates
  // above ε (the room of the highest aggregated utility), each place worth its own utility.
  // office_600, quick, 1800 s, seed 0, coarse pass at 300 nats: with "room" the fallback
  // took 165 of 257 decisions, mostly in the merged corridor room, and 22 rooms were matched;
  // with "voxels" 25 (README). "opening" (frontier_source "clusters"): as "voxels", each
  // cluster worth its voxels plus the unobserved voxels behind its opening (rays in its
  // half-plane, dsg_planner_frontier.h), so a doorway into a room never seen outranks a hole
  // under a table (with frontier_source "places", "opening" ranks as "voxels").
  std::string frontier_rank = "opening";
  // What the fallback calls the frontier. "places": the places with at least
  // frontier_min_voxels driving-height frontier voxels inside their sphere, each looked at as
  // its sphere (dsg_planner_frontier.h). "clusters": the DSG's frontier nodes
  // (places/frontier_layer.h, built by the DSG builder after every frame: the whole map's
  // driving-height voxel frontier, observed free voxels beside unobserved ones at the
  // clearance band's heights, in 26-connected clusters split at dsg.frontiers.max_cluster_voxels
  // and dropped under dsg.frontiers.min_cluster_voxels); each node attaches to the place whose
  // sphere is nearest it (within frontier_attach_max_m, horizontally: the place it is reached
  // from), the largest per place, and is looked at as the sphere about its voxels. The planner
  // searches no frontier itself: the fallback's candidates are DSG entities too. A place's sphere reaches only as far as its
  // clearance, so frontier between and beyond the spheres (a corridor's side openings, a room
  // seen from its door) is no frontier place: office_600, quick, 1800 s, seed 0, the "places"
  // fallback was down to openings of 5-10 voxels after 1300 s with 29 of 32 rooms explored
  // while the voxel-frontier baseline still had 19 141 frontier voxels in 200 clusters.
  // "clusters" is the default since session 13, with the viewpoint test and the place's own
  // view below (quick, 3 seeds, README): apartment_2bed objects 0.691 -> 0.739, the studio
  // 0.725 -> 0.733, the office rooms 25.0 matched either way (26 / 23 / 26) and objects 0.744
  // -> 0.739; session 12's clusters without the viewpoint test lost the office's objects
  // (0.68) and made the studio test's segmentation match one room fewer.
  std::string frontier_source = "clusters";
  double frontier_attach_max_m = 2.0;
  // frontier_source "clusters" with the coarse pass: clusters of fewer voxels than this wait
  // until the residues between ε and coarse_epsilon_nats had their turn (0: no wait). Without
  // it, the office's many small unobservable clusters (under tables, behind furniture) kept
  // the fallback busy and the residues, where most objects are completed, never came.
  int frontier_late_max_voxels = 40;
  // frontier_source "clusters": a cluster's viewpoint counts only when its camera sees at
  // least frontier_min_visible_voxels of the cluster's voxels (evenly subsampled to
  // frontier_max_scored_voxels; frustum and a ray through the map, visibility.h), as the
  // voxel-frontier baseline scores its viewpoints; a cluster no sector's viewpoint sees is
  // dropped like a target without sectors (until a retry forgets the dropped targets). 0: any
  // viewpoint. Without it the office's clusters run spent its budget on frontier no pose
  // clears (174 frontier decisions, no fine pass; session 12).
  int frontier_min_visible_voxels = 4;
  int frontier_max_scored_voxels = 150;
  // frontier_source "clusters": when no sector's viewpoint sees a cluster, the attached
  // place's centre facing it is tried before the cluster is dropped (a doorway place into a
  // room seen only obliquely from the corridor; dsg_planner_frontier.h).
  bool frontier_view_from_place = true;
  // frontier_source "clusters": a doorway into a room never entered, looked at once from the
  // corridor, keeps its frontier and was dropped after its one visit (max_visits_per_target).
  // frontier_own_memory: a cluster's visits, sectors and drop are its own (clusters are matched
  // only with clusters, target_memory.h), not those of the place it attaches to.
  // frontier_max_visits: viewpoints a cluster gets before it is dropped (0: max_visits_per_target).
  // frontier_revisit "opening": a cluster visited before is looked at from the cluster itself,
  // facing its unobserved side (the doorway, facing into the room; dsg_planner_frontier.h),
  // before any further sector; "sectors": the next sector, as any target.
  // Defaults since session 14, with utility.edge_max_length_m 1.5 m: office_600, quick, 1800 s,
  // seeds 0 / 1 / 2, 27 / 27 / 27 rooms matched (session 13's defaults: 26 / 23 / 26; README).
  bool frontier_own_memory = true;
  int frontier_max_visits = 3;
  std::string frontier_revisit = "opening";
  // The order in which the fallback's viewpoints are tried: "tsp" (step 4, as any group's) or
  // "gain_per_cost": by utility / (path cost from the robot + frontier_gain_offset_m), as the
  // voxel-frontier baseline ranks its clusters (dsg_planner_frontier.h).
  std::string frontier_order = "gain_per_cost";
  double frontier_gain_offset_m = 1.0;
  // A room in which room_stall_window_s of simulated time lowered its utility by less than
  // room_stall_min_drop_fraction is tried after the other rooms and the frontier fallback,
  // until its utility grows by room_stall_regrow_fraction (room_progress.h); 0 s: off.
  // office_600, quick, 1800 s, seed 0: the corridor room held 26-31 k nats and 127 of the 130
  // decisions from 900 s on while 12 of 32 rooms were never entered. Off by default: with
  // 90 s the office's 1800 s matched 21 rooms and 0.51 of its objects (off: 20, 0.50),
  // apartment_2bed 49 objects (off: 51), the studio the same trajectory (README).
  double room_stall_window_s = 0.0;
  double room_stall_min_drop_fraction = 0.05;
  double room_stall_regrow_fraction = 0.10;
  // Coarse pass (dsgx's addition; 0: off): when above utility.epsilon, the candidates above
  // coarse_epsilon_nats are chosen from first; when none of them gives a reachable viewpoint,
  // the frontier fallback runs over the places at or under coarse_epsilon_nats, and only then
  // the candidates between the two thresholds. The robot enters new space before it cleans up
  // the small residues of the space it has (a large floor otherwise spends its budget on
  // them: steps 1 and 6 above). 300 nats = 433 unobserved voxels (0.43 m³ of 0.10 m voxels),
  // about what a place of a room entered for the first time holds. office_600, quick, 1800 s,
  // seed 0: off, 20 of 32 rooms matched, objects 0.50; 150: 20, 0.57; 300: 22, 0.61; 300 with
  // frontier_rank "voxels": 25, 0.70 (README).
  double coarse_epsilon_nats = 300.0;
  // Before answering no_candidates: when the occupancy map has allocated this share more blocks
  // than at the last such retry (any share before the first), the dropped targets, the visit
  // counts and the sectors' blacklists are forgotten and the decision is made once more.
  // Targets dropped against a small map (no sector had a viewpoint in its free space, or the
  // leg failed from a cramped start) may have viewpoints in the larger one. apartment_2bed,
  // quick, seed 2 with the coarse pass: without it, no_candidates at 33 s with 1 of 6 rooms
  // (README). Negative: off.
  double retry_min_growth_fraction = 0.05;

  template <class V>
  void declare(V& v) {
    using config::OneOf;
    using config::Range;
    v.section("utility", utility);
    v.section("viewpoints", viewpoints);
    v.section("tsp", tsp);
    v.section("navigation", navigation);
    v.section("place_graph", place_graph);
    v.section("clearance", clearance);
    v.section("hallucination", hallucination);
    v.field("room_choice", room_choice, "how the next room is chosen", OneOf{{"myopic", "tsp"}});
    v.field("finish_room", finish_room, "keep the current room while it has candidates");
    v.field("max_viewpoints", max_viewpoints, "viewpoints ordered per decision", Range{1, 200});
    v.field("max_navigation_attempts", max_navigation_attempts,
            "viewpoints tried in order until one is reachable", Range{1, 200});
    v.field("max_visits_per_target", max_visits_per_target,
            "viewpoints given to one entity before it is dropped", Range{1, 100});
    v.field("target_match_distance_m", target_match_distance_m,
            "centres closer than this are one target [m]", Range{0.0, 10.0});
    v.field("target_match_radius_fraction", target_match_radius_fraction,
            "centres closer than this fraction of the smaller radius are one target",
            Range{0.0, 2.0});
    v.field("frontier_fallback", frontier_fallback,
            "before no_candidates, places on the driving-height frontier are candidates");
    v.field("frontier_above_epsilon", frontier_above_epsilon,
            "a frontier candidate's own utility (log 2 per frontier voxel and voxel behind its "
            "opening) must exceed utility.epsilon");
    v.field("frontier_min_voxels", frontier_min_voxels,
            "driving-height frontier voxels that make a place a frontier place", Range{1, 100000});
    v.field("frontier_rank", frontier_rank,
            "the fallback's places: one group by frontier voxels (and with opening the "
            "unobserved voxels behind), or by room and own utility",
            OneOf{{"voxels", "opening", "room"}});
    v.field("frontier_source", frontier_source,
            "the fallback's frontier: places with frontier in their sphere, or the DSG's "
            "frontier nodes attached to their nearest place",
            OneOf{{"places", "clusters"}});
    v.field("frontier_late_max_voxels", frontier_late_max_voxels,
            "frontier clusters under this size wait for the residues (clusters, coarse pass)",
            Range{0, 1000000});
    v.field("frontier_min_visible_voxels", frontier_min_visible_voxels,
            "cluster voxels its viewpoint must see, 0 = any (clusters)", Range{0, 100000});
    v.field("frontier_max_scored_voxels", frontier_max_scored_voxels,
            "a frontier cluster's voxels scored per viewpoint (clusters)", Range{1, 100000});
    v.field("frontier_attach_max_m", frontier_attach_max_m,
            "farthest a frontier cluster attaches outside every place's sphere [m]",
            Range{0.0, 100.0});
    v.field("frontier_view_from_place", frontier_view_from_place,
            "a frontier cluster no sector sees is looked at from its place (clusters)");
    v.field("frontier_own_memory", frontier_own_memory,
            "a frontier cluster's visits are its own, not its place's (clusters)");
    v.field("frontier_max_visits", frontier_max_visits,
            "viewpoints a frontier cluster gets, 0 = max_visits_per_target (clusters)",
            Range{0, 100});
    v.field("frontier_revisit", frontier_revisit,
            "a revisited frontier cluster: the next sector, or from its opening (clusters)",
            OneOf{{"sectors", "opening"}});
    v.field("frontier_order", frontier_order,
            "the fallback's viewpoints: by the TSP, or by utility per path cost (clusters)",
            OneOf{{"tsp", "gain_per_cost"}});
    v.field("frontier_gain_offset_m", frontier_gain_offset_m,
            "added to a frontier viewpoint's path cost in gain_per_cost [m]", Range{0.01, 1000.0});
    v.field("room_stall_window_s", room_stall_window_s,
            "time in a room between stall checks, 0 = off [s]", Range{0.0, 1e6});
    v.field("room_stall_min_drop_fraction", room_stall_min_drop_fraction,
            "least share of a room's utility a window must remove", Range{0.0, 1.0});
    v.field("room_stall_regrow_fraction", room_stall_regrow_fraction,
            "utility growth that brings a stalled room back", Range{0.0, 100.0});
    v.field("retry_min_growth_fraction", retry_min_growth_fraction,
            "map growth (share of blocks) since the last retry that allows forgetting dropped "
            "targets before no_candidates (negative = off)",
            Range{-1.0, 1e6});
    v.field("coarse_epsilon_nats", coarse_epsilon_nats,
            "candidates above it go first, then the frontier, then those above epsilon (0 = off)",
            Range{0.0, 1e9});
  }
};

// The DSG's frontier layer in the robot's band: `frontiers` with its heights set to the DSG
// planner's clearance band (DsgPlannerConfig::clearance min_height_m / max_height_m), so that
// the fallback's frontier nodes lie where the robot drives. Pass the result to the DSG builder
// (builder::DsgBuilderConfig::frontiers); DsgPlanner::plan() throws InputError when the
// frontier layer it is given has another band.
places::FrontierLayerConfig frontierLayerFor(const ClearanceConfig& clearance,
                                             places::FrontierLayerConfig frontiers = {});

// What the last decision saw (for logs, summary.json and tests).
struct DecisionInfo {
  std::size_t candidates = 0;
  std::size_t frontier_candidates = 0;  // frontier places or clusters of the fallback (0: not run)
  std::size_t frontier_below_epsilon = 0;  // frontier ones left out by frontier_above_epsilon
  std::size_t coarse_candidates = 0;    // candidates above coarse_epsilon_nats (coarse pass on)
  std::size_t stalled_groups = 0;       // candidate groups in stalled rooms
  std::size_t groups = 0;
  dsg::NodeId room = 0;  // the chosen group's room (0: candidates without a room)
  std::size_t viewpoints = 0;
  std::size_t navigation_attempts = 0;
  double total_utility = 0.0;   // eq. 7.31 over the graph [nats]
  double room_utility = 0.0;    // the chosen group's
  double trajectory_gain = 0.0; // of the chosen goal (w_trajectory × relative D-opt change)
  bool tsp_exact = false;
};

class DsgPlanner : public Planner {
 public:
  // Validates every section (InputError naming "planner.<section>.<key>"). `model` is the
  // P(object | room) table of the rooms module (pass rooms::makeObjectRoomModel of the DSG's
  // rooms config, so that labelling and the semantic utility share one table).
  // `timings` may be null; timers "planner/decide" and the components' own.
  explicit DsgPlanner(const DsgPlannerConfig& config = {},
                      rooms::ObjectRoomModel model = rooms::ObjectRoomModel::defaults(),
                      core::Timings* timings = nullptr);
  ~DsgPlanner() override;

  std::string name() const override { return "dsg"; }
  PlanResult plan(const PlannerState& state, const TerminationCondition& stop) override;
  void goalFinished(const PlannerState& state, bool reached) override;
  // True when the current goal's target has dropped to utility <= ε (observed on the way).
  bool shouldReplan(const PlannerState& state) override;

  const DsgPlannerConfig& config() const { return config_; }
  const UtilityEvaluator& utility() const { return utility_; }
  const DecisionInfo& lastDecision() const { return last_; }
  // Writes each entity's utility / entropy into its metadata (dsgx_layout.h keys).
  void annotate(dsg::SceneGraph& graph) const { utility_.writeToGraph(graph); }

 private:
  struct Group {
    dsg::NodeId room = 0;
    double utility = 0.0;
    std::vector<Candidate> candidates;  // by decreasing utility
  };
  std::vector<Group> groupCandidates(const dsg::SceneGraph& graph,
                                     const std::vector<Candidate>& candidates) const;
  // Whether the candidate's target (under its remembered id) was dropped for good.
  bool isDropped(const dsg::SceneGraph& graph, const Candidate& c) const;
  const Group* chooseGroup(const std::vector<Group>& groups, const PlannerState& state);
  std::optional<ViewTarget> targetOf(const dsg::SceneGraph& graph, const Candidate& c) const;
  double roomExtentM(const dsg::SceneGraph& graph, dsg::NodeId room) const;
  // The group's viewpoints; `keyed` gets each one's target under the id it is remembered by.
  std::vector<ViewpointSample> sampleViewpoints(const dsg::SceneGraph& graph, const Group& group,
                                                const PlannerState& state,
                                                std::vector<ViewTarget>& keyed);
  // A viewpoint of `target` (candidate node `node`) in the nearest usable sector, past the last
  // one with `revisit`; a frontier cluster's only where its camera sees the cluster
  // (frontier_min_visible_voxels), or with `opening` from the cluster facing its unobserved
  // side first (frontier_revisit). Nullopt: no sector left.
  std::optional<ViewpointSample> sampleTarget(const ViewTarget& target, dsg::NodeId node,
                                              const PlannerState& state, double cap, bool revisit,
                                              bool opening = false);
  // Counts a visit (reached or given up on) of the target remembered as keyed.id.
  void countVisit(const ViewTarget& keyed);
  // Chooses a goal among `groups` (room, viewpoints, TSP, path) into `result`; false when none
  // is reachable (result.status kUnreachable when navigation failed). `prefix` heads the message.
  bool decideAmong(std::vector<Group> groups, const PlannerState& state,
                   const TerminationCondition& stop, const std::string& prefix,
                   PlanResult& result);
  // The fallback's candidates: frontier places whose utility is at or under `ceiling` (ε, or
  // the coarse threshold in the coarse pass), by decreasing utility.
  // frontier_source "clusters": one candidate per place with an attached cluster, whatever
  // the place's utility; its view target and voxels go to frontier_clusters_.
  std::vector<Candidate> frontierCandidates(const PlannerState& state, double ceiling);
  std::vector<Candidate> frontierClusterCandidates(const PlannerState& state);
  // The fallback's decision among `frontier` (one group, frontier_rank), the message headed
  // "<label> (N places|clusters): "; false when no goal was reachable.
  bool decideFrontier(const std::vector<Candidate>& frontier, const std::string& label,
                      const PlannerState& state, const TerminationCondition& stop,
                      PlanResult& result);
  // Whether the current frontier goal still borders enough unobserved space.
  bool frontierGoalLeft(const PlannerState& state) const;
  // One decision over the current utility (the passes, the fallback, the stalled rooms).
  PlanResult decide(const PlannerState& state, const TerminationCondition& stop);
  // Whether a no_candidates answer may forget the dropped targets and decide again
  // (retry_min_growth_fraction); forgetDropped does so and returns how many were dropped.
  bool mayRetryDropped(const PlannerState& state) const;
  std::size_t forgetDropped(const PlannerState& state);
  // The fallback's groups (frontier_rank): one over every place not dropped, or by room.
  std::vector<Group> frontierGroups(const dsg::SceneGraph& graph,
                                    const std::vector<Candidate>& frontier) const;
  // Whether the coarse pass is on (coarse_epsilon_nats above utility.epsilon).
  bool coarsePass() const { return config_.coarse_epsilon_nats > config_.utility.epsilon; }
  // Whether the fallback's frontier is the DSG's frontier nodes (frontier_source "clusters").
  bool clusterSource() const { return config_.frontier_source == "clusters"; }
  // Whether a frontier candidate of this frontier utility [nats] passes frontier_above_epsilon.
  bool aboveEpsilon(double frontier_utility) const {
    return !config_.frontier_above_epsilon || frontier_utility > config_.utility.epsilon;
  }
  detail::FrontierBand frontierBand(const PlannerState& state) const;
  // Charges the simulated time since the last decision to the previous goal's room (its
  // group among `groups`, which should hold every candidate's room).
  void chargeRoomProgress(const std::vector<Group>& groups, const PlannerState& state);
  // Moves the groups of stalled rooms out of `groups` into the result.
  std::vector<Group> takeStalledGroups(std::vector<Group>& groups);
  std::vector<double> trajectoryGains(const PlannerState& state,
                                      const std::vector<ViewpointSample>& samples);

  DsgPlannerConfig config_;
  core::Timings* timings_;
  UtilityEvaluator utility_;
  PlaceGraphPaths place_paths_;
  Navigator navigator_;
  std::unique_ptr<ViewpointSampler> sampler_;
  std::unique_ptr<EsdfClearance> clearance_;  // rebuilt when the ESDF object changes
  const places::EsdfIntegrator* clearance_esdf_ = nullptr;
  // By the id a target is remembered under (TargetMemory::canonicalId), not its node id.
  std::unique_ptr<detail::TargetMemory> memory_;
  std::set<dsg::NodeId> visited_;   // targets whose viewpoint was reached
  std::map<dsg::NodeId, int> visits_;  // viewpoints reached or given up on, per target
  std::set<dsg::NodeId> dropped_;   // targets with no sector left
  std::optional<dsg::NodeId> current_room_;
  std::optional<std::size_t> retried_at_blocks_;  // occupancy blocks at the last retry
  std::unique_ptr<detail::RoomProgress> room_progress_;
  std::optional<double> last_plan_t_s_;
  std::optional<Viewpoint> current_goal_;
  std::optional<ViewTarget> current_keyed_;  // the goal's target under its remembered id
  bool frontier_goal_ = false;  // the current goal came from the frontier fallback
  // frontier_source "clusters": this decision's frontier node per place
  // (the view target that replaces the place's sphere, and the cluster's voxels).
  struct ClusterView {
    ViewTarget view;
    std::vector<places::GlobalIndex> voxels;
  };
  std::map<dsg::NodeId, ClusterView> frontier_clusters_;
  std::vector<places::GlobalIndex> frontier_goal_voxels_;  // the current goal's cluster
  DecisionInfo last_;
  std::map<std::string, int> nav_failures_;  // of the current decision, by status
  std::string first_nav_failure_;            // the message of its first failure
};

}  // namespace dsgx::planner
