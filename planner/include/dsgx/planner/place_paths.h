#pragma once
// Shortest paths over the places layer of the DSG (layer 3, 'p'): the topological map of the
// observed free space on which the planner prices its candidate viewpoints (Sec. 7.4.3).
//
// The graph: every place node; an edge per place-place sibling edge whose clearance (its
// weight, dsgx_layout.h; the smaller endpoint `distance` when unweighted) is >= the robot
// radius, with length = the horizontal distance between the places [m] (the robot drives on
// the floor). Points of the floor attach to the place whose sphere contains them
// (horizontally; nearest centre first), or else to the nearest place within
// max_attach_distance_m.
//
// Caching. Dijkstra trees are cached per source place. update() diffs the layer against the
// last one seen and drops only the trees that a change can affect: an edge that appeared or got
// shorter invalidates the trees it would shorten (dist[a] + len < dist[b]); an edge that
// vanished, got longer or lost its clearance invalidates the trees that use it (parent link);
// a removed source drops its tree. Moved places change their edges' lengths and are covered by
// those rules. Cached distances therefore always equal a fresh Dijkstra's.
//
// Point queries (attach, inFreeSpace, freeSpaceGap) use a uniform grid of kGridCellM cells
// over the places' horizontal positions, rebuilt by update(): only the places that can answer
// (within the largest radius, plus the attach distance or the gap found so far) are read. Ties
// go to the lower slot as in a scan of every place in slot order, so the answers are the
// scan's (PlaceGraphPaths::scan* are that scan, kept as the reference for tests).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/planner/planner.h"
#include "dsgx/planner/tsp.h"

namespace dsgx::planner {

struct PlaceGraphConfig {
  double robot_radius_m = 0.20;          // edges with less clearance are not traversable [m]
  double max_attach_distance_m = 1.0;    // farthest a point may attach outside every sphere [m]

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("robot_radius_m", robot_radius_m, "minimum edge clearance [m]", Range{0.0, 5.0});
    v.field("max_attach_distance_m", max_attach_distance_m,
            "farthest a point may attach to a place outside every sphere [m]", Range{0.0, 100.0});
  }
};

// A path over places: the nodes from source to target (inclusive) and its length [m].
struct PlacePath {
  std::vector<dsg::NodeId> nodes;
  double length_m = 0.0;
};

// One place as the path graph sees it.
struct PathPlace {
  dsg::NodeId id = 0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // horizontal position [m]
  double z_m = 0.0;                              // height of the centre [m]
  double radius_m = 0.0;                         // clearance radius (`distance`) [m]
};

struct PlaceGraphStats {
  std::size_t places = 0;
  std::size_t edges = 0;             // traversable edges
  std::size_t trees_computed = 0;    // Dijkstra runs since construction
  std::size_t trees_reused = 0;      // cached trees served since construction
  std::size_t trees_invalidated = 0; // trees dropped by update() since construction
};

class PlaceGraphPaths {
 public:
  // Throws InputError (key "place_graph.<field>") on a bad config. Timer "planner/place_paths".
  explicit PlaceGraphPaths(PlaceGraphConfig config, core::Timings* timings = nullptr);

  // Syncs with the graph's places layer and invalidates the affected cached trees; returns
  // how many trees were dropped.
  std::size_t update(const dsg::SceneGraph& graph);

  // The place a floor point attaches to (see the header comment), or nullopt.
  std::optional<dsg::NodeId> attach(const Eigen::Vector2d& xy) const;
  // The same with another farthest distance outside every sphere [m].
  std::optional<dsg::NodeId> attachWithin(const Eigen::Vector2d& xy, double max_gap_m) const;
  // True when the point lies inside some place's sphere, horizontally (observed free space).
  bool inFreeSpace(const Eigen::Vector2d& xy, dsg::NodeId exclude = 0) const;
  // Smallest horizontal |xy - centre| - radius over the places [m] (<= 0 inside a sphere);
  // +inf without places.
  double freeSpaceGap(const Eigen::Vector2d& xy) const;
  const PathPlace* findPlace(dsg::NodeId id) const;
  // The same three queries by a scan of every place (the reference of the grid queries).
  std::optional<dsg::NodeId> scanAttach(const Eigen::Vector2d& xy) const;
  bool scanInFreeSpace(const Eigen::Vector2d& xy, dsg::NodeId exclude = 0) const;
  double scanFreeSpaceGap(const Eigen::Vector2d& xy) const;

