#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/planner/utility.h"
#include "utility_blocks.h"
#include "utility_inputs.h"
#include "utility_region_voxels.h"
#include "utility_regions.h"
#include "utility_segments.h"

namespace dsgx::planner {

namespace layout = dsg::layout;

// A region's primitives of the last update and its voxels (utility_region_voxels.h).
struct UtilityEvaluator::RegionCache {
  // One sphere's or shell's voxels, keyed by its kind and numbers.
  struct Primitive {
    std::array<double, 8> key{};
    detail::MaskList voxels;
    // A sphere's squared radii with the same voxels about the same centre (empty for shells).
    double lo2 = 0.0;
    double hi2 = 0.0;
  };
  std::vector<double> key;
  bool built = false;
  std::vector<Primitive> primitives;  // spheres and shells of the last build
  // The segments of `key`, in the input's order: kept while the key holds (no look-ups).
  std::vector<std::shared_ptr<detail::SharedSegment>> segments;
  std::vector<dsg::NodeId> partners;  // the other place of each segment (increasing)
  // The masks each segment was counted with (null: blocked), in the same order.
  std::vector<const detail::BlockMasks*> counted;
  // The blocks [box_lo, box_hi] holding every segment's ends, so every voxel on their centre
  // lines (a line's voxels lie in the box of its end voxels); empty without segments.
  places::BlockIndex box_lo, box_hi;
  bool boxed = false;
  detail::RegionVoxels voxels;
  detail::RegionEntropy result;
  std::uint64_t seen = 0;  // the full update that last had the region among its inputs
  // The full update whose input the region was last synced to (0: a poll synced it since).
  std::uint64_t synced = 0;
};

namespace {

using Cache = UtilityEvaluator::RegionCache;

// The block box of the segments' ends (RegionCache::box_lo).
void boxSegments(Cache& cache, const std::vector<detail::SegmentKey>& keys,
                 const places::GridGeometry& geometry) {
  cache.boxed = !keys.empty();
  if (!cache.boxed) return;
  cache.box_lo = cache.box_hi = geometry.blockOf(keys.front().lo);
  for (const detail::SegmentKey& k : keys)
    for (const places::GlobalIndex& v : {k.lo, k.hi}) {
      const places::BlockIndex b = geometry.blockOf(v);
      cache.box_lo = {std::min(cache.box_lo.x, b.x), std::min(cache.box_lo.y, b.y),
                      std::min(cache.box_lo.z, b.z)};
      cache.box_hi = {std::max(cache.box_hi.x, b.x), std::max(cache.box_hi.y, b.y),
                      std::max(cache.box_hi.z, b.z)};
    }
}

// Whether a block of `changed` lies in the region's segment box: only then can a check of its
// segments (each reads blocks of its own line only) come out otherwise than at the last update.
bool boxTouched(const Cache& cache, const std::vector<places::BlockIndex>& changed) {
  if (!cache.boxed) return false;
  return std::any_of(changed.begin(), changed.end(), [&](const places::BlockIndex& b) {
    return b.x >= cache.box_lo.x && b.x <= cache.box_hi.x && b.y >= cache.box_lo.y &&
           b.y <= cache.box_hi.y && b.z >= cache.box_lo.z && b.z <= cache.box_hi.z;
  });
}

// Brings the region's primitives to the input's (segments from the shared cache, checked
// there once per update) and its voxels to their union; returns whether a voxel entered or
// left the region. `changed` (a full update's; null for a poll): the blocks whose generation
// changed since the last full update; a region of the same key none of whose segments' blocks
// is among them is as it was (its segments are not visited).
bool syncGeometry(Cache& cache, const detail::RegionInput& in, bool known_same,
                  double tube_radius_m, const places::GridGeometry& geometry,
                  detail::BlockInterestCache& blocks, detail::SegmentCache& segments,
                  const std::vector<places::BlockIndex>* changed) {
  const auto n = static_cast<std::size_t>(geometry.voxels_per_side);
  const std::size_t voxels_per_block = n * n * n;
  assert(!known_same || (cache.built && cache.key == in.key && cache.partners == in.partners));
  const bool same = known_same || (cache.built && cache.key == in.key);
  if (same) {
    // The same primitives: only a segment's blocking can have changed (a partner may have
    // a new id at the same voxel: the ids follow).
    if (!known_same && cache.partners != in.partners) cache.partners = in.partners;
    if (changed != nullptr && !boxTouched(cache, *changed)) return false;
    bool moved = false;
    for (std::size_t k = 0; k < cache.segments.size(); ++k) {
      detail::SharedSegment& s = *cache.segments[k];
      segments.refresh(s, tube_radius_m, geometry, blocks);
      moved = moved || (s.blocked ? nullptr : &s.tube) != cache.counted[k];
    }
    if (!moved) return false;
  } else {
    // Segments kept from the last build, matched by the other place's id (both lists are
    // in increasing id order: one merge, no look-up) and taken when its key is unchanged.
    std::vector<std::shared_ptr<detail::SharedSegment>> kept = std::move(cache.segments);
    const std::vector<dsg::NodeId> kept_partners = std::move(cache.partners);
    cache.segments.clear();
    cache.segments.reserve(in.segments.size());
    std::size_t next = 0;
    for (std::size_t i = 0; i < in.segments.size(); ++i) {
      const detail::SegmentKey& k = in.segments[i];
      while (next < kept.size() && kept_partners[next] < in.partners[i]) ++next;
      std::shared_ptr<detail::SharedSegment> found;
      if (next < kept.size() && kept_partners[next] == in.partners[i] && kept[next]->key == k)
        found = std::move(kept[next++]);
      if (found)
        segments.refresh(*found, tube_radius_m, geometry, blocks);
      else
        found = segments.get(k, tube_radius_m, geometry, blocks);
      cache.segments.push_back(std::move(found));
    }
    cache.partners = in.partners;
    // Segments left behind stay findable for kKeepUpdates (a place that comes back).
    for (const auto& s : kept)
      if (s) segments.keep(*s);
    boxSegments(cache, in.segments, geometry);
    // Spheres and shells that did not change keep their voxel lists (and so their counts):
    std::vector<Cache::Primitive> old = std::move(cache.primitives);
    cache.primitives.clear();
    // by key; a sphere about the same centre whose radius stayed within the range of the
    // same voxels; else by content.
    const auto reuse = [&](const std::array<double, 8>& key) -> Cache::Primitive* {
      for (Cache::Primitive& o : old)
        if (o.voxels && o.key == key) return &o;
      if (key[0] != 0) return nullptr;
      const double r2 = key[4] * key[4];
      for (Cache::Primitive& o : old)
        if (o.voxels && o.key[0] == 0 && o.key[1] == key[1] && o.key[2] == key[2] &&
            o.key[3] == key[3] && o.lo2 <= r2 && r2 < o.hi2)
          return &o;
      return nullptr;
    };
    const auto keep = [&](const std::array<double, 8>& key, detail::MaskList voxels,
                          double lo2, double hi2) {
      for (Cache::Primitive& o : old)
        if (o.voxels && o.key[0] == key[0] && *o.voxels == *voxels) {
          voxels = std::move(o.voxels);
          break;
        }
      cache.primitives.push_back({key, std::move(voxels), lo2, hi2});
    };
    for (const detail::Sphere& p : in.region.spheres) {
      const std::array<double, 8> key{0, p.centre.x(), p.centre.y(), p.centre.z(), p.radius_m,
                                      0, 0, 0};
      if (Cache::Primitive* o = reuse(key)) {
        cache.primitives.push_back({key, std::move(o->voxels), o->lo2, o->hi2});
        continue;
      }
      double lo2 = 0.0, hi2 = 0.0;
      auto voxels = std::make_shared<const detail::BlockMasks>(
          detail::masksOf(detail::primitiveVoxels(p, geometry, &lo2, &hi2), voxels_per_block));
      keep(key, std::move(voxels), lo2, hi2);
    }
    for (const detail::Shell& p : in.region.shells) {
      const std::array<double, 8> key{2,           p.lo.x(), p.lo.y(), p.lo.z(),
                                      p.hi.x(),    p.hi.y(), p.hi.z(), p.thickness_m};
      if (Cache::Primitive* o = reuse(key)) {
        cache.primitives.push_back({key, std::move(o->voxels), 0.0, 0.0});
        continue;
      }
      keep(key,
           std::make_shared<const detail::BlockMasks>(
               detail::masksOf(detail::primitiveVoxels(p, geometry), voxels_per_block)),
           0.0, 0.0);
    }
    cache.key = in.key;
    cache.built = true;
  }
  std::vector<detail::MaskList> lists;
  lists.reserve(cache.primitives.size() + cache.segments.size());
  for (const Cache::Primitive& p : cache.primitives) lists.push_back(p.voxels);
  cache.counted.clear();
  for (const auto& s : cache.segments) {
    cache.counted.push_back(s->blocked ? nullptr : &s->tube);
    if (!s->blocked) lists.push_back(detail::tubeOf(s));
  }
  return cache.voxels.assign(std::move(lists), detail::maskWords(voxels_per_block));
}

// Re-sums the parts whose block entry changed, then the region. Returns the voxels read.
std::size_t evaluate(Cache& cache, detail::BlockInterestCache& blocks,
                     const detail::VoxelInterest& interest) {
  cache.result = cache.voxels.evaluate(blocks, interest);
  return cache.result.visited;
}

bool isKnownClass(const std::string& name, const rooms::ObjectRoomModel& model) {
  const auto& rooms = model.roomClasses();
  return mesh::findClass(name).has_value() ||
         std::find(rooms.begin(), rooms.end(), name) != rooms.end();
}

void checkClassNames(const std::map<std::string, double>& map, const std::string& key,
                     const rooms::ObjectRoomModel& model) {
  for (const auto& [name, value] : map)
    if (!isKnownClass(name, model))
      throw InputError("config key '" + key + "." + name + "': '" + name +
                       "' is neither a class of the label set nor a room class");
}

// The room of an object (its parent place's parent), or nullptr.
const dsg::RoomNodeAttributes* roomOf(const dsg::SceneGraph& graph, const dsg::Node& object) {
  const auto place = object.parent();
  if (!place || !layout::isPlace(*place)) return nullptr;
  const auto room = graph.getNode(*place).parent();
  if (!room || !layout::isRoom(*room)) return nullptr;
  return graph.getNode(*room).as<dsg::RoomNodeAttributes>();
}

}  // namespace

UtilityEvaluator::UtilityEvaluator(const UtilityConfig& config, rooms::ObjectRoomModel model)
    : config_(config),
      model_(std::move(model)),
      weights_(config.semantic_default_weight, config.semantic_class_weights),
      blocks_(std::make_unique<detail::BlockInterestCache>(
          detail::VoxelInterest{config.free_probability_max, config.occupied_probability_min,
                                config.unobserved_at_frontier_only})),
      segments_(std::make_unique<detail::SegmentCache>()),
      inputs_(std::make_unique<std::vector<detail::RegionInput>>()),
      place_inputs_(std::make_unique<detail::PlaceRegionCache>()) {
  validateUtilityConfig(config_, "utility");
  checkClassNames(config_.semantic_class_weights, "utility.semantic_class_weights", model_);
  checkClassNames(config_.object_size_prior_m, "utility.object_size_prior_m", model_);
}

UtilityEvaluator::~UtilityEvaluator() = default;
UtilityEvaluator::UtilityEvaluator(UtilityEvaluator&&) noexcept = default;
UtilityEvaluator& UtilityEvaluator::operator=(UtilityEvaluator&&) noexcept = default;

void UtilityEvaluator::reset() {
  regions_.clear();
  blocks_->clear();
  segments_->clear();
  place_inputs_->clear();
}

const EntityUtility* UtilityEvaluator::findEntity(dsg::NodeId id) const {
  auto it = entities_.find(id);
  return it == entities_.end() ? nullptr : &it->second;
}

const EntityUtility& UtilityEvaluator::getEntity(dsg::NodeId id) const {
  const EntityUtility* e = findEntity(id);
  if (!e) throw NotFoundError("utility: no value for node " + dsg::symbolName(id));
  return *e;
}

double UtilityEvaluator::objectSemanticEntropy(const dsg::SceneGraph& graph,
                                               const dsg::Node& object) const {
  const std::map<std::string, double> q = detail::classProbabilities(object);
  if (q.empty()) return 0.0;
  const double generic = weightedEntropy(q, weights_);
  const dsg::RoomNodeAttributes* room = roomOf(graph, object);
  if (!room || room->semantic_class_probabilities.empty() ||
      !model_.isRoomDetermining(detail::mostProbableClass(q), config_.room_determining_ratio))
    return generic;
  const auto& classes = model_.objectClasses();
  Eigen::VectorXd probs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(classes.size()));
  for (const auto& [name, p] : q)
    if (auto o = model_.findObjectIndex(name)) probs[static_cast<Eigen::Index>(*o)] = p;
  if (!(probs.sum() > 0.0)) return generic;
  std::vector<double> room_probs(model_.roomClasses().size(), 0.0);
  double unknown = 0.0;
  for (const auto& [name, p] : room->semantic_class_probabilities) {
    if (auto r = model_.findRoomIndex(name))
      room_probs[*r] += p;
    else
      unknown += p;
  }
  return conditionalEntropy(probs, model_.matrix(), room_probs, unknown, classes, weights_);
}

