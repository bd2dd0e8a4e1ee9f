#pragma once
// Configuration of the objects layer (ObjectExtractor), with units in the field names.
// Validated by the ObjectExtractor constructor under the key prefix "objects".
#include <map>
#include <string>
#include <vector>

#include "dsgx/core/config.h"

namespace dsgx::objects {

struct ObjectsConfig {
  // --- Which voxels are object surface -------------------------------------------------
  // A voxel is object surface when its TSDF weight is > 0 and |distance| < band * voxel size,
  // its class distribution has fused at least `min_observations` labels, its MAP class is not
  // structure (wall, floor, ceiling, door, window, stairs) nor in `ignored_classes`, and the
  // MAP class has posterior probability >= min_class_probability.
  double surface_band_voxels = 1.0;
  int min_observations = 2;
  double min_class_probability = 0.5;
  std::vector<std::string> ignored_classes;  // class names, beyond the structure classes

  // --- Euclidean clustering (per class, over voxel centres) ----------------------------
  // Two surface voxels of one class are in one cluster when a chain of voxels of that class
  // with consecutive centres at most cluster_tolerance_m apart joins them. 0.18 m links the
  // 26-neighbourhood of 0.10 m voxels (diagonal 0.173 m) but not voxels two apart.
  double cluster_tolerance_m = 0.18;
  int min_points = 8;          // clusters with fewer voxels are no objects
  // min_points per class name, for classes whose instances are smaller than a voxel count of
  // 8 can show: a wall uplight (0.24 x 0.12 x 0.26 m) or a desk lamp leaves 4-7 surface
  // voxels of 0.10 m seen from one side.
  // 4 since session 8 (5 before): house_4bed +2 matched lamps, no other bundled scene changed.
  std::map<std::string, double> min_points_per_class = {{"lamp", 4}};  // voxels
  // A cluster kept only by min_points_per_class (fewer than min_points voxels) with at least
  // this share of its voxel centres inside the box of an object of another class is no
  // object: a few voxels of that object that took another label (the studio's lower edge of
  // a kitchen upper cabinet labelled lamp). Above 1 (the default): never. At 0.5 it also
  // dropped house_4bed's two work lamps (one on a nightstand inside the bed's box, whose
  // headboard makes it 1.8 m high; one sharing a table's top layer): the box is no cue that
  // tells them apart (objects/README.md, session 9).
  double small_inside_other_ratio = 1.5;
  double max_extent_m = 6.0;   // clusters whose largest AABB edge exceeds this are no objects
  std::map<std::string, double> max_extent_per_class_m;  // overrides of max_extent_m per class

  // --- Rows of one class (row_split.h) ----------------------------------------------------
  // Typical width of one instance of the classes that stand in rows of touching instances,
  // from common furniture dimensions (not from any scene): kitchen cabinet modules are 0.6 m
  // wide (0.3-0.9 m), dining chairs 0.40-0.50 m, bar stools 0.35-0.45 m. A cluster of such a
  // class at least split_min_instances widths long is cut into round(length / width) pieces
  // at the thinnest slices of its occupancy profile. 3 keeps clusters of up to three widths
  // whole: a chest is as long as two cabinet modules (with a TV unit beside it, three), an
  // armchair as two chairs; 2.5 gave more false positives on the bundled apartments.
  std::map<std::string, double> instance_width_per_class_m = {
      {"cabinet", 0.6}, {"chair", 0.5}, {"stool", 0.4}};
  double split_min_instances = 3.0;
  // Pieces of one row merge again when one's box holds at least this share of the other's
  // (containment as merge_containment_ratio): a slice's part inside its neighbour's box (a
  // cut that separated nothing). Above 1: never.
  double split_remerge_containment_ratio = 0.95;

