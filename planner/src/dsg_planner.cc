#include "dsgx/planner/dsg_planner.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "dsgx/core/error.h"
#include "dsgx/core/log.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/planner/trajectory_terms.h"
#include "dsgx/spectral/trajectory_utility.h"
#include "dsg_planner_frontier.h"
#include "room_progress.h"
#include "target_memory.h"

namespace dsgx::planner {
namespace layout = dsg::layout;

namespace {

DsgPlannerConfig validated(const DsgPlannerConfig& config) {
  config::validateConfig(config, "planner");
  try {
    config.hallucination.validate();
  } catch (const spectral::PoseGraphError& e) {
    throw InputError(std::string("planner.hallucination: ") + e.what());
  }
  return config;
}

// The room a place belongs to (its parent in the rooms layer), or 0.
dsg::NodeId roomOfPlace(const dsg::SceneGraph& graph, dsg::NodeId place) {
  const dsg::Node* node = graph.findNode(place);
  if (node == nullptr || !node->parent()) return 0;
  return layout::isRoom(*node->parent()) ? *node->parent() : 0;
}

dsg::NodeId roomOfCandidate(const dsg::SceneGraph& graph, dsg::NodeId id) {
  if (layout::isPlace(id)) return roomOfPlace(graph, id);
  const dsg::Node* node = graph.findNode(id);
  if (node == nullptr || !node->parent()) return 0;
  return roomOfPlace(graph, *node->parent());
}

}  // namespace

places::FrontierLayerConfig frontierLayerFor(const ClearanceConfig& clearance,
                                             places::FrontierLayerConfig frontiers) {
  frontiers.min_height_m = clearance.min_height_m;
  frontiers.max_height_m = clearance.max_height_m;
  return frontiers;
}

DsgPlanner::DsgPlanner(const DsgPlannerConfig& config, rooms::ObjectRoomModel model,
                       core::Timings* timings)
    : config_(validated(config)),
      timings_(timings),
      utility_(config_.utility, std::move(model)),
      place_paths_(config_.place_graph, timings),
      navigator_(config_.navigation, timings),
      memory_(std::make_unique<detail::TargetMemory>(config_.target_match_distance_m,
                                                      config_.target_match_radius_fraction)),
      room_progress_(std::make_unique<detail::RoomProgress>(detail::RoomProgressRule{
          config_.room_stall_window_s, config_.room_stall_min_drop_fraction,
          config_.room_stall_regrow_fraction})) {}

DsgPlanner::~DsgPlanner() = default;

bool DsgPlanner::isDropped(const dsg::SceneGraph& graph, const Candidate& c) const {
  if (dropped_.empty()) return false;
  const auto target = targetOf(graph, c);
  return target && dropped_.count(memory_->canonicalId(*target)) > 0;
}

std::vector<DsgPlanner::Group> DsgPlanner::groupCandidates(
    const dsg::SceneGraph& graph, const std::vector<Candidate>& candidates) const {
  std::map<dsg::NodeId, Group> by_room;
  for (const Candidate& c : candidates) {
    if (isDropped(graph, c)) continue;
    const dsg::NodeId room = roomOfCandidate(graph, c.id);
    Group& g = by_room[room];
    g.room = room;
    g.candidates.push_back(c);
  }
  std::vector<Group> out;
  for (auto& [room, g] : by_room) {
    // The room's aggregated utility when it has one (places + objects + its own semantic
    // term), else the sum over its candidates.
    const EntityUtility* ru = room != 0 ? utility_.findEntity(room) : nullptr;
    if (ru != nullptr) {
      g.utility = ru->utility;
    } else {
      for (const Candidate& c : g.candidates) g.utility += c.utility;
    }
    out.push_back(std::move(g));
  }
  return out;
}

const DsgPlanner::Group* DsgPlanner::chooseGroup(const std::vector<Group>& groups,
                                                 const PlannerState& state) {
  if (groups.empty()) return nullptr;
  if (config_.finish_room && current_room_) {
    for (const Group& g : groups)
      if (g.room == *current_room_) return &g;
  }
  if (config_.room_choice == "myopic" || groups.size() == 1) {
    const Group* best = &groups.front();
    for (const Group& g : groups)
      if (g.utility > best->utility) best = &g;  // ties: the lower room id (sorted)
    return best;
  }
  // "tsp": order the groups by a TSP over their utilities and the place-graph distances from
  // the robot to each group's best candidate; the first of the order is chosen.
  TspProblem problem;
  const std::size_t n = groups.size();
  problem.cost = Eigen::MatrixXd::Constant(n + 1, n + 1, std::numeric_limits<double>::infinity());
  problem.utility.assign(n + 1, 0.0);
  std::vector<Eigen::Vector2d> anchor(n + 1);
  anchor[0] = state.robot.xy;
  for (std::size_t i = 0; i < n; ++i) {
    const dsg::Node& node = state.graph->getNode(groups[i].candidates.front().id);
    anchor[i + 1] = node.attributes().position.head<2>();
    problem.utility[i + 1] = std::max(0.0, groups[i].utility);
  }
  for (std::size_t a = 0; a <= n; ++a) {
    problem.cost(a, a) = 0.0;
    for (std::size_t b = 0; b <= n; ++b) {
      if (a == b) continue;
      if (auto leg = place_paths_.leg(anchor[a], anchor[b])) problem.cost(a, b) = leg->length_m;
    }
  }
  // Unreachable groups still get a (large) finite cost so that the TSP has a tour.
  const double far = 1e4;
  for (std::size_t a = 0; a <= n; ++a)
    for (std::size_t b = 0; b <= n; ++b)
      if (!std::isfinite(problem.cost(a, b))) problem.cost(a, b) = far;
  const TspSolution tour = solveTour(problem, config_.tsp);
  return &groups[tour.order.front() - 1];
}

std::optional<ViewTarget> DsgPlanner::targetOf(const dsg::SceneGraph& graph,
                                               const Candidate& c) const {
  if (const auto it = frontier_clusters_.find(c.id); it != frontier_clusters_.end()) {
    ViewTarget view = it->second.view;  // a frontier cluster attached to the place c.id
    view.utility = c.utility;
    if (config_.frontier_own_memory) view.id = detail::frontierKey(c.id);
    return view;
  }
  const dsg::Node* node = graph.findNode(c.id);
  if (node == nullptr) return std::nullopt;
  if (const auto* place = node->as<dsg::PlaceNodeAttributes>())
    return ViewTarget::sphere(c.id, place->position, place->distance, c.utility);
  if (const auto* object = node->as<dsg::ObjectNodeAttributes>()) {
    const Eigen::Vector3d dims = object->bounding_box.type != dsg::BoundingBox::Type::kInvalid
                                     ? object->bounding_box.dimensions
                                     : Eigen::Vector3d::Constant(0.2);
    const Eigen::Vector3d centre = object->bounding_box.type != dsg::BoundingBox::Type::kInvalid
                                       ? object->bounding_box.center
                                       : object->position;
    return ViewTarget::box(c.id, centre, dims, c.utility);
  }
  return std::nullopt;
}

double DsgPlanner::roomExtentM(const dsg::SceneGraph& graph, dsg::NodeId room) const {
  if (room == 0) return std::numeric_limits<double>::infinity();
  const dsg::Node* node = graph.findNode(room);
  const auto* attrs = node ? node->as<dsg::RoomNodeAttributes>() : nullptr;
  if (attrs == nullptr || attrs->bounding_box.type == dsg::BoundingBox::Type::kInvalid)
    return std::numeric_limits<double>::infinity();
  return attrs->bounding_box.dimensions.head<2>().norm();
}

std::vector<ViewpointSample> DsgPlanner::sampleViewpoints(const dsg::SceneGraph& graph,
                                                          const Group& group,
                                                          const PlannerState& state,
                                                          std::vector<ViewTarget>& keyed) {
  std::vector<ViewpointSample> out;
  keyed.clear();
  const double cap = roomExtentM(graph, group.room);
  for (const Candidate& c : group.candidates) {
    if (static_cast<int>(out.size()) >= config_.max_viewpoints) break;
    auto target = targetOf(graph, c);
    if (!target) continue;
    // Sectors, visits and drops by the remembered id: the sampler sees the same target (and
    // draws the same bearings) when a re-extracted place comes back under a new id.
    target->id = memory_->canonicalId(*target);
    const dsg::NodeId key = target->id;
    const bool cluster = frontier_clusters_.count(c.id) > 0;
    const int max_visits = cluster && config_.frontier_max_visits > 0
                               ? config_.frontier_max_visits
                               : config_.max_visits_per_target;
    if (visits_[key] >= max_visits) {
      dropped_.insert(key);
      DSGX_DEBUG("planner: t {:.0f} s: target {} (node {}{}) dropped after {} visits, centre "
                 "({:.2f}, {:.2f}, {:.2f})",
                 state.sim_time_s, dsg::NodeSymbol(key).str(), dsg::NodeSymbol(c.id).str(),
                 cluster ? ", a frontier cluster" : "", visits_[key], target->centre.x(),
                 target->centre.y(), target->centre.z());
      continue;
    }
    // frontier_revisit "opening": the second visit of a cluster looks in from the opening.
    const bool opening = cluster && config_.frontier_revisit == "opening" && visits_[key] == 1;
    std::optional<ViewpointSample> s =
        sampleTarget(*target, c.id, state, cap, visited_.count(key) > 0, opening);
    visited_.erase(key);  // the next sector is taken once per visit
    if (cluster && s)
      DSGX_DEBUG("planner: t {:.0f} s: frontier cluster {} (node {}) at ({:.2f}, {:.2f}), {} "
                 "voxels, visits {}: viewpoint ({:.2f}, {:.2f}) yaw {:.2f} sector {}",
                 state.sim_time_s, dsg::NodeSymbol(key).str(), dsg::NodeSymbol(c.id).str(),
                 target->centre.x(), target->centre.y(), frontier_clusters_.at(c.id).voxels.size(),
                 visits_[key], s->viewpoint.pose.xy.x(), s->viewpoint.pose.xy.y(),
                 s->viewpoint.pose.yaw_rad, s->sector);
    if (!s) {
      dropped_.insert(key);  // every sector used or blacklisted
      DSGX_DEBUG("planner: t {:.0f} s: target {} (node {}{}) dropped: no sector gives a "
                 "viewpoint, centre ({:.2f}, {:.2f}, {:.2f})",
                 state.sim_time_s, dsg::NodeSymbol(key).str(), dsg::NodeSymbol(c.id).str(),
                 cluster ? ", a frontier cluster" : "",
                 target->centre.x(), target->centre.y(), target->centre.z());
      continue;
    }
    s->viewpoint.target = c.id;  // the node the goal serves (replan poll, logs)
    out.push_back(*s);
    keyed.push_back(*target);
  }
  return out;
}

std::optional<ViewpointSample> DsgPlanner::sampleTarget(const ViewTarget& target,
                                                        dsg::NodeId node, const PlannerState& state,
                                                        double cap, bool revisit,
                                                        bool opening) {
  const auto cluster = frontier_clusters_.find(node);
  if (cluster != frontier_clusters_.end() && config_.frontier_min_visible_voxels > 0) {
    const detail::ClusterSight sight{config_.frontier_min_visible_voxels,
                                     config_.frontier_max_scored_voxels};
    std::optional<Eigen::Vector2d> place_xy;
    const auto* place = place_paths_.findPlace(node);
    if (place && config_.frontier_view_from_place) place_xy = place->xy;
    if (opening && clearance_) {
      // Seen before from outside and still frontier: look in from the opening itself.
      const Eigen::Vector2d from = place ? place->xy : state.robot.xy;
      if (const auto pose = detail::openingPose(cluster->second.voxels, *state.map, *clearance_,
                                                state.floor_z_m, from)) {
        ViewpointSample at;
        at.viewpoint.pose = *pose;
        at.viewpoint.target = target.id;
        at.viewpoint.utility = target.utility;
        at.sector = -2;  // no sector: the opening
        return at;
      }
    }
    return detail::observableViewpoint(*sampler_, target, cluster->second.voxels, *state.map,
                                       state.robot.xy, state.floor_z_m, cap, revisit, sight,
                                       place_xy);
  }
  return revisit ? sampler_->nextSector(target, state.robot.xy, state.floor_z_m, cap)
                 : sampler_->sample(target, state.robot.xy, state.floor_z_m, cap);
}

void DsgPlanner::countVisit(const ViewTarget& keyed) {
  memory_->remember(keyed.id, keyed);
  visited_.insert(keyed.id);
  ++visits_[keyed.id];
}

std::vector<double> DsgPlanner::trajectoryGains(const PlannerState& state,
                                                const std::vector<ViewpointSample>& samples) {
  std::vector<double> gains(samples.size(), 0.0);
  if (config_.utility.w_trajectory == 0.0 || state.agent_graph == nullptr ||
      state.agent_graph->numKeyframes() < 2)
    return gains;
  core::ScopedTimer timer(timings_, "planner/trajectory_utility");
  spectral::DOptEvaluator evaluator = spectral::DOptEvaluator::fromAgentGraph(*state.agent_graph);
  // σ and P(lc) from the map, ΔΦ from the factor the candidates are evaluated against.
  const spectral::NoveltyFunction novelty = noveltyFromMap(
      *state.map, config_.hallucination, state.floor_z_m, config_.clearance.max_height_m);
  const spectral::LoopProbabilityFunction probability = loopProbabilityFromMap(
      *state.map, config_.hallucination, state.floor_z_m, config_.clearance.max_height_m);
  const spectral::MarginalInformationFunction marginal = [&evaluator](std::size_t i) {
    return evaluator.marginalInformation(i);
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d goal = samples[i].viewpoint.pose.xy;
    std::vector<Eigen::Vector2d> waypoints{state.robot.xy};
    if (const auto from = place_paths_.attach(state.robot.xy)) {
      if (const auto to = place_paths_.attach(goal)) {
        if (auto path = place_paths_.path(*from, *to))
          for (const dsg::NodeId p : path->nodes) waypoints.push_back(place_paths_.findPlace(p)->xy);
      }
    }
    waypoints.push_back(goal);
    std::vector<spectral::Pose2> poses;
    for (const auto& p : spectral::posesAlongPolyline(waypoints, state.robot.yaw_rad)) poses.push_back(p);
    poses.push_back({goal, samples[i].viewpoint.pose.yaw_rad});
    const spectral::Branch branch = spectral::hallucinate(
        *state.agent_graph, poses, config_.hallucination, novelty, probability, marginal);
    const spectral::TrajectoryUtility tu = spectral::trajectoryUtility(evaluator, branch);
    gains[i] = utility_.trajectoryUtility(tu.relative_change);
  }
  return gains;
}

void DsgPlanner::chargeRoomProgress(const std::vector<Group>& groups, const PlannerState& state) {
  const double elapsed_s = last_plan_t_s_ ? state.sim_time_s - *last_plan_t_s_ : 0.0;
  last_plan_t_s_ = state.sim_time_s;
  if (config_.room_stall_window_s <= 0.0 || !current_room_) return;
  for (const Group& g : groups)
    if (g.room == *current_room_) room_progress_->charge(g.room, g.utility, elapsed_s);
}

std::vector<DsgPlanner::Group> DsgPlanner::takeStalledGroups(std::vector<Group>& groups) {
  std::vector<Group> stalled;
  if (config_.room_stall_window_s <= 0.0) return stalled;
  std::vector<Group> active;
  for (Group& g : groups)
    (room_progress_->stalled(g.room, g.utility) ? stalled : active).push_back(std::move(g));
  groups = std::move(active);
  return stalled;
}

std::vector<DsgPlanner::Group> DsgPlanner::frontierGroups(
    const dsg::SceneGraph& graph, const std::vector<Candidate>& frontier) const {
  if (config_.frontier_rank == "room") return groupCandidates(graph, frontier);
  Group all;  // room 0: no room's extent caps the viewpoints
  for (const Candidate& c : frontier) {
    if (isDropped(graph, c)) continue;
    all.utility += c.utility;
    all.candidates.push_back(c);
  }
  if (all.candidates.empty()) return {};
  return {std::move(all)};
}

detail::FrontierBand DsgPlanner::frontierBand(const PlannerState& state) const {
  return {state.floor_z_m, config_.clearance.min_height_m, config_.clearance.max_height_m};
}

std::vector<Candidate> DsgPlanner::frontierCandidates(const PlannerState& state,
                                                      double ceiling) {
  core::ScopedTimer timer(timings_, "planner/frontier");
  if (clusterSource()) return frontierClusterCandidates(state);
  // Only places with voxels of interest can hold frontier voxels (the evaluator counts every
  // unobserved voxel next to observed free space); those above the ceiling were candidates
  // already.
  std::vector<dsg::NodeId> ids;
  std::map<dsg::NodeId, double> own;
  for (const auto& [id, e] : utility_.entities()) {
    if (!layout::isPlace(id) || e.num_voxels == 0 || e.own_utility > ceiling) continue;
    ids.push_back(id);
    own[id] = e.own_utility;
  }
  std::vector<Candidate> out;
  const bool by_voxels = config_.frontier_rank != "room";  // "opening" ranks places as "voxels"
  for (const detail::FrontierPlace& f :
       detail::frontierPlaces(*state.graph, *state.map, ids, frontierBand(state),
                              static_cast<std::size_t>(config_.frontier_min_voxels))) {
    const double frontier_utility = static_cast<double>(f.voxels) * std::log(2.0);
    if (aboveEpsilon(frontier_utility))
      out.push_back({f.id, by_voxels ? frontier_utility : own[f.id]});
    else
      ++last_.frontier_below_epsilon;
  }
  // By decreasing utility, as UtilityEvaluator::candidates (ties: the lower id).
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.utility > b.utility; });
  return out;
}

