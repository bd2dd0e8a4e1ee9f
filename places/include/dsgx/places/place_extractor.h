#pragma once
// The places layer of the scene graph (layer 3, prefix 'p', PlaceNodeAttributes), sparsified
// from the GVD and maintained incrementally as the map grows.
//
// Extraction (per update, inside the active region only):
//  1. candidates: GVD voxels with ESDF distance >= min_distance_m (the robot cannot be where
//     the clearance is smaller);
//  2. clustering: candidates sorted by (basis points desc, distance desc, index asc); the first
//     unassigned one seeds a cluster that grows along the GVD (26-connected candidates) to
//     every unassigned candidate within compression_distance_m of the seed. One place per
//     cluster, at its seed — the voxel with the most basis points — with that voxel's distance
//     (the radius of its free-space sphere) and basis-point count; except that a re-extracted
//     place stays at its previous voxel while that voxel is in the cluster and has at most
//     position_hysteresis_basis_points fewer basis points than the seed (hysteresis: the best
//     voxel flips with every ESDF wave's noise, which moved places by one voxel and back;
//     not in extractAll);
//  3. edges: two places whose clusters touch along the GVD, when the straight segment between
//     them is observed free space (no site, inside or unknown voxel on it); and two places at
//     most max_edge_length_m apart whose segment keeps at least edge_clearance_m from every
//     obstacle — each place adds at most max_line_edges_per_place of those, the shortest that
//     are not GVD edges. Weight = minimum ESDF distance sampled along the segment [m]
//     (weighted = true);
//  4. support: a cluster none of whose voxels has an observed surface — or floor the robot
//     stood on (addFootprint) — straight below it within max_support_drop_m (unknown voxels on
//     the way skipped) is dropped with its edges. The GVD also grows in free space seen through
//     a window, between the outside faces it sees; no ground was ever observed under that
//     space, so it gives no place. The robot's footprint matters while exploring: the camera,
//     at 1 m and pitched down, sees the floor only from 1-3 m ahead, never under the robot;
//  5. components (through place edges) with fewer than min_component_size places are dropped.
//
// Incremental update. A cell (one ESDF block) changed when GVD voxels entered or left the GVD
// in it, or — for cells within active_radius_m of the sensor — when the signature of its GVD
// voxels (indices, distances, basis counts) differs from the last update's. The region is the
// changed cells plus the owner cells (the cell of the position) of every place holding a voxel
// in a changed cell. Only the places owned by the region are re-extracted, from the region's
// GVD voxels plus their own old voxels; voxels of other places stay theirs, and those places
// and the edges between them are not touched. New clusters inherit the id of the nearest old
// region place within compression_distance_m (pairs matched nearest first), so a place that
// moves keeps its id; old places left without a cluster are removed, their object / agent
// children re-parented (ParentPolicy::kReplace) to the cluster that now holds their old
// position voxel (a merge) or else to the nearest remaining place; their room parent edge just
// goes away. The work per update is bounded by the active window (signatures) and the region,
// not by the map. Places owned by cells within active_radius_m of the sensor, and places
// re-extracted in the update, are is_active; the others are not.
//
// Call update() after every ESDF update: the GVD's added() / removed() lists feed the
// extractor's own index of GVD voxels by cell (if updates were skipped and the index no longer
// matches the GVD's size, it is rebuilt from the whole GVD and everything is re-extracted).
//
// Distance changes of GVD voxels that stay on the GVD farther than active_radius_m from the
// sensor (ESDF waves can travel max_distance_m past the integrated frustum) are not seen until
// that cell is near the sensor again; keep active_radius_m >= the integration range.
//
// Determinism: the same sequence of ESDF states and sensor positions gives the same graph
// (sorted iteration everywhere; hash maps are only looked up).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/node_symbol.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/places/esdf_integrator.h"