UtilityUpdateStats UtilityEvaluator::update(const dsg::SceneGraph& graph,
                                            const places::VoxelMap& map, core::Timings* timings) {
  core::ScopedTimer timer(timings, "planner/utility");
  const auto& layer = map.occupancy();
  const detail::VoxelInterest interest{config_.free_probability_max,
                                       config_.occupied_probability_min,
                                       config_.unobserved_at_frontier_only};
  core::ScopedTimer inputs_timer(timings, "planner/utility_inputs");
  const std::vector<dsg::NodeId> places = detail::placeIds(graph);
  const std::vector<dsg::NodeId> objects = detail::objectIds(graph);
  // The inputs' vectors are kept from the last update (no allocation per place and update).
  std::vector<detail::RegionInput>& inputs = *inputs_;
  place_inputs_->update(graph, places, config_, layer.geometry(), inputs);
  for (dsg::NodeId id : objects) inputs.push_back(detail::objectRegion(graph.getNode(id), config_));
  inputs_timer.stop();

  core::ScopedTimer regions_timer(timings, "planner/utility_regions");
  UtilityUpdateStats stats;
  ++updates_;
  blocks_->beginUpdate(layer);
  blocks_->listChanged();
  segments_->beginUpdate(true);
  // The regions stay in regions_ (no map rebuilt per update); those no input names are
  // dropped after the caches' sweeps (as the regions they held were before).
  // Inputs come in runs of increasing id (places, then objects): each look-up starts at the
  // entry after the last one (constant time while the run goes on).
  auto hint = regions_.begin();
  for (const detail::RegionInput& in : inputs) {
    const auto slot = regions_.try_emplace(hint, in.id);
    hint = std::next(slot);
    std::shared_ptr<RegionCache>& cache = slot->second;
    if (!cache) cache = std::make_shared<RegionCache>();
    cache->seen = updates_;
    ++stats.regions;
    // A kept input is the last full update's: a region synced to it then holds its key.
    const bool known_same = in.kept && cache->synced + 1 == updates_;
    cache->synced = updates_;
    const bool rebuilt = syncGeometry(*cache, in, known_same, config_.edge_tube_radius_m,
                                      layer.geometry(), *blocks_, *segments_,
                                      &blocks_->changed());
    const std::size_t visited = evaluate(*cache, *blocks_, interest);
    if (rebuilt) ++stats.regions_rebuilt;
    if (rebuilt || visited > 0) ++stats.regions_recomputed;
    stats.voxels_visited += visited;
  }
  blocks_->endUpdate();
  segments_->endUpdate();
  std::erase_if(regions_, [this](const auto& r) { return r.second->seen != updates_; });
  stats.segments = segments_->size();
  stats.segment_checks = segments_->checksThisUpdate();
  stats.segments_built = segments_->builtThisUpdate();
  stats.blocks_recomputed = blocks_->blocksRecomputed();
  regions_timer.stop();
  core::ScopedTimer aggregate_timer(timings, "planner/utility_aggregate");
  aggregate(graph, places, objects);
  return stats;
}