std::vector<Candidate> DsgPlanner::frontierClusterCandidates(const PlannerState& state) {
  // The DSG's frontier nodes (places/frontier_layer.h), in id order = the layer's cluster order.
  std::vector<places::FrontierCluster> clusters;
  if (state.frontiers != nullptr) {
    const places::FrontierConfig& band = state.frontiers->voxelConfig();
    if (band.min_height_m != config_.clearance.min_height_m ||
        band.max_height_m != config_.clearance.max_height_m)
      throw InputError(fmt::format(
          "dsg.frontiers: the frontier nodes lie {:.2f}-{:.2f} m above the floor, the robot "
          "drives in planner.clearance's {:.2f}-{:.2f} m (build the DSG with "
          "planner::frontierLayerFor)",
          band.min_height_m, band.max_height_m, config_.clearance.min_height_m,
          config_.clearance.max_height_m));
    for (const dsg::NodeId id : state.graph->nodeIds(dsg::layout::kFrontierLayer)) {
      const places::FrontierCluster* c = state.frontiers->findCluster(id);
      assert(c != nullptr && "every frontier node has its cluster");
      // A cluster smaller than what keeps a frontier goal alive would be replanned at once.
      if (c == nullptr || c->voxels.size() < static_cast<std::size_t>(config_.frontier_min_voxels))
        continue;
      clusters.push_back(*c);
      DSGX_DEBUG("planner: t {:.0f} s: frontier node {} centre ({:.2f}, {:.2f}, {:.2f}), {} voxels",
                 state.sim_time_s, dsg::NodeSymbol(id).str(), c->centroid.x(), c->centroid.y(),
                 c->centroid.z(), c->voxels.size());
    }
  }
  const places::GridGeometry& geometry = state.map->geometry();
  // A cluster is looked at as a place would be: no smaller than a doorway place's sphere.
  constexpr double kMinViewRadiusM = 0.3;
  std::vector<Candidate> out;
  const bool by_voxels = config_.frontier_rank != "room";
  const bool behind = config_.frontier_rank == "opening";
  for (detail::FrontierClusterTarget& t : detail::attachFrontierClusters(
           clusters, place_paths_, geometry, config_.frontier_attach_max_m, kMinViewRadiusM)) {
    const EntityUtility* own = utility_.findEntity(t.place);
    double voxels = static_cast<double>(t.voxels.size());
    if (behind) {
      const auto* place = place_paths_.findPlace(t.place);
      const auto opening =
          detail::openingOf(t.voxels, *state.map, place ? place->xy : state.robot.xy);
      if (opening) voxels += static_cast<double>(detail::unobservedBehind(*opening, *state.map));
    }
    const double frontier_utility = voxels * std::log(2.0);
    if (!aboveEpsilon(frontier_utility)) {
      ++last_.frontier_below_epsilon;
      continue;
    }
    out.push_back({t.place, by_voxels ? frontier_utility : (own ? own->own_utility : 0.0)});
    DSGX_DEBUG("planner: t {:.0f} s: frontier cluster at ({:.2f}, {:.2f}), {} voxels, place {}",
               state.sim_time_s, t.view.centre.x(), t.view.centre.y(), t.voxels.size(),
               dsg::NodeSymbol(t.place).str());
    frontier_clusters_[t.place] = {t.view, std::move(t.voxels)};
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.utility > b.utility; });
  return out;
}