namespace dsgx::places {

struct PlacesConfig {
  double compression_distance_m = 0.5;  // cluster radius around each place's seed voxel [m]
  double min_distance_m = 0.3;          // GVD voxels with less clearance are not places [m]
  int min_component_size = 3;           // smaller connected sets of places are dropped
  double max_edge_length_m = 1.2;       // longest straight-line (non-GVD) edge [m]
  double edge_clearance_m = 0.25;       // clearance a straight-line edge keeps everywhere [m]
  int max_line_edges_per_place = 3;     // straight-line edges a re-extracted place adds, shortest first
  double active_radius_m = 5.0;         // cells this close to the sensor are checked for changes [m]
  // A cluster needs an observed surface (or the robot's footprint) straight below one of its
  // voxels within this drop (0 = no test) [m]. 4.0 removes the places seen through windows
  // (apartment_2bed tour outside 0.092 -> 0.011). Exploration needs the footprint: without it
  // the unseen floor around the robot dropped its own places (apartment_2bed stopped at 11 s).
  double max_support_drop_m = 4.0;
  // A re-extracted place keeps its previous voxel while that voxel is still in its cluster and
  // has at most this many basis points fewer than the cluster's best voxel; 0 keeps it on ties
  // of the basis count (a clearance change alone), -1 = off (always the best voxel). The best
  // voxel flips with the ESDF's noise from frame to frame; every one-voxel move is a new place
  // to the planner's caches and jitter to the DSG's users. Replaying 300 s of an office
  // exploration (bench/planner/place_churn): kept ids moving by one voxel 6847 -> 1653 (-76 %),
  // by more 6243 -> 3106, A -> B -> A 1463 -> 62; margin 2 gains 7 % more, off-centre.
  int position_hysteresis_basis_points = 1;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("compression_distance_m", compression_distance_m,
            "radius of the GVD cluster behind each place [m]", Range{0.05, 10.0});
    v.field("min_distance_m", min_distance_m, "least clearance of a place [m]", Range{0.0, 10.0});
    v.field("min_component_size", min_component_size,
            "connected sets of fewer places are dropped", Range{1, 1000});
    v.field("max_edge_length_m", max_edge_length_m, "longest straight-line place edge [m]",
            Range{0.0, 20.0});
    v.field("edge_clearance_m", edge_clearance_m,
            "clearance a straight-line edge keeps from obstacles [m]", Range{0.0, 10.0});
    v.field("max_line_edges_per_place", max_line_edges_per_place,
            "straight-line edges a re-extracted place adds (the shortest)", Range{0, 100});
    v.field("active_radius_m", active_radius_m, "radius around the sensor checked for GVD changes [m]",
            Range{0.0, 1000.0});
    v.field("max_support_drop_m", max_support_drop_m,
            "a place needs an observed surface this far below one of its GVD voxels (0 = off) [m]",
            Range{0.0, 100.0});
    v.field("position_hysteresis_basis_points", position_hysteresis_basis_points,
            "a place keeps its voxel while it has at most this many basis points fewer than its "
            "cluster's best (-1 = off)",
            Range{-1, 1000});
  }
};

// What one update() did.
struct PlaceUpdateStats {
  std::size_t region_cells = 0;       // cells re-extracted
  std::size_t candidate_voxels = 0;   // GVD voxels clustered
  std::size_t clusters = 0;           // clusters formed (before the component filter)
  std::size_t filtered = 0;           // clusters dropped: footprint unsupported or small component
  std::size_t added = 0;              // new place nodes
  std::size_t kept = 0;               // old places matched to a cluster (same id)
  std::size_t moved = 0;              // of those, places whose position changed
  std::size_t removed = 0;            // places removed (merged or gone)
  std::size_t merged = 0;             // of those, absorbed by a cluster holding their voxel
  std::size_t reparented = 0;         // object / agent children moved to another place
  std::size_t gvd_edges = 0;          // place edges along the GVD written
  std::size_t line_edges = 0;         // straight-line place edges written
  std::size_t places = 0;             // places in the graph after the update
  bool resynced = false;              // the GVD index was rebuilt from the whole GVD
  double elapsed_s = 0.0;
};

class PlaceExtractor {
 public:
  // Throws InputError naming "places.<field>" on a bad config. `timings` may be nullptr;
  // timer "places/place_update".
  explicit PlaceExtractor(PlacesConfig config = {}, core::Timings* timings = nullptr);
  ~PlaceExtractor();
  PlaceExtractor(PlaceExtractor&&) noexcept;
  PlaceExtractor& operator=(PlaceExtractor&&) noexcept;
  PlaceExtractor(const PlaceExtractor&) = delete;
  PlaceExtractor& operator=(const PlaceExtractor&) = delete;

  // Reads the GVD / ESDF of `esdf` and updates the places layer of `graph` around sensor_m
  // (world frame [m]); `stamp_ns` becomes the touched places' last_update_time_ns. The graph
  // must hold no 'p' nodes other than this extractor's (it owns the places layer); others'
  // nodes and edges are kept. Throws InputError when the ESDF's voxel size changes between
  // calls.
  PlaceUpdateStats update(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                          const Eigen::Vector3d& sensor_m, std::uint64_t stamp_ns = 0);

  // Every place re-extracted from the whole GVD (the active region = everything), each at its
  // cluster's seed: no position hysteresis (it steadies what the planner sees while mapping; the
  // final graph's places stand where a batch extraction puts them).
  PlaceUpdateStats extractAll(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                              std::uint64_t stamp_ns = 0);

  // The robot stood on the floor at floor_m (world [m], on the floor surface) with a body of
  // radius_m: the floor voxels under that disk count as observed support from now on (a ground
  // robot proves the floor under it, which its camera never sees). Cells above newly covered
  // floor are re-extracted at the next update. Throws InputError on non-finite input or a
  // negative radius.
  void addFootprint(const Eigen::Vector3d& floor_m, double radius_m);
  std::size_t footprintVoxels() const;  // floor voxels covered so far (0 before the first update)

  const PlacesConfig& config() const { return config_; }
  std::size_t numPlaces() const;
  // The GVD voxels a place stands for (its cluster), sorted; empty for an unknown id.
  std::vector<GlobalIndex> placeVoxels(dsg::NodeId place) const;

 private:
  struct State;
  PlaceUpdateStats run(const EsdfIntegrator& esdf, dsg::SceneGraph& graph,
                       const Eigen::Vector3d* sensor_m, std::uint64_t stamp_ns,
                       int hysteresis_basis_points);

  PlacesConfig config_;
  core::Timings* timings_;
  std::unique_ptr<State> state_;
};

}  // namespace dsgx::places