std::optional<double> UtilityEvaluator::currentOwnUtility(const dsg::SceneGraph& graph,
                                                         const places::VoxelMap& map,
                                                         dsg::NodeId id) {
  const dsg::Node* node = graph.findNode(id);
  if (node == nullptr || !(layout::isPlace(id) || layout::isObject(id))) return std::nullopt;
  std::optional<detail::RegionInput> input;
  if (layout::isPlace(id)) {
    // The place's segments depend on its neighbours (a scan of their centres, no voxels).
    input = detail::placeRegion(graph, detail::placeIds(graph), id, config_,
                                map.occupancy().geometry());
  } else {
    input = detail::objectRegion(*node, config_);
  }
  if (!input) return std::nullopt;
  const auto& layer = map.occupancy();
  const detail::VoxelInterest interest{config_.free_probability_max,
                                       config_.occupied_probability_min,
                                       config_.unobserved_at_frontier_only};
  std::shared_ptr<RegionCache>& cache = regions_[id];
  if (!cache) cache = std::make_shared<RegionCache>();
  // No endUpdate(): the other regions' block entries and segments stay cached for the next
  // full update.
  blocks_->beginUpdate(layer);
  segments_->beginUpdate(false);
  cache->synced = 0;
  syncGeometry(*cache, *input, false, config_.edge_tube_radius_m, layer.geometry(), *blocks_,
               *segments_, nullptr);
  evaluate(*cache, *blocks_, interest);
  const double entropy = cache->result.entropy;
  if (layout::isPlace(id)) return config_.w_geometric_places * entropy;
  return config_.w_geometric_objects * entropy + objectSemanticEntropy(graph, *node);
}

