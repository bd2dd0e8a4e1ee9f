#pragma once
// The weighted-entropy utility of a scene graph's entities (thesis Section 7.3, eq. 7.17-7.31,
// in its general form rather than the places-only eq. 7.32). Entropies are in nats.
//
// Geometry (eq. 7.12-7.18). Each place p and object o has a region of voxels of interest Y:
//   Y_p = voxels whose centre lies in p's sphere of influence (radius = `distance`, i.e. to
//         its basis points) or within `edge_tube_radius_m` of the straight segment to a place
//         q closer than `edge_max_length_m`, unless that segment's centre line crosses a
//         settled occupied voxel (no straight edge can exist there). The segment joins the
//         centres of the voxels holding p's and q's centres (places sit at voxel centres, so
//         this is their centres) and is sampled from the lexicographically smaller voxel: p and
//         q share one segment, the same voxels and the same blocking (a voxel on it counts once
//         in Y_p and once in Y_q);
//   Y_o = voxels in the shell of `object_shell_m` around o's box (box grown to the class's
//         size prior first), outside the box.
//   H(e^g) = sum_{v in Y_e} h(v),   h(v) = -p log p - (1-p) log(1-p) for an unobserved
//   (p = 0.5) or uncertain voxel, 0 for a settled one (eq. 7.13/7.14, the voxel's occupancy
//   read as a Bernoulli variable as in eq. 7.30). A voxel in k regions counts once in each:
//   that is eq. 7.18's weight kappa = k.
// Semantics (eq. 7.24-7.26, with the minus sign of an entropy):
//   H_w(o^s) = -sum_l w_l P(o = l) log P(o = l)    (object class distribution, eq. 7.26)
//   H_w(r^s) = -sum_l w_l P(r = l) log P(r = l)    (room class distribution, eq. 7.25)
//   H_w(o^s | r^s) = sum_r P(r) H_w(o^s | r = r), where P(o = l | r, z) ∝ P(o = l) P(l | r)
//   fuses the object's class distribution with the room's conditional P(o | r) of
//   rooms::ObjectRoomModel (a room class the model does not know contributes H_w(o^s)).
//   An object uses the conditional term when its most probable class is room-determining
//   (max_r P(o|r) / min_r P(o|r) > room_determining_ratio) and its parent place has a room
//   with a class distribution; otherwise H_w(o^s).
// Utility and aggregation (eq. 7.31, with the object/place geometric weights as in 7.12/7.16):
//   own(o) = w_go H(o^g) + S(o),   S(o) = H_w(o^s | r^s) or H_w(o^s)
//   own(p) = w_gp H(p^g),          U(p) = own(p) + sum_{objects o under p} U(o)
//   own(r) = H_w(r^s),             U(r) = own(r) + sum_{places p in r} U(p)
//   U(B) = sum_{rooms r in B} U(r);   total() = the whole sum over every entity, eq. 7.31
//   without the trajectory term, which depends on a path (trajectoryUtility()).
// Incremental: a segment (one per unordered pair of voxels) is built once -- its voxel list
// and its centre line's voxels depend only on its ends -- and its blocking is re-read only
// when a block its centre line reads changed (Block::generation); segments stay cached for a
// few updates after their places left. Each occupancy block's voxel codes (of interest:
// unobserved at the frontier, uncertain) are computed once per change of the block or of a
// face neighbour (Block::generation) and shared by every region over the block. A region
// keeps its primitives (sphere or shell, and pointers to its segments while its key -- position,
// radius, box, nearby places' voxels -- holds), each primitive's voxels as one bit mask per
// block, and per block the OR of its primitives' masks: when primitives come or go (a
// neighbour moved, a segment got blocked) only the blocks they touch are re-ORed; a sphere
// whose radius changed without crossing a voxel centre keeps its voxels. Each block's
// partial sum (unobserved voxels of interest counted by popcount, times log 2, plus the
// uncertain voxels' entropies) is re-summed only when that block's mask or its masks of
// interest changed. Sums run in block order, so the incremental values are bit-identical to
// a fresh evaluation. Semantic terms are
// recomputed every update (no voxels).
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/planner/utility_config.h"
#include "dsgx/rooms/object_room_model.h"