bool DsgPlanner::frontierGoalLeft(const PlannerState& state) const {
  if (!clusterSource()) {
    const dsg::Node* node = state.graph->findNode(current_goal_->target);
    const auto* place = node ? node->as<dsg::PlaceNodeAttributes>() : nullptr;
    return place != nullptr &&
           detail::countFrontierVoxels(*state.map, place->position, place->distance,
                                       frontierBand(state)) >=
               static_cast<std::size_t>(config_.frontier_min_voxels);
  }
  if (state.frontiers == nullptr) return false;
  std::size_t left = 0;
  for (const places::GlobalIndex& g : frontier_goal_voxels_)
    if (places::isFrontierVoxel(*state.map, g, state.frontiers->voxelConfig(), state.floor_z_m))
      ++left;
  return left >= static_cast<std::size_t>(config_.frontier_min_voxels);
}

bool DsgPlanner::decideAmong(std::vector<Group> groups, const PlannerState& state,
                             const TerminationCondition& stop, const std::string& prefix,
                             PlanResult& result) {
  const dsg::SceneGraph& graph = *state.graph;
  last_.groups = groups.size();
  while (!groups.empty()) {
    const Group* group = chooseGroup(groups, state);
    std::vector<ViewTarget> keyed;
    std::vector<ViewpointSample> samples = sampleViewpoints(graph, *group, state, keyed);
    if (samples.empty()) {
      // No viewpoint for this room's candidates: try the next room.
      if (current_room_ == group->room) current_room_.reset();
      const dsg::NodeId room = group->room;
      groups.erase(std::remove_if(groups.begin(), groups.end(),
                                  [room](const Group& g) { return g.room == room; }),
                   groups.end());
      continue;
    }
    last_.room = group->room;
    last_.room_utility = group->utility;
    last_.viewpoints = samples.size();
    const std::vector<double> gains = trajectoryGains(state, samples);
    // TSP over the robot (node 0) and the viewpoints.
    const std::size_t n = samples.size();
    TspProblem problem;
    problem.cost = Eigen::MatrixXd::Zero(n + 1, n + 1);
    problem.utility.assign(n + 1, 0.0);
    std::vector<Pose2> poses{state.robot};
    for (const auto& s : samples) poses.push_back(s.viewpoint.pose);
    for (std::size_t i = 0; i < n; ++i)
      problem.utility[i + 1] = std::max(0.0, samples[i].viewpoint.utility + gains[i]);
    constexpr double kUnreachableCost = 1e4;
    std::vector<std::optional<dsg::NodeId>> attached;  // each pose's place, found once
    for (const Pose2& p : poses) attached.push_back(place_paths_.attach(p.xy));
    for (std::size_t a = 0; a <= n; ++a)
      for (std::size_t b = 0; b <= n; ++b) {
        if (a == b) continue;
        const auto leg = attached[a] && attached[b]
                             ? place_paths_.leg(poses[a].xy, *attached[a], poses[b].xy, *attached[b])
                             : std::nullopt;
        problem.cost(a, b) =
            leg ? legCost(leg->length_m, poses[a].yaw_rad, leg->depart_yaw_rad, leg->arrive_yaw_rad,
                          poses[b].yaw_rad, config_.tsp.turn_weight_m_per_rad)
                : kUnreachableCost;
      }
    TspSolution tour;
    const bool by_gain = frontier_goal_ && config_.frontier_order == "gain_per_cost";
    if (by_gain) {
      tour.order = detail::gainPerCostOrder(problem, config_.frontier_gain_offset_m);
    } else {
      tour = solveTour(problem, config_.tsp);
    }
    last_.tsp_exact = tour.exact;
    NavigationMaps maps;
    maps.places = &place_paths_;
    maps.clearance = clearance_.get();
    maps.ground_truth = state.ground_truth;
    maps.floor_z_m = state.floor_z_m;
    for (std::size_t k = 0; k < tour.order.size(); ++k) {
      if (static_cast<int>(last_.navigation_attempts) >= config_.max_navigation_attempts) break;
      if (stop && stop()) {
        result.status = PlannerStatus::kAborted;
        result.message = "stopped while planning the path";
        return true;
      }
      const ViewpointSample& s = samples[tour.order[k] - 1];
      ++last_.navigation_attempts;
      const NavigationResult nav = navigator_.plan(state.robot.xy, s.viewpoint.pose.xy, maps);
      if (!nav.ok()) {
        if (nav_failures_.empty()) first_nav_failure_ = nav.message;
        nav_failures_[toString(nav.status)] += 1;
        // Unreachable from here: this sample's sector will not be tried again for the target.
        countVisit(keyed[tour.order[k] - 1]);
        continue;
      }
      result.status = PlannerStatus::kGoalFound;
      result.goal = s.viewpoint;
      result.goal_pitch_rad = s.camera_pitch_rad;
      result.path = nav.waypoints;
      for (std::size_t j = k + 1; j < tour.order.size(); ++j)
        result.tour.push_back(samples[tour.order[j] - 1].viewpoint);
      last_.trajectory_gain = gains[tour.order[k] - 1];
      result.message = prefix + fmt::format(
          "{} candidates in {} rooms; room {} (utility {:.1f}); goal {} (utility {:.1f}) via a "
          "{:.1f} m path; {} viewpoints ordered{}",
          last_.candidates, last_.groups, last_.room ? dsg::symbolName(last_.room) : "-",
          last_.room_utility, dsg::symbolName(s.viewpoint.target), s.viewpoint.utility,
          nav.length_m, n, by_gain ? " (by gain per cost)" : tour.exact ? " (exact TSP)" : "");
      DSGX_DEBUG("planner: t {:.0f} s: goal {} at ({:.2f}, {:.2f}) yaw {:.2f}", state.sim_time_s,
                 dsg::symbolName(s.viewpoint.target), s.viewpoint.pose.xy.x(),
                 s.viewpoint.pose.xy.y(), s.viewpoint.pose.yaw_rad);
      current_room_ = group->room;
      current_goal_ = s.viewpoint;
      current_keyed_ = keyed[tour.order[k] - 1];
      return true;
    }
    // Nothing in this room was reachable: the next room.
    if (current_room_ == group->room) current_room_.reset();
    const dsg::NodeId room = group->room;
    groups.erase(std::remove_if(groups.begin(), groups.end(),
                                [room](const Group& g) { return g.room == room; }),
                 groups.end());
    result.status = PlannerStatus::kUnreachable;
  }
  return false;
}

