#include "utility_inputs.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <unordered_map>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/index.h"

namespace dsgx::planner::detail {
namespace {

namespace layout = dsg::layout;

void append(std::vector<double>& key, const Eigen::Vector3d& v) {
  key.insert(key.end(), {v.x(), v.y(), v.z()});
}

Eigen::Vector3d vec3(const nlohmann::json& j, const dsg::Node& node, const char* what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number())
    throw InputError("object " + node.symbol().str() + ": metadata '" + layout::keys::kAabb +
                     "." + what + "' is not [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// The object's box [lo, hi].
std::pair<Eigen::Vector3d, Eigen::Vector3d> objectBox(const dsg::Node& node) {
  const auto& attrs = *node.as<dsg::ObjectNodeAttributes>();
  const auto it = attrs.metadata.find(layout::keys::kAabb);
  if (it != attrs.metadata.end()) {
    if (!it->is_object() || !it->contains("min") || !it->contains("max"))
      throw InputError("object " + node.symbol().str() + ": metadata '" + layout::keys::kAabb +
                       "' is not {\"min\": [x, y, z], \"max\": [x, y, z]}");
    const Eigen::Vector3d lo = vec3((*it)["min"], node, "min");
    const Eigen::Vector3d hi = vec3((*it)["max"], node, "max");
    return {lo.cwiseMin(hi), lo.cwiseMax(hi)};
  }
  const dsg::BoundingBox& bb = attrs.bounding_box;
  if (bb.type != dsg::BoundingBox::Type::kInvalid) {
    // Axis-aligned bounds of the (possibly rotated) box.
    const Eigen::Vector3d half =
        bb.rotation.toRotationMatrix().cwiseAbs() * (0.5 * bb.dimensions.cwiseAbs());
    return {bb.center - half, bb.center + half};
  }
  return {attrs.position, attrs.position};
}

// The segment from the voxel `own` to `other`, and the other end's voxel in the key.
void addSegment(RegionInput& in, const places::GlobalIndex& own, const places::GlobalIndex& other,
                dsg::NodeId other_id) {
  in.segments.push_back(segmentKey(own, other));
  in.partners.push_back(other_id);
  in.key.insert(in.key.end(), {static_cast<double>(other.x), static_cast<double>(other.y),
                               static_cast<double>(other.z)});
}

// Empties the input; its vectors keep their capacity.
void clearKeepingCapacity(RegionInput& in) {
  in.id = 0;
  in.region.spheres.clear();
  in.region.shells.clear();
  in.segments.clear();
  in.partners.clear();
  in.key.clear();
}

// A place's input without its segments: its sphere of influence (none for a negative radius)
// and the key's centre and radius. The input's vectors keep their capacity.
void startPlaceInput(RegionInput& in, dsg::NodeId id, const Eigen::Vector3d& centre,
                     double radius) {
  clearKeepingCapacity(in);
  in.id = id;
  if (radius >= 0.0) in.region.spheres.push_back({centre, radius});
  append(in.key, centre);
  in.key.push_back(radius);
}

// Spatial hash with cells of edge_max_length_m (none when it is not positive): a place's
// partners lie in the 27 cells around its own. The places sorted by cell (then index); each
// cell a range of them.
struct PlaceCells {
  PlaceCells(const std::vector<Eigen::Vector3d>& centre, double max_len) : max_len_(max_len) {
    if (max_len <= 0.0) return;
    by_cell.reserve(centre.size());
    for (std::size_t k = 0; k < centre.size(); ++k) by_cell.emplace_back(cellOf(centre[k]), k);
    std::sort(by_cell.begin(), by_cell.end());
    for (std::size_t i = 0; i < by_cell.size();) {
      std::size_t j = i;
      while (j < by_cell.size() && by_cell[j].first == by_cell[i].first) ++j;
      cells[by_cell[i].first] = {i, j};
      i = j;
    }
  }
  places::GlobalIndex cellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d c = (p / max_len_).array().floor();
    return {static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z())};
  }
  // f(index) for every place of the 27 cells about cell c (cell by cell, each in index order).
  template <class F>
  void forEachNear(const places::GlobalIndex& c, F&& f) const {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == cells.end()) continue;
          for (std::size_t i = it->second.first; i < it->second.second; ++i) f(by_cell[i].second);
        }
  }
  double max_len_;
  std::vector<std::pair<places::GlobalIndex, std::size_t>> by_cell;
  std::unordered_map<places::GlobalIndex, std::pair<std::size_t, std::size_t>, places::GlobalIndexHash> cells;
};

