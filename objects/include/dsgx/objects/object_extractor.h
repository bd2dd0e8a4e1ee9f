#pragma once
// The objects layer of the DSG (thesis Ch. 7; Hydra's object layer): objects are Euclidean
// clusters of the labelled surface voxels of each object class (surface_voxels.h says which
// voxels and why voxels), written as ObjectNodeAttributes nodes per dsgx_layout.h and attached
// to their nearest place.
//
// Incremental (bounded work per frame): an update reclusters only
//   D = the semantic blocks whose semantics or TSDF generation changed since the extractor last
//       looked and whose box lies within active_radius_m of the sensor,
//   E = D dilated by ceil(cluster_tolerance_m / block size) blocks (voxels near a change), and
//   the blocks of the objects with a voxel in E (so an object is reclustered whole);
// voxels there owned by other objects stay with them. Each new cluster is matched to the
// objects it came from: most shared voxels first, then (no shared voxel) the nearest centroid
// of the same class within match_centroid_tolerance_m; a match keeps the node id (re-
// observation), a cluster that no object matches and whose box is contained in an object's
// box joins it, any other becomes a new node, and a reclustered object that no cluster matches
// lost its support and is removed. Before matching, a cluster of a class with an instance
// width (instance_width_per_class_m) that is a row of several instances is cut into pieces
// (row_split.h); pieces of one cluster never merge with each other. Objects whose boxes contain each other
// (merge_containment_ratio), and fragments beside a much larger object of their class
// (fragment_gap_m, fragment_max_ratio), then merge into the smaller id. Objects never seen
// changing again keep their nodes. Iteration is in sorted order throughout: the same frames give the same
// graph.
//
// Node ids are 'O' symbols counting up from the first index free in the graph. The extractor
// owns the 'O' nodes it made: it rewrites their attributes on each change (keeping metadata
// keys of other modules) and re-adds one removed from the graph by someone else.
//
// Attachment: every object touched by an update, every unattached one and every one whose
// centroid lies within active_radius_m of the sensor gets its nearest place as parent
// (place_attachment.h); with no place in the graph objects stay unattached.
//
// Boxes: a CGAL search (costly) when an object is new or its voxel count changed by more than
// obb_refit_fraction since the last search, else a refit along the previous axes; at most
// max_obb_searches_per_update searches an update, the others get the upright box and their
// search is owed to later updates (updateAll pays every owed search).
//
// Timers (when `timings` is set): "objects/update" per call, with "objects/cluster",
// "objects/boxes" (CGAL searches and refits) and "objects/attach" inside it.
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/objects/object_attributes.h"
#include "dsgx/objects/objects_config.h"
#include "dsgx/places/voxel_map.h"

namespace dsgx::objects {

// What one update did.
struct ObjectUpdateStats {
  std::size_t dirty_blocks = 0;    // |D|
  std::size_t region_blocks = 0;   // blocks whose voxels were reclustered
  std::size_t surface_voxels = 0;  // candidate voxels clustered
  std::size_t clusters = 0;        // clusters large enough (and small enough) to be objects
  std::size_t split = 0;           // pieces cut off rows of one class (row_split.h)
  std::size_t added = 0;
  std::size_t updated = 0;  // existing nodes rewritten
  std::size_t removed = 0;  // support vanished
  std::size_t merged = 0;   // nodes merged into another
  std::size_t obb_searches = 0;  // CGAL box searches (the costly part)
  std::size_t attached = 0;      // objects given (or confirmed) a parent place
};

// The extractor's record of one object node.
struct TrackedObject {
  dsg::NodeId id = 0;
  ObjectSummary summary;
  std::vector<places::GlobalIndex> voxels;  // member voxels, sorted
  std::size_t voxels_at_obb_search = 0;     // voxel count when the OBB axes were searched
  bool obb_exact = false;                   // the OBB is a search on exactly `voxels`
};

class ObjectExtractor {
 public:
  // Throws InputError naming the key ("objects.cluster_tolerance_m", ...) on a bad config.
  explicit ObjectExtractor(const ObjectsConfig& config = {});

  // Incremental update after the map integrated frames seen from `sensor_m` (see above).
  // Throws InputError when `map` has another grid than the one of the first update.
  ObjectUpdateStats update(const places::VoxelMap& map, dsg::SceneGraph& graph,
                           const Eigen::Vector3d& sensor_m, core::Timings* timings = nullptr);
  // The batch pass (the session's finish): clusters every voxel of the map from scratch, as an
  // extractor without history would (same merges, splits and boxes: the incremental order of
  // views leaves no trace), then matches the batch's objects onto the tracked ones (same class;
  // most shared voxels first, ties by smaller id; then, with no shared voxel, the nearest
  // centroid within match_centroid_tolerance_m), so a node that survives keeps its id; new
  // ones get fresh ids in the batch's order, tracked objects left unmatched are removed. Every
  // box not searched on exactly its voxels is searched; every object is re-attached.
  ObjectUpdateStats updateAll(const places::VoxelMap& map, dsg::SceneGraph& graph,
                              core::Timings* timings = nullptr);
  // Re-attaches every object to its nearest place; returns how many have a parent.
  std::size_t attachAll(dsg::SceneGraph& graph) const;