PlanResult DsgPlanner::plan(const PlannerState& state, const TerminationCondition& stop) {
  core::ScopedTimer timer(timings_, "planner/decide");
  last_ = {};
  nav_failures_.clear();
  frontier_goal_ = false;
  PlanResult result;
  const dsg::SceneGraph& graph = *state.graph;
  utility_.update(graph, *state.map, timings_);
  last_.total_utility = utility_.total();
  place_paths_.update(graph);
  if (clearance_esdf_ != state.esdf || !clearance_) {
    clearance_ = std::make_unique<EsdfClearance>(state.esdf->layer(), config_.clearance);
    sampler_ = std::make_unique<ViewpointSampler>(config_.viewpoints, &place_paths_, clearance_.get());
    clearance_esdf_ = state.esdf;
  }
  if (stop && stop()) {
    result.status = PlannerStatus::kAborted;
    result.message = "stopped before a decision";
    return result;
  }
  result = decide(state, stop);
  if (result.status == PlannerStatus::kNoCandidates && mayRetryDropped(state)) {
    // Targets were dropped against a smaller map: their sectors may have viewpoints now.
    const std::size_t forgotten = forgetDropped(state);
    const std::string why = result.message;
    result = decide(state, stop);
    result.message = fmt::format("retry ({} dropped targets forgotten): {}", forgotten,
                                 result.status == PlannerStatus::kNoCandidates ? why : result.message);
  }
  return result;
}