// The places' centres [m], sphere radii (distance + sphere_margin_m) [m] and centre voxels, in
// the order of `places`.
struct PlaceGeometry {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radius;
  std::vector<places::GlobalIndex> voxel;
};

PlaceGeometry readPlaces(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
                         const UtilityConfig& config, const places::GridGeometry& geometry) {
  PlaceGeometry out;
  out.centre.reserve(places.size());
  out.radius.reserve(places.size());
  out.voxel.reserve(places.size());
  for (dsg::NodeId id : places) {
    const auto& attrs = *graph.getNode(id).as<dsg::PlaceNodeAttributes>();
    out.centre.push_back(attrs.position);
    out.radius.push_back(attrs.distance + config.sphere_margin_m);
    out.voxel.push_back(geometry.globalIndexOf(attrs.position));
  }
  return out;
}

// Every place's partners (the others within max_len, centre to centre), in increasing index:
// adjacent[offset[k], offset[k + 1]) for place k.
struct PartnerLists {
  std::vector<std::size_t> offset;
  std::vector<std::uint32_t> adjacent;
};

// Each pair is tested once (from its smaller index; the squared distance is the same either
// way round, bit for bit), against the places of the 27 cells around the smaller one's, which
// are gathered once per cell.
PartnerLists nearbyPairs(const std::vector<Eigen::Vector3d>& centre, double max_len) {
  const double max2 = max_len * max_len;
  const PlaceCells grid(centre, max_len);
  const auto& by_cell = grid.by_cell;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (smaller, larger)
  std::vector<std::size_t> degree(centre.size() + 1, 0);
  std::vector<std::uint32_t> around;  // the places of the 27 cells about one cell
  for (std::size_t i = 0; i < by_cell.size();) {
    const places::GlobalIndex c = by_cell[i].first;
    std::size_t j = i;
    while (j < by_cell.size() && by_cell[j].first == c) ++j;
    around.clear();
    grid.forEachNear(c, [&](std::size_t l) { around.push_back(static_cast<std::uint32_t>(l)); });
    for (std::size_t p = i; p < j; ++p) {
      const std::size_t k = by_cell[p].second;
      for (std::uint32_t l : around) {
        if (l <= k || (centre[l] - centre[k]).squaredNorm() > max2) continue;
        pairs.emplace_back(static_cast<std::uint32_t>(k), l);
        ++degree[k];
        ++degree[l];
      }
    }
    i = j;
  }
  PartnerLists out;
  out.offset.assign(centre.size() + 1, 0);
  for (std::size_t k = 0; k < centre.size(); ++k) out.offset[k + 1] = out.offset[k] + degree[k];
  out.adjacent.resize(out.offset.back());
  std::vector<std::size_t> fill(out.offset.begin(), out.offset.end() - 1);
  for (const auto& [k, l] : pairs) {
    out.adjacent[fill[k]++] = l;
    out.adjacent[fill[l]++] = k;
  }
  for (std::size_t k = 0; k < centre.size(); ++k)
    std::sort(out.adjacent.begin() + static_cast<std::ptrdiff_t>(out.offset[k]),
              out.adjacent.begin() + static_cast<std::ptrdiff_t>(out.offset[k + 1]));
  return out;
}

}  // namespace

std::vector<dsg::NodeId> placeIds(const dsg::SceneGraph& graph) {
  std::vector<dsg::NodeId> out;
  if (!graph.layerKeys().count(layout::kPlaceLayer)) return out;
  for (dsg::NodeId id : graph.nodeIds(layout::kPlaceLayer)) {
    if (!layout::isPlace(id)) continue;
    if (!graph.getNode(id).as<dsg::PlaceNodeAttributes>())
      throw InputError("place " + dsg::symbolName(id) + ": attributes are not PlaceNodeAttributes");
    out.push_back(id);
  }
  return out;
}

