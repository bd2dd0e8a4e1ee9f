#pragma once
// What the utility reads from the scene graph (utility.h): the regions of interest of places
// and objects, and objects' class distributions. Private to planner/src.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/dsg/scene_graph.h"
#include "dsgx/planner/utility_config.h"
#include "dsgx/places/index.h"
#include "utility_regions.h"
#include "utility_segments.h"

namespace dsgx::planner::detail {

// A region and the numbers that define it (equal keys = equal region geometry). A place's
// potential-edge segments are given by their ends' voxels (SegmentCache builds them);
// `region.segments` stays empty.
struct RegionInput {
  dsg::NodeId id = 0;
  Region region;
  std::vector<SegmentKey> segments;  // canonical keys, in the other places' id order
  std::vector<dsg::NodeId> partners;  // the other place of each segment (increasing)
  std::vector<double> key;
  // Set by PlaceRegionCache: the input is the one of the last full update for this id, as it
  // was (so its key equals the key a region synced then holds).
  bool kept = false;
};

// Place ids (prefix 'p' in the places layer), sorted. Throws InputError naming a place whose
// attributes are not PlaceNodeAttributes.
std::vector<dsg::NodeId> placeIds(const dsg::SceneGraph& graph);
// Object ids (prefix 'O' in the objects layer), sorted. Throws InputError naming an object
// whose attributes are not ObjectNodeAttributes.
std::vector<dsg::NodeId> objectIds(const dsg::SceneGraph& graph);

// Sphere of influence + segments to the places within edge_max_length_m, per place. A
// segment joins the voxels (of `geometry`) holding the two centres.
std::vector<RegionInput> placeRegions(const dsg::SceneGraph& graph,
                                      const std::vector<dsg::NodeId>& places,
                                      const UtilityConfig& config,
                                      const places::GridGeometry& geometry);
// The same into `out` (resized to the places; its entries' vectors are reused, so that an
// update allocates only where a place has more partners than its slot held before).
void placeRegions(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
                  const UtilityConfig& config, const places::GridGeometry& geometry,
                  std::vector<RegionInput>& out);
// placeRegions across full updates. A place keeps its last input (moved over, `kept` set)
// when its centre and radius are bit for bit the same and no place within edge_max_length_m
// of it came, went or moved (of the 27 grid cells about its own, none holds such a place's old
// or new centre); the others are built as placeRegions builds them. So the inputs equal
// placeRegions' every update, at the cost of the changed places' neighbourhoods.
class PlaceRegionCache {
 public:
  // `inputs`: on entry the vector this call left last time (its first entries the places'
  // inputs; what the caller appended after them is discarded); on return, the places' inputs
  // in the order of `places` (the caller may append others).
  void update(const dsg::SceneGraph& graph, const std::vector<dsg::NodeId>& places,
              const UtilityConfig& config, const places::GridGeometry& geometry,
              std::vector<RegionInput>& inputs);
  void clear();
  // Places whose input the last update kept.
  std::size_t kept() const { return kept_; }

 private:
  // The last update's places (sorted ids), their centres [m] and radii [m], and what the
  // inputs were built with (another config or grid rebuilds every input).
  std::vector<dsg::NodeId> ids_;
  std::vector<Eigen::Vector3d> centre_;
  std::vector<double> radius_;
  double max_len_m_ = -1.0;
  double voxel_m_ = -1.0;
  std::size_t kept_ = 0;
};

// The same for the one place `id` of `places` (a scan of the others for its segments: what
// placeRegions gives it, without building every place's region); nullopt when `id` is not in
// `places`.
std::optional<RegionInput> placeRegion(const dsg::SceneGraph& graph,
                                       const std::vector<dsg::NodeId>& places, dsg::NodeId id,
                                       const UtilityConfig& config,
                                       const places::GridGeometry& geometry);
// Shell around the object's box (metadata "aabb", else its bounding box, else its position),
// grown to the size prior of its most probable class.
RegionInput objectRegion(const dsg::Node& object, const UtilityConfig& config);

// The object's metadata "class_probabilities" ({} when absent). Throws InputError naming the
// node when it is not an object of non-negative finite numbers.
std::map<std::string, double> classProbabilities(const dsg::Node& object);
// The most probable class (ties: first by name); "" for an empty distribution.
std::string mostProbableClass(const std::map<std::string, double>& probabilities);

}  // namespace dsgx::planner::detail