  // --- Incremental update ---------------------------------------------------------------
  // Only changed map blocks within this distance of the sensor (block box to sensor) are
  // reclustered in an update, with the blocks around them and the objects they touch.
  double active_radius_m = 6.0;
  // A cluster that shares no voxel with an object of its class still re-observes it when the
  // centroids are at most this far apart.
  double match_centroid_tolerance_m = 0.3;
  // The CGAL box search runs again when the voxel count changed by more than this fraction
  // since the last search; otherwise the extents are refitted along the previous axes.
  double obb_refit_fraction = 0.3;
  // At most this many CGAL searches per update (about 10-30 ms each): beyond it an object gets
  // the upright box's axes (fast) and its search is owed, made by a later update with budget
  // left (smallest ids first). Bounds the time of an update.
  int max_obb_searches_per_update = 2;

  // --- Merging --------------------------------------------------------------------------
  // Two objects merge when the intersection of their axis-aligned boxes holds at least this
  // fraction of the smaller box's volume ("boxes contain each other").
  double merge_containment_ratio = 0.8;
  bool merge_across_classes = false;  // when false only objects of one class merge
  // A fragment joins an object of its class: an occluder (a stool before a table, a chair
  // before a sofa) cuts one object into pieces above and below each other, e.g. a table top
  // and its legs. Two objects of one class merge when their axis-aligned boxes are at most
  // fragment_gap_m apart, the smaller has at most fragment_max_ratio of the larger's voxels,
  // and at least fragment_min_footprint_overlap of the smaller's footprint (its box seen from
  // above) lies in the larger's: objects side by side, as chairs at a table, stay apart.
  // fragment_gap_m = 0 disables.
  double fragment_gap_m = 0.3;
  // fragment_gap_m per class name, for classes with parts thinner than a voxel between their
  // pieces: a floor lamp's pole (its base and shade, 1.2 m apart, are all the map sees), a
  // shower's riser and glass between its tray (0-0.3 m) and its head (1.8-2.1 m).
  std::map<std::string, double> fragment_gap_per_class_m = {{"lamp", 1.5}, {"shower", 2.0}};
  double fragment_max_ratio = 1.0;
  double fragment_min_footprint_overlap = 0.3;
  // A small piece near an object of its class (boxes at most fragment_touch_gap_m apart: up
  // to three empty voxels between them) joins it whatever the footprints: the legs or edge
  // of a table seen past chairs beside the top, the side of a wardrobe, the arm of an
  // armchair, a TV's edge. 0.3 m rather than one voxel (0.1): on the five bundled tours it
  // removed 1-2 false positives each (apartments, office, house) and lowered the errors.
  // The piece may have at most fragment_touch_max_ratio of the object's voxels, or
  // fragment_touch_max_ratio_rows for the classes that stand in rows of touching instances
  // (instance_width_per_class_m: a chair seen partly behind its neighbour is a chair).
  double fragment_touch_gap_m = 0.3;
  double fragment_touch_max_ratio = 0.6;
  double fragment_touch_max_ratio_rows = 0.25;