  const ObjectsConfig& config() const { return config_; }
  // Objects by node id (sorted).
  const std::map<dsg::NodeId, TrackedObject>& objects() const { return objects_; }
  // nullptr when `id` is not an object of this extractor.
  const TrackedObject* findObject(dsg::NodeId id) const;

 private:
  struct Pending;
  ObjectUpdateStats recluster(const places::VoxelMap& map, dsg::SceneGraph& graph,
                              const std::vector<places::BlockIndex>& dirty, core::Timings* timings);
  // Clusters, matches and merges of a recluster of `dirty`, not yet written.
  Pending plan(const places::VoxelMap& map, dsg::SceneGraph& graph,
               const std::vector<places::BlockIndex>& dirty, ObjectUpdateStats& stats,
               core::Timings* timings);
  // Drops the pending objects below min_points (kept by min_points_per_class) that lie inside
  // another class's box (small_inside_other_ratio): mislabelled voxels of that object.
  void dropSmallInsideOthers(const places::GridGeometry& g, Pending& pending) const;
  // A batch plan (another extractor's ids) renumbered onto the tracked objects (updateAll).
  Pending matchOntoTracked(Pending batch, const places::VoxelMap& map, const dsg::SceneGraph& graph);
  void checkGrid(const places::VoxelMap& map);
  std::vector<places::BlockIndex> dirtyBlocks(const places::VoxelMap& map,
                                              const Eigen::Vector3d* sensor_m) const;
  void markSeen(const places::VoxelMap& map, const std::vector<places::BlockIndex>& blocks);
  double maxExtentM(std::uint16_t class_id) const;
  double instanceWidthM(std::uint16_t class_id) const;  // 0: no width prior
  std::size_t minPoints(std::uint16_t class_id) const;
  double fragmentGapM(std::uint16_t class_id) const;
  // The box's completion against a wall (wall_completion.h; zero when none or when the class
  // is not in wall_completion_classes).
  Eigen::Vector3d wallExtensionOf(const places::VoxelMap& map, std::uint16_t class_id,
                                  const mesh::OrientedBox& box) const;
  // The box's completion down to the floor (floor_completion.h; zero when none or when the
  // class is not in floor_completion_classes, if that is set).
  double floorExtensionOf(const places::VoxelMap& map, std::uint16_t class_id,
                          const mesh::OrientedBox& box) const;
  // Whether two objects (boxes, voxel counts, classes) merge: their boxes contain each other
  // (merge_containment_ratio), or one is a fragment of the other (fragment_gap_m,
  // fragment_max_ratio; same class only), or a small piece touching it (fragment_touch_*).
  bool shouldMerge(const Eigen::AlignedBox3d& a, std::size_t a_voxels, std::uint16_t a_class,
                   const Eigen::AlignedBox3d& b, std::size_t b_voxels, std::uint16_t b_class) const;
  // Writes a plan; `batch`: every box not searched on exactly its voxels is searched (no refit,
  // no limit).
  void commit(const places::VoxelMap& map, dsg::SceneGraph& graph, Pending& pending,
              ObjectUpdateStats& stats, core::Timings* timings, bool batch);
  void searchOwedBoxes(dsg::SceneGraph& graph, ObjectUpdateStats& stats, core::Timings* timings);
  void forget(dsg::NodeId id);
  void remember(TrackedObject object);
  void writeNode(dsg::SceneGraph& graph, const TrackedObject& object) const;
  dsg::NodeId newId(const dsg::SceneGraph& graph);

  ObjectsConfig config_;
  std::map<dsg::NodeId, TrackedObject> objects_;
  std::unordered_map<places::GlobalIndex, dsg::NodeId, places::GlobalIndexHash> owner_;
  std::map<places::BlockIndex, std::set<dsg::NodeId>> block_objects_;
  // (semantics generation, TSDF generation) of each block when last reclustered.
  std::unordered_map<places::BlockIndex, std::pair<std::uint64_t, std::uint64_t>,
                     places::BlockIndexHash>
      seen_;
  std::uint64_t next_index_ = 0;
  bool has_grid_ = false;
  places::GridGeometry grid_;
};

}  // namespace dsgx::objects