namespace dsgx::planner {

// Entropy of a Bernoulli variable with P(1) = p [nats]; 0 at p = 0 and p = 1.
double binaryEntropy(double p);

// Per-class semantic weights w^{s,l}: the configured weight, or the default.
class ClassWeights {
 public:
  ClassWeights(double default_weight, std::map<std::string, double> weights)
      : default_(default_weight), weights_(std::move(weights)) {}
  double operator()(const std::string& class_name) const;

 private:
  double default_;
  std::map<std::string, double> weights_;
};

// -sum_l w_l p_l log p_l over a class distribution {class: p} [nats] (eq. 7.25/7.26).
double weightedEntropy(const std::map<std::string, double>& probabilities,
                       const ClassWeights& weights);

// H_w(o | r) = sum_r P(r) H_w(P(. | r, o)) with P(l | r, o) ∝ P(o = l) P(l | r) (eq. 7.24's
// conditional term). `object_probs` over classes; `p_object_given_room`: rows = classes (same
// order as `classes`), columns = room classes; `room_probs` P(r) per column;
// `unknown_room_mass` the probability of room classes the table does not know, which takes
// the unconditioned H_w(o). A room class under which the object's distribution has zero
// likelihood also takes H_w(o).
double conditionalEntropy(const Eigen::VectorXd& object_probs,
                          const Eigen::MatrixXd& p_object_given_room,
                          const std::vector<double>& room_probs, double unknown_room_mass,
                          const std::vector<std::string>& classes, const ClassWeights& weights);

// One entity's values. For places and objects the geometric part is its region's; rooms and
// the building have only semantic / aggregated values.
struct EntityUtility {
  double geometric_entropy = 0.0;  // H(e^g): sum of h(v) over the voxels of interest [nats]
  double semantic_entropy = 0.0;   // weighted semantic entropy of the entity itself [nats]
  double own_utility = 0.0;        // w_g * geometric_entropy + semantic_entropy
  double utility = 0.0;            // own_utility + the children's utility (aggregation)
  std::size_t num_voxels = 0;      // voxels of interest (unobserved or uncertain) in the region
  std::size_t region_voxels = 0;   // every voxel of the region
};

struct Candidate {
  dsg::NodeId id = 0;
  double utility = 0.0;  // the entity's own utility
};

// What one update did.
struct UtilityUpdateStats {
  std::size_t regions = 0;             // place and object regions in the graph
  std::size_t regions_recomputed = 0;  // of which recomputed from voxels this update
  std::size_t regions_rebuilt = 0;     // of which a voxel entered or left (geometry)
  std::size_t voxels_visited = 0;      // voxels read by the recomputation
  std::size_t blocks_recomputed = 0;   // occupancy blocks whose voxel codes were recomputed
  std::size_t segments = 0;            // potential-edge segments cached (one per place pair)
  std::size_t segment_checks = 0;      // of which whose blocking was re-read this update
  std::size_t segments_built = 0;      // of which new this update (their voxels built)
};

namespace detail {
class BlockInterestCache;  // utility_blocks.h
class SegmentCache;        // utility_segments.h
struct RegionInput;        // utility_inputs.h
class PlaceRegionCache;    // utility_inputs.h
}

class UtilityEvaluator {
 public:
  // Throws InputError naming the key on a bad configuration (all weights zero, a class in
  // semantic_class_weights / object_size_prior_m that is neither an object class of the label
  // set nor a room class of `model`).
  explicit UtilityEvaluator(const UtilityConfig& config = {},
                            rooms::ObjectRoomModel model = rooms::ObjectRoomModel::defaults());