std::vector<dsg::NodeId> objectIds(const dsg::SceneGraph& graph) {
  std::vector<dsg::NodeId> out;
  if (!graph.layerKeys().count(layout::kObjectLayer)) return out;
  for (dsg::NodeId id : graph.nodeIds(layout::kObjectLayer)) {
    if (!layout::isObject(id)) continue;
    if (!graph.getNode(id).as<dsg::ObjectNodeAttributes>())
      throw InputError("object " + dsg::symbolName(id) +
                       ": attributes are not ObjectNodeAttributes");
    out.push_back(id);
  }
  return out;
}

std::vector<RegionInput> placeRegions(const dsg::SceneGraph& graph,
                                      const std::vector<dsg::NodeId>& places,
                                      const UtilityConfig& config,
                                      const places::GridGeometry& geometry) {
  std::vector<RegionInput> out;
  placeRegions(graph, places, config, geometry, out);
  return out;
}

void placeRegions(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
                  const UtilityConfig& config, const places::GridGeometry& geometry,
                  std::vector<RegionInput>& out) {
  const PlaceGeometry read = readPlaces(graph, places, config, geometry);
  const auto& [centre, radius, voxel] = read;
  const double max_len = config.edge_max_length_m;
  out.resize(places.size());
  for (std::size_t k = 0; k < places.size(); ++k) {
    startPlaceInput(out[k], places[k], centre[k], radius[k]);
  }
  if (max_len <= 0.0) return;
  const PartnerLists partners = nearbyPairs(centre, max_len);
  for (std::size_t k = 0; k < places.size(); ++k) {
    RegionInput& in = out[k];
    const auto first = partners.adjacent.begin() + static_cast<std::ptrdiff_t>(partners.offset[k]);
    const auto last = partners.adjacent.begin() + static_cast<std::ptrdiff_t>(partners.offset[k + 1]);
    const auto count = static_cast<std::size_t>(last - first);
    in.segments.reserve(count);
    in.partners.reserve(count);
    in.key.reserve(in.key.size() + 3 * count);
    for (auto it = first; it != last; ++it) addSegment(in, voxel[k], voxel[*it], places[*it]);
  }
}

void PlaceRegionCache::clear() {
  ids_.clear();
  centre_.clear();
  radius_.clear();
  max_len_m_ = voxel_m_ = -1.0;
  kept_ = 0;
}

void PlaceRegionCache::update(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
                              const UtilityConfig& config, const places::GridGeometry& geometry,
                              std::vector<RegionInput>& inputs) {
  const double max_len = config.edge_max_length_m;
  const bool comparable = max_len == max_len_m_ && geometry.voxel_size_m == voxel_m_;
  const std::size_t n = places.size();
  PlaceGeometry read = readPlaces(graph, places, config, geometry);
  auto& [centre, radius, voxel] = read;
  std::vector<std::ptrdiff_t> before(n, -1);  // the place's index in the last update
  std::vector<char> dirty(n, 1);
  std::vector<Eigen::Vector3d> touched;  // old and new centres of places that came, went, moved
  std::size_t prev = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (; prev < ids_.size() && ids_[prev] < places[k]; ++prev) touched.push_back(centre_[prev]);
    if (prev < ids_.size() && ids_[prev] == places[k]) {
      before[k] = static_cast<std::ptrdiff_t>(prev);
      dirty[k] = !(comparable && centre_[prev] == centre[k] && radius_[prev] == radius[k]);
      if (dirty[k]) touched.push_back(centre_[prev]);
      ++prev;
    }
    if (dirty[k]) touched.push_back(centre[k]);
  }
  for (; prev < ids_.size(); ++prev) touched.push_back(centre_[prev]);
  const PlaceCells grid(centre, max_len);
  if (max_len > 0.0)
    for (const Eigen::Vector3d& q : touched)
      grid.forEachNear(grid.cellOf(q), [&](std::size_t l) { dirty[l] = 1; });
  const double max2 = max_len * max_len;
  std::vector<RegionInput> next(n);
  std::vector<std::size_t> partners;
  kept_ = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (before[k] >= 0) next[k] = std::move(inputs[static_cast<std::size_t>(before[k])]);
    RegionInput& in = next[k];
    in.kept = !dirty[k];
    if (in.kept) {
      ++kept_;
      continue;
    }
    startPlaceInput(in, places[k], centre[k], radius[k]);
    if (max_len <= 0.0) continue;
    partners.clear();
    grid.forEachNear(grid.cellOf(centre[k]), [&](std::size_t l) {
      // The test placeRegions makes (a NaN distance is not "beyond reach" there either).
      if (l != k && !((centre[l] - centre[k]).squaredNorm() > max2)) partners.push_back(l);
    });
    std::sort(partners.begin(), partners.end());
    for (std::size_t l : partners) addSegment(in, voxel[k], voxel[l], places[l]);
  }
  inputs = std::move(next);
  ids_ = places;
  centre_ = std::move(centre);
  radius_ = std::move(radius);
  max_len_m_ = max_len;
  voxel_m_ = geometry.voxel_size_m;
}

