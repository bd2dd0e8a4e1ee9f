// Incremental extraction of the places layer from the GVD (see place_extractor.h).
#include "dsgx/places/place_extractor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/place_queries.h"
#include "place_clustering.h"
#include "place_region.h"
#include "place_support.h"

namespace dsgx::places {

using dsg::NodeId;
using place_detail::Candidate;
using place_detail::Cluster;
using place_detail::PlaceRecord;
using place_detail::RegionPlan;

struct PlaceExtractor::State : place_detail::PlaceIndex {};

namespace {

const PlacesConfig& validated(const PlacesConfig& c) {
  config::validateConfig(c, "places");
  return c;
}

// Candidates of the region: GVD voxels of its cells not held by a place outside it, plus the
// old region places' own voxels; only voxels still on the GVD with enough clearance.
std::vector<Candidate> gatherCandidates(const place_detail::PlaceIndex& index, const RegionPlan& plan,
                                        const Layer<EsdfVoxel>& esdf, double min_distance_m) {
  std::vector<GlobalIndex> voxels;
  for (const BlockIndex& cell : plan.cells) {
    const auto it = index.gvd_cells.find(cell);
    if (it == index.gvd_cells.end()) continue;
    for (const GlobalIndex& g : it->second) {
      const NodeId label = index.labels.get(g);
      if (label != 0 && !plan.old_set.count(label)) continue;
      voxels.push_back(g);
    }
  }
  for (const NodeId id : plan.old_places)
    for (const GlobalIndex& g : index.places.at(id).voxels) voxels.push_back(g);
  std::sort(voxels.begin(), voxels.end());
  voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());

  const GridGeometry& geo = esdf.geometry();
  std::vector<Candidate> out;
  out.reserve(voxels.size());
  for (const GlobalIndex& g : voxels) {
    const EsdfVoxel* v = esdf.findVoxel(g);
    if (!v || !v->is_gvd || v->distance_m < min_distance_m) continue;
    out.push_back({g, geo.centerOf(g), v->distance_m, v->num_basis_points});
  }
  return out;
}

// Position hysteresis: a cluster holding the voxel an old region place stood at keeps that place
// there while the voxel's basis count is within `margin` of the seed's. Among several such
// voxels (places merging) the first in seed order wins.
void keepPreviousPositions(const place_detail::PlaceIndex& index, const RegionPlan& plan,
                           const std::vector<Candidate>& candidates,
                           std::vector<Cluster>& clusters, int margin) {
  if (margin < 0 || plan.old_places.empty()) return;
  const GridGeometry& geo = *index.geometry;
  std::unordered_set<GlobalIndex, GlobalIndexHash> previous;
  for (const NodeId id : plan.old_places)
    previous.insert(geo.globalIndexOf(index.places.at(id).position_m));
  for (Cluster& c : clusters) {
    if (previous.count(candidates[c.seed].index)) continue;  // the best voxel is a place's already
    const int least = candidates[c.seed].num_basis_points - margin;
    std::optional<std::size_t> keep;
    for (const std::size_t i : c.members)
      if (candidates[i].num_basis_points >= least && previous.count(candidates[i].index) &&
          (!keep || i < *keep))
        keep = i;
    if (keep) c.node = *keep;
  }
}

}  // namespace

PlaceExtractor::PlaceExtractor(PlacesConfig config, core::Timings* timings)
    : config_(validated(config)), timings_(timings), state_(std::make_unique<State>()) {}
PlaceExtractor::~PlaceExtractor() = default;
PlaceExtractor::PlaceExtractor(PlaceExtractor&&) noexcept = default;
PlaceExtractor& PlaceExtractor::operator=(PlaceExtractor&&) noexcept = default;

std::size_t PlaceExtractor::numPlaces() const { return state_->places.size(); }

void PlaceExtractor::addFootprint(const Eigen::Vector3d& floor_m, double radius_m) {
  if (!floor_m.allFinite() || !std::isfinite(radius_m) || radius_m < 0.0)
    throw InputError("places: a footprint needs a finite floor point and radius >= 0");
  state_->pending_footprint.emplace_back(floor_m, radius_m);
}

std::size_t PlaceExtractor::footprintVoxels() const { return state_->footprint.size(); }

std::vector<GlobalIndex> PlaceExtractor::placeVoxels(NodeId place) const {
  const auto it = state_->places.find(place);
  return it == state_->places.end() ? std::vector<GlobalIndex>{} : it->second.voxels;
}

PlaceUpdateStats PlaceExtractor::update(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                                        const Eigen::Vector3d& sensor_m, std::uint64_t stamp_ns) {
  return run(esdf, graph, &sensor_m, stamp_ns, config_.position_hysteresis_basis_points);
}

PlaceUpdateStats PlaceExtractor::extractAll(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                                            std::uint64_t stamp_ns) {
  // No hysteresis: the final graph's places stand at their clusters' best voxels, as a batch
  // extraction of the map puts them (clearance decides rooms at 5 cm margins).
  return run(esdf, graph, nullptr, stamp_ns, -1);
}

PlaceUpdateStats PlaceExtractor::run(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                                     const Eigen::Vector3d* sensor_m, std::uint64_t stamp_ns,
                                     int hysteresis_basis_points) {
  core::ScopedTimer timer(timings_, "places/place_update");
  const auto t0 = std::chrono::steady_clock::now();
  State& s = *state_;
  const GridGeometry& geo = esdf.geometry();
  if (!s.geometry) {
    s.geometry = geo;
    s.labels.reset(geo.voxels_per_side, 0);
  } else if (s.geometry->voxel_size_m != geo.voxel_size_m ||
             s.geometry->voxels_per_side != geo.voxels_per_side) {
    throw InputError("places: the ESDF's grid geometry changed between updates");
  }

  place_detail::addPendingFootprint(
      s, geo, place_detail::supportDropVoxels(config_.max_support_drop_m, geo.voxel_size_m));
  PlaceUpdateStats stats;
  RegionPlan plan =
      place_detail::planRegion(s, esdf.gvd(), esdf.layer(), sensor_m, config_.active_radius_m);
  stats.resynced = plan.resynced;
  stats.region_cells = plan.cells.size();

  std::vector<Candidate> candidates =
      gatherCandidates(s, plan, esdf.layer(), config_.min_distance_m);
  stats.candidate_voxels = candidates.size();
  place_detail::Clustering clustering = place_detail::clusterCandidates(
      candidates, config_.compression_distance_m, geo.voxels_per_side, s.labels, plan.old_set);
  keepPreviousPositions(s, plan, candidates, clustering.clusters, hysteresis_basis_points);
  const std::vector<Cluster>& clusters = clustering.clusters;
  stats.clusters = clusters.size();

  place_detail::RegionEdges edges =
      place_detail::regionEdges(s, plan, candidates, clustering, esdf.layer(), graph, config_);
  stats.filtered = edges.filtered;

  place_detail::applyRegion(s, plan, candidates, clusters, edges, graph, config_, stamp_ns, stats);
  stats.places = s.places.size();
  stats.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace dsgx::places
