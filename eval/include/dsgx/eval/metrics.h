#pragma once
// The thesis's Table 7.1 metrics (Section 7.5.1) of a DSG against a scene's ground truth, one
// group per layer. Each definition is made exact in eval/README.md; in short:
//   rooms   — one-to-one matches of DSG rooms to counted GT rooms by their child places;
//   places  — size and connectivity of the places graph, places outside the scene, and paths
//             between seeded point pairs of the navigable footprint;
//   objects — one-to-one same-class matches within a centroid distance (optimal assignment).
// Fractions are in [0, 1]; a fraction whose denominator is empty is 0.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "dsgx/core/timing.h"
#include "dsgx/dsg/scene_graph.h"
#include "dsgx/eval/eval_config.h"
#include "dsgx/eval/observed_floor.h"
#include "dsgx/mesh/ground_truth.h"

namespace dsgx::eval {

struct RoomMetrics {
  double precision = 0.0;               // matched DSG rooms / (DSG rooms - in_uncounted)
  double coverage = 0.0;                // matched GT rooms / counted GT rooms
  double recall = 0.0;                  // matched explored GT rooms / explored GT rooms
  double connectivity_precision = 0.0;  // true DSG room edges / DSG edges between matched rooms
  double connectivity_recall = 0.0;     // GT edges found / GT edges between explored rooms
  double label_accuracy = 0.0;          // matched rooms with the GT label / matched rooms
  std::size_t count = 0;                // DSG rooms
  std::size_t gt_count = 0;             // counted GT rooms
  std::size_t explored_gt_count = 0;    // counted GT rooms in the explored region
  std::size_t matched = 0;
  std::size_t in_uncounted = 0;         // unmatched DSG rooms inside an uncounted GT room
  std::size_t edges = 0;                // DSG room-room edges
  std::size_t gt_edges = 0;             // GT edges between counted rooms
};

struct PlaceMetrics {
  std::size_t count = 0;
  std::size_t edges = 0;
  double avg_degree = 0.0;              // 2 edges / count
  double disconnected_fraction = 0.0;   // places outside the largest component / count
  std::size_t clusters_gt5 = 0;         // other components with more than 5 places
  std::size_t components = 0;
  double outside_fraction = 0.0;        // places in no counted GT room nor on the footprint
  std::size_t path_pairs = 0;           // pairs sampled
  double paths_found = 0.0;             // pairs joined through the places graph / pairs
  double mean_shortest_path_m = 0.0;    // over the pairs joined
};

struct ObjectMetrics {
  std::size_t count = 0;                // DSG objects
  std::size_t gt_count = 0;
  std::size_t explored_gt_count = 0;    // GT objects in explored GT rooms
  std::size_t matched = 0;
  double precision = 0.0;               // matched DSG objects / DSG objects
  double coverage = 0.0;                // matched GT objects / GT objects
  double recall = 0.0;                  // matched explored GT objects / explored GT objects
  double mean_error_m = 0.0;            // centroid distance over matches
  double max_error_m = 0.0;
};

struct DsgMetrics {
  RoomMetrics rooms;
  PlaceMetrics places;
  ObjectMetrics objects;

  // {"rooms": {...}, "places": {...}, "objects": {...}} with the field names above.
  nlohmann::json toJson() const;
};

// Validates cfg (InputError naming the key under "eval"). `timings` may be null.
DsgMetrics evaluateDsg(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                       const ObservedFloor& observed, const EvalConfig& cfg,
                       core::Timings* timings = nullptr);

// Group by group (each also used by evaluateDsg).
RoomMetrics evaluateRooms(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                          const ObservedFloor& observed, const EvalConfig& cfg);
PlaceMetrics evaluatePlaces(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                            const EvalConfig& cfg);
ObjectMetrics evaluateObjects(const dsg::SceneGraph& graph, const mesh::GroundTruth& gt,
                              const ObservedFloor& observed, const EvalConfig& cfg);

// The points of paths_found: `count` points drawn uniformly over the navigable cells (a cell,
// then a uniform point in it) from a std::mt19937_64 seeded with `seed`; pair k is points
// 2k and 2k + 1. Empty when the footprint has no navigable cell.
std::vector<Eigen::Vector2d> samplePathPoints(const mesh::NavigableFootprint& footprint,
                                              std::size_t count, std::uint64_t seed);
// The same over the navigable cells whose centre lies in a counted room's floor polygon (only
// counted rooms enter the metrics: an outdoor terrace or an unnamed store room does not), or
// over the whole footprint when no counted room covers a navigable cell.
std::vector<Eigen::Vector2d> samplePathPoints(const mesh::GroundTruth& gt, std::size_t count,
                                              std::uint64_t seed);

}  // namespace dsgx::eval