bool DsgPlanner::mayRetryDropped(const PlannerState& state) const {
  if (config_.retry_min_growth_fraction < 0.0 || (dropped_.empty() && visits_.empty())) return false;
  if (!retried_at_blocks_) return true;
  const double blocks = static_cast<double>(state.map->occupancy().blockCount());
  return blocks > (1.0 + config_.retry_min_growth_fraction) * static_cast<double>(*retried_at_blocks_);
}

std::size_t DsgPlanner::forgetDropped(const PlannerState& state) {
  const std::size_t n = dropped_.size();
  dropped_.clear();
  visits_.clear();
  visited_.clear();
  sampler_ = std::make_unique<ViewpointSampler>(config_.viewpoints, &place_paths_, clearance_.get());
  retried_at_blocks_ = state.map->occupancy().blockCount();
  return n;
}

bool DsgPlanner::decideFrontier(const std::vector<Candidate>& frontier, const std::string& label,
                                const PlannerState& state, const TerminationCondition& stop,
                                PlanResult& result) {
  if (frontier.empty()) return false;
  frontier_goal_ = true;
  last_.navigation_attempts = 0;  // the fallback has its own attempts
  const std::string prefix = fmt::format("{} ({} {}): ", label, frontier.size(),
                                         clusterSource() ? "clusters" : "places");
  if (decideAmong(frontierGroups(*state.graph, frontier), state, stop, prefix, result)) {
    const auto it = frontier_clusters_.find(result.goal.target);
    if (it != frontier_clusters_.end()) frontier_goal_voxels_ = it->second.voxels;
    return true;
  }
  frontier_goal_ = false;
  return false;
}