namespace {

// The nodes of `graph` whose ids carry `prefix`, as a range of its id-sorted node map (a
// prefix is the id's top byte: its ids are contiguous there).
auto nodesWithPrefix(const dsg::SceneGraph& graph, char prefix) {
  const auto& nodes = graph.nodes();
  const auto next = static_cast<char>(static_cast<unsigned char>(prefix) + 1);
  const auto last = static_cast<unsigned char>(prefix) == 0xFF
                        ? nodes.end()
                        : nodes.lower_bound(dsg::NodeSymbol(next, 0).id());
  return std::make_pair(nodes.lower_bound(dsg::NodeSymbol(prefix, 0).id()), last);
}

// Makes `map` hold exactly the entries of `sorted` (increasing ids, each once): entries of
// ids still present are overwritten in place, the others erased or inserted at their place.
// One merge, no allocation for the ids that stay (most of them, update after update).
void assignSorted(std::map<dsg::NodeId, EntityUtility>& map,
                  const std::vector<std::pair<dsg::NodeId, EntityUtility>>& sorted) {
  auto it = map.begin();
  for (const auto& [id, e] : sorted) {
    while (it != map.end() && it->first < id) it = map.erase(it);
    if (it != map.end() && it->first == id) {
      (it++)->second = e;
    } else {
      map.emplace_hint(it, id, e);
    }
  }
  map.erase(it, map.end());
}

}  // namespace