  // --- Attributes -----------------------------------------------------------------------
  // Box completion against a wall (wall_completion.h): an object seen from one side whose box
  // face has unobserved space behind it up to a wall (wall surface voxels within
  // wall_completion_lateral_m beside or behind the face) gets its box extended to that wall,
  // by at most wall_completion_max_m (0.6 m is a wardrobe's depth); 0 disables, the default:
  // on the bundled scenes' tours it raised the mean centroid error (objects/README.md). Only the classes of furniture that stands
  // against walls are completed (a chair or a pipe in front of a wall is not its depth).
  double wall_completion_max_m = 0.0;
  std::vector<std::string> wall_completion_classes = {"bed",   "bookshelf", "cabinet", "desk",
                                                       "dresser", "shelf", "sofa", "wardrobe"};
  double wall_completion_lateral_m = 0.4;
  int wall_completion_min_voxels = 4;
  // Box completion down to the floor (floor_completion.h): an object whose lower part was
  // never seen (a chair behind a table, a cabinet behind a counter), with no observed free
  // space and no other surface under its footprint down to the observed floor, gets its
  // bottom face moved to the floor, by at most floor_completion_max_m; 0 disables.
  // floor_completion_classes empty: every class.
  // The classes: furniture that stands on the floor, lamps and boxes (a floor lamp's pole is
  // thinner than a voxel; a lamp or box on furniture is stopped by the support ring). Not
  // plants, TVs, monitors (on furniture whose top they may hide entirely: apartment_3bed's
  // flowers on a sill moved 0.33 m down) nor pipes (their top is as often unseen as their
  // bottom). Measured on the five bundled tours (objects/README.md): the mean centroid error
  // fell on every one.
  double floor_completion_max_m = 1.0;
  std::vector<std::string> floor_completion_classes = {
      "bathtub",  "bed",          "bench", "bookshelf", "box",   "cabinet", "chair",
      "counter",  "desk",         "dishwasher", "dresser", "fireplace", "lamp", "nightstand",
      "oven",     "piano",        "radiator", "refrigerator", "sink", "sofa", "stool",
      "stove",    "table",        "toilet", "trash_can", "wardrobe", "washing_machine"};
  double floor_completion_margin_m = 1.0;
  double floor_completion_max_open_fraction = 0.1;
  double floor_completion_max_support_fraction = 0.5;  // FloorCompletion::max_support_fraction
  // Classes standing on legs thinner than a voxel: free space seen under them does not stop
  // the completion (only a surface they stand on does).
  std::vector<std::string> floor_completion_on_legs_classes = {"chair", "stool", "table"};
  // Classes whose mean probability is below this are folded into "other" in the
  // class_probabilities metadata.
  double min_listed_probability = 0.01;