  ~UtilityEvaluator();
  UtilityEvaluator(UtilityEvaluator&&) noexcept;
  UtilityEvaluator& operator=(UtilityEvaluator&&) noexcept;

  const UtilityConfig& config() const { return config_; }
  const rooms::ObjectRoomModel& model() const { return model_; }

  // Recomputes the regions whose geometry or voxels changed since the last update and every
  // semantic term, then aggregates. Entities that left the graph are forgotten. Timer
  // "planner/utility" when `timings` is set. A node of the place / object layer whose
  // attributes are not of the layer's type throws InputError naming it.
  UtilityUpdateStats update(const dsg::SceneGraph& graph, const places::VoxelMap& map,
                            core::Timings* timings = nullptr);
  // Forgets every cached region: the next update recomputes everything.
  void reset();

  // The own utility of one place or object from the current graph and map, recomputing only
  // that entity's region (through the same caches, so it equals what update() would give it;
  // entities() is not changed). For the planner's replan poll (~1 Hz while travelling), which
  // needs only the current goal. nullopt when the node is not a place or object of the graph.
  std::optional<double> currentOwnUtility(const dsg::SceneGraph& graph,
                                          const places::VoxelMap& map, dsg::NodeId id);

  // Values per node (places, objects, rooms, buildings), sorted by id.
  const std::map<dsg::NodeId, EntityUtility>& entities() const { return entities_; }
  const EntityUtility* findEntity(dsg::NodeId id) const;
  // Throws NotFoundError naming the symbol.
  const EntityUtility& getEntity(dsg::NodeId id) const;
  // The utility of the whole graph, eq. 7.31 without the trajectory term [nats].
  double total() const { return total_; }

  // Places and objects whose own utility exceeds `epsilon`, by decreasing utility, ties by
  // increasing id.
  std::vector<Candidate> candidates(double epsilon) const;
  std::vector<Candidate> candidates() const { return candidates(config_.epsilon); }

  // The trajectory term of a candidate path's cost-utility: w_trajectory x the relative change
  // of the pose graph's D-optimality the path would cause.
  double trajectoryUtility(double relative_d_opt_change) const {
    return config_.w_trajectory * relative_d_opt_change;
  }

  // Stores, in each evaluated node's metadata, kUtility = utility and kEntropy =
  // {"geometric": nats, "semantic": nats, "own_utility": nats, "num_voxels": n}. Nodes the
  // graph does not hold are skipped.
  void writeToGraph(dsg::SceneGraph& graph) const;

  struct RegionCache;  // utility_evaluator.cc

 private:
  // S(o): H_w(o^s | r^s) for a room-determining object in a labelled room, else H_w(o^s).
  double objectSemanticEntropy(const dsg::SceneGraph& graph, const dsg::Node& object) const;
  // Fills entities_ and total_ from the cached regions and the semantic terms.
  void aggregate(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
                 const std::vector<dsg::NodeId>& objects);

  UtilityConfig config_;
  rooms::ObjectRoomModel model_;
  ClassWeights weights_;
  std::map<dsg::NodeId, EntityUtility> entities_;
  // aggregate()'s entities of one update, sorted before they replace entities_' (a buffer).
  std::vector<std::pair<dsg::NodeId, EntityUtility>> scratch_entities_;
  std::map<dsg::NodeId, std::shared_ptr<RegionCache>> regions_;
  std::uint64_t updates_ = 0;  // full updates (RegionCache::seen)
  std::unique_ptr<detail::BlockInterestCache> blocks_;  // per-block voxel codes
  std::unique_ptr<detail::SegmentCache> segments_;      // per place pair
  // The last update's region inputs, reused as buffers by the next.
  std::unique_ptr<std::vector<detail::RegionInput>> inputs_;
  // Builds the places' inputs of a full update, keeping those no change came near.
  std::unique_ptr<detail::PlaceRegionCache> place_inputs_;
  double total_ = 0.0;
};

}  // namespace dsgx::planner