void UtilityEvaluator::aggregate(const dsg::SceneGraph& graph,
                                 const std::vector<dsg::NodeId>& places,
                                 const std::vector<dsg::NodeId>& objects) {
  total_ = 0.0;
  const auto geometric = [&](dsg::NodeId id, double weight) {
    EntityUtility e;
    const detail::RegionEntropy& r = regions_.at(id)->result;
    e.geometric_entropy = r.entropy;
    e.num_voxels = r.num_voxels;
    e.region_voxels = r.region_voxels;
    e.own_utility = weight * r.entropy;
    return e;
  };
  // Every entity of this update with its own terms, in id order (the map's order: total_
  // sums in it, as it always did).
  std::vector<std::pair<dsg::NodeId, EntityUtility>>& own = scratch_entities_;
  own.clear();
  own.reserve(places.size() + objects.size() + 64);
  for (dsg::NodeId id : places) own.emplace_back(id, geometric(id, config_.w_geometric_places));
  for (dsg::NodeId id : objects) {
    EntityUtility e = geometric(id, config_.w_geometric_objects);
    e.semantic_entropy = objectSemanticEntropy(graph, graph.getNode(id));
    e.own_utility += e.semantic_entropy;
    own.emplace_back(id, e);
  }
  for (auto [it, end] = nodesWithPrefix(graph, layout::kBuildingPrefix); it != end; ++it)
    own.emplace_back(it->first, EntityUtility{});
  for (auto [it, end] = nodesWithPrefix(graph, layout::kRoomPrefix); it != end; ++it) {
    if (const auto* room = it->second.as<dsg::RoomNodeAttributes>()) {
      EntityUtility e;
      e.semantic_entropy = weightedEntropy(room->semantic_class_probabilities, weights_);
      e.own_utility = e.semantic_entropy;
      own.emplace_back(it->first, e);
    }
  }
  // Places, objects, buildings and rooms are each sorted; ids of one prefix never meet
  // another's, so a stable sort by id only interleaves the runs.
  std::stable_sort(own.begin(), own.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  assignSorted(entities_, own);
  for (auto& [id, e] : entities_) {
    e.utility = e.own_utility;
    total_ += e.own_utility;
  }
  // Upwards, layer by layer: objects -> places -> rooms -> building.
  const auto is_building = [](dsg::NodeId id) {
    return dsg::NodeSymbol(id).prefix() == layout::kBuildingPrefix;
  };
  const auto addToParent = [&](dsg::NodeId id, bool (*is_parent)(dsg::NodeId)) {
    const auto parent = graph.getNode(id).parent();
    if (parent && is_parent(*parent)) entities_[*parent].utility += entities_.at(id).utility;
  };
  for (dsg::NodeId id : objects) addToParent(id, &layout::isPlace);
  for (dsg::NodeId id : places) addToParent(id, &layout::isRoom);
  std::vector<dsg::NodeId> room_ids;
  for (const auto& [id, e] : entities_)
    if (layout::isRoom(id)) room_ids.push_back(id);
  for (dsg::NodeId id : room_ids) addToParent(id, +is_building);
}

std::vector<Candidate> UtilityEvaluator::candidates(double epsilon) const {
  std::vector<Candidate> out;
  for (const auto& [id, e] : entities_)
    if ((layout::isPlace(id) || layout::isObject(id)) && e.own_utility > epsilon)
      out.push_back({id, e.own_utility});
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.utility != b.utility ? a.utility > b.utility : a.id < b.id;
  });
  return out;
}

void UtilityEvaluator::writeToGraph(dsg::SceneGraph& graph) const {
  for (const auto& [id, e] : entities_) {
    dsg::Node* node = graph.findNode(id);
    if (!node) continue;
    nlohmann::json& metadata = node->attributes().metadata;
    metadata[layout::keys::kUtility] = e.utility;
    metadata[layout::keys::kEntropy] = {{"geometric", e.geometric_entropy},
                                        {"semantic", e.semantic_entropy},
                                        {"own_utility", e.own_utility},
                                        {"num_voxels", e.num_voxels}};
  }
}

}  // namespace dsgx::planner
