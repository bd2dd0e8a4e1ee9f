#pragma once
// Room segmentation of a places graph by distance filtration (thesis Sec. 7.2, as Hydra
// detects rooms): for a sweep of dilation thresholds t, keep the places whose clearance
// `distance` >= t and count the connected components (through place-place edges) that have at
// least `min_room_places` places. Narrow passages (doors) disconnect first, so over a range of
// t the count is stable at the number of rooms; a plateau of the count picks t, its
// components seed the rooms, and the seeds grow into the remaining places along the edges
// (multi-source Dijkstra on edge length, ties to the lower seed).
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/rooms/passage_probe.h"
#include "dsgx/rooms/rooms_config.h"

namespace dsgx::rooms {

// A compact copy of the places layer: index i is the place ids[i] (ids sorted).
struct PlaceGraph {
  struct Neighbour {
    std::size_t index = 0;
    double length_m = 0.0;     // distance between the two place centres
    double clearance_m = 0.0;  // the edge's clearance: its weight (least clearance along it)
                               // when weighted, never above either end's distance
  };
  std::vector<dsg::NodeId> ids;
  std::vector<Eigen::Vector3d> positions;  // m
  std::vector<double> distances_m;         // clearance of each place
  std::vector<std::vector<Neighbour>> adjacency;  // sorted by neighbour index