std::optional<RegionInput> placeRegion(const dsg::SceneGraph& graph,
                                       const std::vector<dsg::NodeId>& places, dsg::NodeId id,
                                       const UtilityConfig& config,
                                       const places::GridGeometry& geometry) {
  const auto it = std::lower_bound(places.begin(), places.end(), id);
  if (it == places.end() || *it != id) return std::nullopt;
  const auto centreOf = [&](dsg::NodeId p) {
    return graph.getNode(p).as<dsg::PlaceNodeAttributes>()->position;
  };
  const auto& attrs = *graph.getNode(id).as<dsg::PlaceNodeAttributes>();
  const Eigen::Vector3d centre = attrs.position;
  const double radius = attrs.distance + config.sphere_margin_m;
  RegionInput in;
  in.id = id;
  if (radius >= 0.0) in.region.spheres.push_back({centre, radius});
  append(in.key, centre);
  in.key.push_back(radius);
  const double max_len = config.edge_max_length_m;
  if (max_len <= 0.0) return in;
  // Every place within edge_max_length_m, in id order: placeRegions' hash cells hold them all.
  const double max2 = max_len * max_len;
  const places::GlobalIndex own = geometry.globalIndexOf(centre);
  for (dsg::NodeId other : places) {
    if (other == id) continue;
    const Eigen::Vector3d c = centreOf(other);
    if ((c - centre).squaredNorm() > max2) continue;
    addSegment(in, own, geometry.globalIndexOf(c), other);
  }
  return in;
}

RegionInput objectRegion(const dsg::Node& object, const UtilityConfig& config) {
  auto [lo, hi] = objectBox(object);
  const std::string cls = mostProbableClass(classProbabilities(object));
  const auto prior = config.object_size_prior_m.find(cls);
  if (prior != config.object_size_prior_m.end()) {
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    const Eigen::Vector3d half = (0.5 * (hi - lo)).cwiseMax(0.5 * prior->second);
    lo = c - half;
    hi = c + half;
  }
  RegionInput in;
  in.id = object.id();
  in.region.shells.push_back({lo, hi, config.object_shell_m});
  append(in.key, lo);
  append(in.key, hi);
  return in;
}

std::map<std::string, double> classProbabilities(const dsg::Node& object) {
  std::map<std::string, double> out;
  const nlohmann::json& metadata = object.attributes().metadata;
  const auto it = metadata.find(layout::keys::kClassProbabilities);
  if (it == metadata.end()) return out;
  const auto bad = [&](const std::string& why) {
    return InputError("object " + object.symbol().str() + ": metadata '" +
                      layout::keys::kClassProbabilities + "' " + why);
  };
  if (!it->is_object()) throw bad("is not an object {class: probability}");
  for (auto e = it->begin(); e != it->end(); ++e) {
    if (!e->is_number()) throw bad("entry '" + e.key() + "' is not a number");
    const double p = e->get<double>();
    if (!std::isfinite(p) || p < 0.0) throw bad("entry '" + e.key() + "' is not in [0, 1]");
    out[e.key()] = p;
  }
  return out;
}

std::string mostProbableClass(const std::map<std::string, double>& probabilities) {
  std::string best;
  double best_p = -1.0;
  for (const auto& [name, p] : probabilities)
    if (p > best_p) {
      best = name;
      best_p = p;
    }
  return best;
}

}  // namespace dsgx::planner::detail