PlanResult DsgPlanner::decide(const PlannerState& state, const TerminationCondition& stop) {
  const double total_utility = last_.total_utility;
  last_ = {};
  last_.total_utility = total_utility;
  nav_failures_.clear();
  frontier_goal_ = false;
  frontier_clusters_.clear();
  PlanResult result;
  const dsg::SceneGraph& graph = *state.graph;
  const std::vector<Candidate> candidates = utility_.candidates();
  last_.candidates = candidates.size();
  // The coarse pass splits the candidates at coarse_epsilon_nats (both keep their order).
  std::vector<Candidate> first, fine;
  for (const Candidate& c : candidates)
    (!coarsePass() || c.utility > config_.coarse_epsilon_nats ? first : fine).push_back(c);
  if (coarsePass()) last_.coarse_candidates = first.size();
  std::vector<Group> groups = groupCandidates(graph, first);
  // The time since the last decision goes to the previous goal's room, whichever pass holds it
  // (every candidate's groups are built only when the stall rule reads them).
  chargeRoomProgress(coarsePass() && config_.room_stall_window_s > 0.0
                         ? groupCandidates(graph, candidates)
                         : groups,
                     state);
  std::vector<Group> stalled = takeStalledGroups(groups);
  last_.stalled_groups = stalled.size();
  if (decideAmong(std::move(groups), state, stop, coarsePass() ? "coarse: " : "", result))
    return result;
  std::vector<Candidate> late_frontier;  // small clusters, after the residues
  std::map<dsg::NodeId, ClusterView> late_clusters;
  if (config_.frontier_fallback) {
    // No goal among the candidates above ε (or the coarse threshold): where free space
    // continues unobserved at the robot's height there is a candidate still.
    std::vector<Candidate> frontier = frontierCandidates(
        state, coarsePass() ? config_.coarse_epsilon_nats : config_.utility.epsilon);
    last_.frontier_candidates = frontier.size();
    if (clusterSource() && !fine.empty() && config_.frontier_late_max_voxels > 0) {
      std::vector<Candidate> early;
      for (const Candidate& c : frontier) {
        const auto it = frontier_clusters_.find(c.id);
        assert(it != frontier_clusters_.end() && "every cluster candidate has its cluster");
        if (static_cast<int>(it->second.voxels.size()) >= config_.frontier_late_max_voxels) {
          early.push_back(c);
          continue;
        }
        late_frontier.push_back(c);
        late_clusters.insert(frontier_clusters_.extract(it));
      }
      frontier = std::move(early);
    }
    if (decideFrontier(frontier, "frontier", state, stop, result)) return result;
    frontier_clusters_.clear();  // the places are themselves again for the passes below
  }
  if (!fine.empty()) {
    // The coarse pass's second half: the residues between ε and the coarse threshold.
    last_.navigation_attempts = 0;
    std::vector<Group> fine_groups = groupCandidates(graph, fine);
    std::vector<Group> fine_stalled = takeStalledGroups(fine_groups);
    for (Group& g : fine_stalled) stalled.push_back(std::move(g));
    const std::string prefix = fmt::format("fine ({} candidates): ", fine.size());
    if (decideAmong(std::move(fine_groups), state, stop, prefix, result)) return result;
  }
  if (!late_frontier.empty()) {
    frontier_clusters_ = std::move(late_clusters);
    if (decideFrontier(late_frontier, "small frontier", state, stop, result)) return result;
    frontier_clusters_.clear();
  }
  if (!stalled.empty()) {
    // Only rooms whose utility stopped falling are left: their residue still counts.
    last_.navigation_attempts = 0;
    const std::string prefix = fmt::format("stalled rooms ({}): ", stalled.size());
    if (decideAmong(std::move(stalled), state, stop, prefix, result)) return result;
  }
  if (result.status != PlannerStatus::kUnreachable) {
    result.status = PlannerStatus::kNoCandidates;
    result.message = fmt::format(
        "no entity has utility above {:.2f} with a viewpoint left{}", config_.utility.epsilon,
        config_.frontier_fallback
            ? fmt::format(", no driving-height frontier {} with one ({} such, {} more at or "
                          "under it)",
                          clusterSource() ? "node" : "place", last_.frontier_candidates,
                          last_.frontier_below_epsilon)
            : std::string());
  } else {
    result.message = "no viewpoint of any candidate is reachable (navigation:";
    for (const auto& [status, count] : nav_failures_) result.message += fmt::format(" {} x{}", status, count);
    result.message += fmt::format("; the first: {})", first_nav_failure_);
  }
  current_room_.reset();
  return result;
}

bool DsgPlanner::shouldReplan(const PlannerState& state) {
  if (!current_goal_) return false;
  core::ScopedTimer timer(timings_, "planner/should_replan");
  // A frontier goal holds ≤ ε: it lasts while its cluster (or place) borders unobserved space.
  if (frontier_goal_) return !frontierGoalLeft(state);
  // Only the goal's own region is brought up to date (the next plan() updates everything).
  const std::optional<double> own =
      utility_.currentOwnUtility(*state.graph, *state.map, current_goal_->target);
  return !own || *own <= config_.utility.epsilon;
}

void DsgPlanner::goalFinished(const PlannerState& state, bool reached) {
  (void)state;
  (void)reached;
  // Reached with utility left, or given up on: either way the target's next sector is used
  // the next time it is a candidate (passive visibility check, Sec. 7.4.3).
  if (current_keyed_) countVisit(*current_keyed_);
  current_goal_.reset();
  current_keyed_.reset();
}

}  // namespace dsgx::planner