  // The PlaceNodeAttributes nodes of layout::kPlaceLayer and the edges among them.
  static PlaceGraph fromSceneGraph(const dsg::SceneGraph& graph);
  std::size_t size() const { return ids.size(); }
  // The floor under the places [m]: the 5th percentile of z - distance (a place's clearance is
  // never more than its height above the floor, and places near the floor reach it; on the
  // tours the ESDF puts it 0.05-0.1 m below the true floor, a few outliers 0.3 m). 0 when empty.
  double floorHeight() const;
  std::optional<std::size_t> findIndex(dsg::NodeId id) const;
};

struct FiltrationStep {
  double threshold_m = 0.0;
  std::size_t num_components = 0;  // components with >= min_room_places places
};

struct Segmentation {
  std::vector<FiltrationStep> sweep;   // ascending thresholds
  std::optional<double> threshold_m;   // nullopt: no threshold gave any room
  // Child places of each room (sorted ids); rooms ordered by their smallest place id.
  std::vector<std::vector<dsg::NodeId>> rooms;
  std::vector<dsg::NodeId> unassigned;  // places no seed reaches (sorted)
  // Rule persistence: the saddle edges (place id pairs) where a room was cut (doorways), and,
  // with a probe, those judged open (no doorway) that the clearance alone would have cut at;
  // `confirmed_doorways`: those of `doorways` cut below min_room_persistence_m (seen doorways),
  // `unconfirmed_passages`: deaths that low whose doorway the probe did not confirm (no cut).
  std::vector<std::pair<dsg::NodeId, dsg::NodeId>> doorways;
  std::vector<std::pair<dsg::NodeId, dsg::NodeId>> open_passages;
  std::vector<std::pair<dsg::NodeId, dsg::NodeId>> confirmed_doorways;
  std::vector<std::pair<dsg::NodeId, dsg::NodeId>> unconfirmed_passages;
};

// The thresholds of the sweep: min, min + step, ..., <= max (+1e-9).
std::vector<double> dilationThresholds(const RoomsConfig& config);

// Component counts for every threshold, in one union-find pass over places sorted by
// decreasing clearance: O((N + E) log N) for the whole sweep.
std::vector<FiltrationStep> distanceFiltration(const PlaceGraph& places,
                                               const std::vector<double>& thresholds,
                                               std::size_t min_room_places);

// Index into `sweep` of the chosen threshold by config.plateau_rule, or nullopt when every
// count is 0. A plateau is a run of consecutive steps with the same non-zero count; the chosen
// threshold is the lowest of its run (the largest seeds).
std::optional<std::size_t> selectPlateau(const std::vector<FiltrationStep>& sweep,
                                         const RoomsConfig& config);

// Components (place indices, sorted) of the places with distance >= threshold having at least
// min_size places, ordered by their smallest index.
std::vector<std::vector<std::size_t>> componentsAbove(const PlaceGraph& places, double threshold_m,
                                                      std::size_t min_size);

// Grows the seeds into every reachable place: label[i] = seed index, or -1 when unreachable.
std::vector<int> growSeeds(const PlaceGraph& places,
                           const std::vector<std::vector<std::size_t>>& seeds);

// Two grown rooms that share a place edge: the clearance of the widest path between their
// seeds through their own places (the saddle) and each seed's highest clearance (peak).
struct SeedSaddle {
  std::size_t a = 0;
  std::size_t b = 0;
  double saddle_m = 0.0;
  double peak_a_m = 0.0;
  double peak_b_m = 0.0;
  // How far the weaker room rises above the passage joining them.
  double persistence() const { return std::min(peak_a_m, peak_b_m) - saddle_m; }
};
std::vector<SeedSaddle> seedSaddles(const PlaceGraph& places,
                                    const std::vector<std::vector<std::size_t>>& seeds,
                                    const std::vector<int>& label);

// Merges adjacent seeds whose persistence is below min_persistence_m (weakest pair first,
// peaks and saddles of merged seeds updated: the merged peak is the higher one, the saddle to
// a third seed the wider one). Relabels `label`; returns the merged seeds, ordered by their
// smallest place index.
std::vector<std::vector<std::size_t>> mergeWeakSeeds(
    const PlaceGraph& places, const std::vector<std::vector<std::size_t>>& seeds,
    std::vector<int>& label, double min_persistence_m);

// Seeds from the persistence of the clearance superlevel filtration (rule "persistence"):
// every place and edge enters by decreasing clearance (no floor); a component is born at its
// highest place (its peak) and dies when an edge joins it to a component with a higher peak,
// at that edge's clearance (the saddle: a doorway, or a gap between furniture). A component
// that dies with persistence (peak - saddle) >= min_room_persistence_m, at a saddle <=
// max_door_clearance_m (wider passages are furniture or open plan) and with >=
// min_seed_places places of its own is a room: its seed is its own places above the saddle,
// and the component it joins takes its own places above the saddle as its seed when they are
// >= min_seed_places (fewer are no room; they stay its own). Components that never die (the
// connected components of the graph) are rooms when they have >= min_isolated_room_places
// places, their seed all their own places. Edges enter at their own clearance
// (Neighbour::clearance_m), so a straight edge through a doorway is cut at the doorway.
// Unlike one threshold for the whole map, each room is cut at its own doorway, so a bathroom
// (low peak) and a hall (high peak) both seed. `seed_level_m` (when not null) receives the
// lowest saddle at which a seed was taken (or the lowest seed place of a never-dying one).
// With a `probe` (passage_probe.h), a death that would make a room is also required to be at a
// doorway: a saddle edge that isOpenPassage at jamb height (a gap between furniture, open plan)
// cuts no room, and the component joins the elder one as if its persistence were too low.
// A death below min_room_persistence_m but at least min_doorway_persistence_m below the peak
// (other conditions as above) is a room only at a doorway the probe has seen
// (isConfirmedDoorway: jambs and lintel observed); never without a probe.
// `passages` (when not null) receives the saddle edges (place indices) by what was decided.
struct PassageDecisions {
  using Edge = std::pair<std::size_t, std::size_t>;
  std::vector<Edge> doorways;     // a seed was taken there
  std::vector<Edge> open;         // open at jamb height: no room cut
  std::vector<Edge> confirmed;    // of `doorways`, cut below min_room_persistence_m
  std::vector<Edge> unconfirmed;  // that low, doorway not confirmed: no room cut
};
std::vector<std::vector<std::size_t>> persistentSeeds(const PlaceGraph& places,
                                                      const RoomsConfig& config,
                                                      double* seed_level_m = nullptr,
                                                      const PassageProbe* probe = nullptr,
                                                      PassageDecisions* passages = nullptr);

// The whole segmentation (`probe`: see persistentSeeds; the sweep rules ignore it).
Segmentation segmentPlaces(const PlaceGraph& places, const RoomsConfig& config,
                           const PassageProbe* probe = nullptr);

}  // namespace dsgx::rooms