  // --- Attachment to places -------------------------------------------------------------
  bool attach_to_places = true;
  double attach_max_distance_m = 5.0;  // farther places are not parents

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("surface_band_voxels", surface_band_voxels,
            "voxels with |tsdf| below this many voxel sizes are surface", Range{0.1, 10.0});
    v.field("min_observations", min_observations, "labels fused into a voxel before it counts",
            Range{1, 65535});
    v.field("min_class_probability", min_class_probability,
            "posterior of a voxel's MAP class before it counts", Range{0.0, 1.0});
    v.field("ignored_classes", ignored_classes, "classes that are never objects (besides structure)");
    v.field("cluster_tolerance_m", cluster_tolerance_m, "Euclidean clustering distance",
            Range{1e-3, 10.0});
    v.field("min_points", min_points, "smallest cluster, voxels", Range{1, 1e9});
    v.field("min_points_per_class", min_points_per_class, "min_points per class name",
            Range{1, 1e9});
    v.field("small_inside_other_ratio", small_inside_other_ratio,
            "share inside another class's box that drops a cluster below min_points (> 1: never)",
            Range{0.0, 2.0});
    v.field("max_extent_m", max_extent_m, "largest AABB edge of an object", Range{1e-3, 1e4});
    v.field("max_extent_per_class_m", max_extent_per_class_m, "max_extent_m per class name",
            Range{1e-3, 1e4});
    v.field("instance_width_per_class_m", instance_width_per_class_m,
            "typical instance width of classes that stand in rows (0: never split)",
            Range{0.0, 100.0});
    v.field("split_min_instances", split_min_instances,
            "cut a row only when it is this many instance widths long", Range{1.0, 1e3});
    v.field("split_remerge_containment_ratio", split_remerge_containment_ratio,
            "containment from which pieces of one row merge again (> 1: never)", Range{0.0, 2.0});
    v.field("active_radius_m", active_radius_m, "reclustered blocks lie this close to the sensor",
            Range{0.1, 1e4});
    v.field("match_centroid_tolerance_m", match_centroid_tolerance_m,
            "centroid distance of a re-observation without shared voxels", Range{0.0, 100.0});
    v.field("obb_refit_fraction", obb_refit_fraction,
            "relative voxel-count change that triggers a new CGAL box search", Range{0.0, 100.0});
    v.field("max_obb_searches_per_update", max_obb_searches_per_update,
            "CGAL box searches per update; the rest are owed", Range{0, 1e6});
    v.field("merge_containment_ratio", merge_containment_ratio,
            "share of the smaller box inside the other for a merge", Range{0.0, 1.0});
    v.field("merge_across_classes", merge_across_classes, "objects of different classes may merge");
    v.field("fragment_gap_m", fragment_gap_m, "largest box gap of a fragment and its object",
            Range{0.0, 10.0});
    v.field("fragment_gap_per_class_m", fragment_gap_per_class_m, "fragment_gap_m per class name",
            Range{0.0, 1e3});
    v.field("fragment_max_ratio", fragment_max_ratio,
            "largest voxel-count ratio of a fragment to its object", Range{0.0, 1.0});
    v.field("fragment_min_footprint_overlap", fragment_min_footprint_overlap,
            "share of a fragment's footprint inside its object's", Range{0.0, 1.0});
    v.field("fragment_touch_gap_m", fragment_touch_gap_m,
            "largest box gap of a small touching fragment and its object", Range{0.0, 10.0});
    v.field("fragment_touch_max_ratio", fragment_touch_max_ratio,
            "largest voxel-count ratio of a touching fragment to its object", Range{0.0, 1.0});
    v.field("fragment_touch_max_ratio_rows", fragment_touch_max_ratio_rows,
            "fragment_touch_max_ratio for classes with an instance width", Range{0.0, 1.0});
    v.field("wall_completion_max_m", wall_completion_max_m,
            "farthest wall a one-sided box is extended to (0: off)", Range{0.0, 10.0});
    v.field("wall_completion_classes", wall_completion_classes,
            "classes whose one-sided boxes are completed to the wall");
    v.field("wall_completion_lateral_m", wall_completion_lateral_m,
            "the wall is sought this far beside the box face", Range{0.0, 10.0});
    v.field("wall_completion_min_voxels", wall_completion_min_voxels,
            "wall surface voxels in a slice that make a wall", Range{1, 1e6});
    v.field("floor_completion_max_m", floor_completion_max_m,
            "farthest floor a box with a hidden lower part is extended down to (0: off)",
            Range{0.0, 10.0});
    v.field("floor_completion_classes", floor_completion_classes,
            "classes whose boxes are completed down to the floor (empty: all)");
    v.field("floor_completion_margin_m", floor_completion_margin_m,
            "the floor is sought this far around the box's footprint", Range{0.0, 10.0});
    v.field("floor_completion_max_open_fraction", floor_completion_max_open_fraction,
            "share of footprint columns with free space or a surface below that still completes",
            Range{0.0, 1.0});
    v.field("floor_completion_max_support_fraction", floor_completion_max_support_fraction,
            "share of the ring round a box's bottom that is another surface: it stands on it",
            Range{0.0, 1.0});
    v.field("floor_completion_on_legs_classes", floor_completion_on_legs_classes,
            "classes on thin legs: free space under them does not stop the completion");
    v.field("min_listed_probability", min_listed_probability,
            "classes below this mean probability are folded into 'other'", Range{0.0, 1.0});
    v.field("attach_to_places", attach_to_places, "give each object its nearest place as parent");
    v.field("attach_max_distance_m", attach_max_distance_m, "farthest parent place",
            Range{0.0, 1e4});
  }
};

// validateConfig plus the class names (ignored_classes, max_extent_per_class_m keys) and the
// rule max_extent_m > cluster_tolerance_m; throws InputError naming the key.
void validateObjectsConfig(const ObjectsConfig& config, const std::string& prefix = "objects");

}  // namespace dsgx::objects