  // Shortest distance [m] between two places from the cached tree of `from`, or nullopt when
  // either is unknown or they are not connected.
  std::optional<double> distance(dsg::NodeId from, dsg::NodeId to);
  // The path from the cached tree of `from`.
  std::optional<PlacePath> path(dsg::NodeId from, dsg::NodeId to);
  // A* with the straight-line heuristic, no cache (one-off queries and reference); the edges
  // in `blocked` (either order) are not used.
  using EdgeSet = std::set<std::pair<dsg::NodeId, dsg::NodeId>>;
  std::optional<PlacePath> aStar(dsg::NodeId from, dsg::NodeId to,
                                 const EdgeSet& blocked = {}) const;

  // Length of the floor path a -> attach(a) -> ... -> attach(b) -> b [m] and its first and last
  // headings [rad] (for legCost); nullopt when either end does not attach or no path joins them.
  struct Leg {
    double length_m = 0.0;
    double depart_yaw_rad = 0.0;
    double arrive_yaw_rad = 0.0;
  };
  std::optional<Leg> leg(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  // The same with the ends already attached (to places `pa` and `pb`).
  std::optional<Leg> leg(const Eigen::Vector2d& a, dsg::NodeId pa, const Eigen::Vector2d& b,
                         dsg::NodeId pb);

  const PlaceGraphStats& stats() const { return stats_; }
  const PlaceGraphConfig& config() const { return config_; }

  static constexpr double kGridCellM = 1.0;  // cell of the point-query grid [m]

 private:
  struct Tree {
    std::vector<double> dist;   // by slot; missing slots are unreachable
    std::vector<int> parent;    // by slot; -1 at the source and for unreachable slots
  };
  struct Slot {
    PathPlace place;
    bool alive = false;
  };
  const Tree& tree(int source);
  std::optional<int> slotOf(dsg::NodeId id) const;
  double treeDist(const Tree& t, int slot) const;
  PlacePath walk(const Tree& t, int target) const;
  void rebuildGrid();
  // Calls f(slot) for every alive slot in the grid cells that meet the square of half-side
  // `reach_m` about xy (a superset of the places within reach_m).
  template <class F>
  void forEachNear(const Eigen::Vector2d& xy, double reach_m, F&& f) const;

  PlaceGraphConfig config_;
  core::Timings* timings_;
  std::vector<Slot> slots_;
  std::unordered_map<dsg::NodeId, int> slot_of_;
  // The smallest and the largest id of a live slot (max > min: none), for the edge walk.
  dsg::NodeId live_lo_ = 1, live_hi_ = 0;
  std::vector<std::vector<std::pair<int, double>>> adjacency_;  // traversable edges by slot
  // Traversable edges (lo < hi), sorted by slot pair.
  std::vector<std::pair<std::pair<int, int>, double>> edge_length_;
  std::unordered_map<int, Tree> trees_;
  // Point-query grid: alive slots per cell (increasing), the cells' index bounds and the
  // largest place radius [m].
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
  Eigen::Vector2i grid_lo_ = Eigen::Vector2i::Zero(), grid_hi_ = Eigen::Vector2i::Constant(-1);
  double max_radius_m_ = 0.0;
  PlaceGraphStats stats_;
};

// The TSP input for visiting `viewpoints` from `robot`: leg costs from place paths (legCost with
// `turn_weight_m_per_rad`; +inf where no path exists) and the viewpoints' utilities.
TspProblem tourProblem(PlaceGraphPaths& paths, const Pose2& robot,
                       const std::vector<Viewpoint>& viewpoints, double turn_weight_m_per_rad);

}  // namespace dsgx::planner
