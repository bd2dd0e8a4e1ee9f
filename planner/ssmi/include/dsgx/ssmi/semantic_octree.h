#pragma once
// The multi-class semantic occupancy octree of the SSMI baseline (Asgharivaskasi & Atanasov,
// "Semantic OcTree Mapping and Shannon Mutual Information Computation for Robot Exploration"),
// built on OctoMap's OcTreeBaseImpl with a custom node (OctoMap stays in src/).
//
// Belief of one cell. A cell is free (category 0) or occupied by one of K classes (categories
// 1..K). Its belief is the vector of log-odds h_c = log p(c) / p(free), c = 1..K. Storing K = 52
// values per node is what the paper avoids: a node keeps the `top_k` largest entries (class id +
// log-odds) and one value `rest_log_odds` shared by each of the other K - count classes, plus
// the occupancy log-odds log (1 - p(free)) / p(free) derived from them (cached: inner nodes and
// the 2D projection read it).
//
// Inverse sensor model (log-odds increments relative to the prior h0 = log(p_occ0 / (K (1 -
// p_occ0))) of every class, so that the prior is p(free) = 1 - prior_occupancy_probability and
// uniform over classes):
//   pass-through (the ray crosses the cell): the inverse model is p(free) = 1 - miss_probability,
//     each class (miss_probability / K)  ->  every entry += log(miss / (1 - miss))   [< 0]
//   hit with class y (the ray ends in the cell): p(free) = 1 - hit_probability, p(y) =
//     hit_probability * label_accuracy, every other class hit_probability * (1 -
//     label_accuracy) / (K - 1)  ->  entry y += log(p(y) / p(free)) - h0, every other entry
//     (top-k and rest) += log(p(other) / p(free)) - h0.
//   With K = 52, p_occ0 = 0.5 and OctoMap's 0.7 / 0.4 a first hit gives p(occupied) = 0.7 and a
//   first pass-through 0.4, as in OctoMap.
// Clamping: every entry stays in [h_min, h_max] with h_min = log(clamp_min_occupancy / (K (1 -
// clamp_min_occupancy))) (a cell whose entries are all at h_min has occupancy
// clamp_min_occupancy) and h_max = log(clamp_max_class_probability / (1 -
// clamp_max_class_probability)) (one class's odds against free). OctoMap's 0.1192 / 0.971.
// Top-k management: a hit on a class outside the top-k inserts it (from the rest value); when
// more than top_k are kept, the smallest joins the rest, which keeps the rest's total
// probability mass (rest = log((n e^rest + e^h) / (n + 1))); an entry that is not above the rest
// value joins it too, so that cells with the same belief compare equal.
// Pruning: after every update, a parent whose 8 children are leaves with identical beliefs is
// collapsed into one leaf (OctoMap's pruneNode); inner nodes hold their most occupied child's
// belief (OctoMap's max rule).
//
// Frames are integrated as OctoMap's insertPointCloud does: the rays of one batch are
// discretised first (computeRayKeys), each cell is updated once per batch, and a cell that is
// the end of some ray is a hit (never also a pass-through).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/core/config.h"

namespace dsgx::ssmi {

inline constexpr int kMaxTopK = 4;

struct SemanticOctreeConfig {
  double resolution_m = 0.10;                // leaf edge [m]
  int num_classes = 52;                      // K: mesh::classCount() (the factory checks it)
  int top_k = 3;                             // classes kept explicitly per node
  double prior_occupancy_probability = 0.5;  // p(occupied) of an unknown cell
  double hit_probability = 0.7;              // inverse model's p(occupied) at a ray's end
  double miss_probability = 0.4;             // inverse model's p(occupied) on the way
  double label_accuracy = 0.9;               // p(observed class | occupied hit)
  double clamp_min_occupancy = 0.1192;       // occupancy of a cell with every entry at h_min
  double clamp_max_class_probability = 0.971;  // one class's odds against free at h_max
  double occupied_threshold = 0.5;           // p(occupied) above which a cell is occupied

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("resolution_m", resolution_m, "octree leaf edge [m]", Range{0.01, 2.0});
    v.field("num_classes", num_classes, "number of semantic classes K", Range{1, 65534});
    v.field("top_k", top_k, "classes kept explicitly per node", Range{1, kMaxTopK});
    v.field("prior_occupancy_probability", prior_occupancy_probability,
            "p(occupied) of an unknown cell", Range{0.01, 0.99});
    v.field("hit_probability", hit_probability, "inverse model p(occupied) at a ray's end",
            Range{0.5, 0.999});
    v.field("miss_probability", miss_probability, "inverse model p(occupied) on the way",
            Range{0.001, 0.5});
    v.field("label_accuracy", label_accuracy, "p(observed class | occupied hit)", Range{0.0, 1.0});
    v.field("clamp_min_occupancy", clamp_min_occupancy,
            "occupancy of a cell with every entry at the lower clamp", Range{1e-4, 0.5});
    v.field("clamp_max_class_probability", clamp_max_class_probability,
            "one class's odds against free at the upper clamp", Range{0.5, 0.9999});
    v.field("occupied_threshold", occupied_threshold, "p(occupied) above which a cell is occupied",
            Range{0.01, 0.99});
  }
};

// The log-odds increments and bounds derived from the config [nats].
struct SemanticModel {
  int num_classes = 0;
  int top_k = 0;
  float prior = 0.0f;       // h0 of every class
  float miss = 0.0f;        // every entry, pass-through
  float hit = 0.0f;         // the observed class, hit
  float hit_other = 0.0f;   // every other class, hit
  float clamp_min = 0.0f;
  float clamp_max = 0.0f;
  float occupied_threshold_log_odds = 0.0f;

  // Throws InputError naming "<prefix>.<key>" on a bad config (label_accuracy < 1 / K is
  // rejected: a hit must favour the observed class).
  static SemanticModel fromConfig(const SemanticOctreeConfig& config, const std::string& prefix);
};

// One node's belief (plain data; the octree node wraps it).
struct CellBelief {
  std::array<std::uint16_t, kMaxTopK> class_id{};
  std::array<float, kMaxTopK> log_odds{};  // h of class_id[i], by decreasing value
  std::uint8_t count = 0;                  // valid entries
  float rest_log_odds = 0.0f;              // h of each of the other num_classes - count classes
  float occupancy_log_odds = 0.0f;         // log (1 - p(free)) / p(free), derived

  friend bool operator==(const CellBelief&, const CellBelief&) = default;

  // The belief of an unobserved cell.
  static CellBelief prior(const SemanticModel& model);
  double occupancyProbability() const;
  double freeProbability() const { return 1.0 - occupancyProbability(); }
  // p(class) of any class (0 .. K-1), whether in the top-k or the rest.
  double classProbability(const SemanticModel& model, std::uint16_t class_id) const;
  // h of any class.
  float logOdds(std::uint16_t class_id) const;
  // The most likely class, or nullopt when the top-k is empty.
  std::optional<std::uint16_t> topClass() const;
};

// The updates, on a belief alone (the octree applies them; tests check them by hand).
void applyMiss(const SemanticModel& model, CellBelief& cell);
void applyHit(const SemanticModel& model, std::uint16_t class_id, CellBelief& cell);
// Recomputes occupancy_log_odds from the entries.
void refreshOccupancy(const SemanticModel& model, CellBelief& cell);

// One measured ray of a frame: from the sensor to its end point; `hit` = the end point is a
// surface of class `class_id` (else the ray is free up to `end`, e.g. a max-range return).
struct RayObservation {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  bool hit = true;
  std::uint16_t class_id = 0;
};

// A run of consecutive cells along a ray that share one belief: the cells of one octree leaf
// (a pruned node spans several), or of one unobserved region (no node: the prior).
struct RaySegment {
  CellBelief belief;
  int cells = 0;       // ray cells in the run
  bool known = false;  // false: unobserved (prior belief)
};

// An axis-aligned leaf of the octree, as the 2D projection reads it [m].
struct LeafBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double occupancy_probability = 0.0;
};

struct OctreeStats {
  std::size_t nodes = 0;
  std::size_t leaves = 0;
  std::size_t memory_bytes = 0;
};

class SemanticOctree {
 public:
  // Throws InputError naming "<prefix>.<key>".
  explicit SemanticOctree(const SemanticOctreeConfig& config, const std::string& prefix = "ssmi.octree");
  ~SemanticOctree();
  SemanticOctree(SemanticOctree&&) noexcept;
  SemanticOctree& operator=(SemanticOctree&&) noexcept;

  // Integrates one batch of rays (one frame); returns the number of cell updates.
  std::size_t insertRays(const std::vector<RayObservation>& rays);
  // One cell update at the cell containing `point`: a hit of `hit_class`, or a pass-through.
  void updateCell(const Eigen::Vector3d& point, std::optional<std::uint16_t> hit_class);

  // The belief of the leaf containing `point`, or nullopt when it was never observed.
  std::optional<CellBelief> findCell(const Eigen::Vector3d& point) const;
  // Size of the leaf containing `point` [m] (resolution_m unless pruned); nullopt if unobserved.
  std::optional<double> findLeafSizeM(const Eigen::Vector3d& point) const;

  // The ray's cells from `origin` to `end` (OctoMap's computeRayKeys: `end`'s own cell
  // excluded), one belief a cell (the prior where unobserved): the per-cell reference.
  std::vector<CellBelief> rayCells(const Eigen::Vector3d& origin, const Eigen::Vector3d& end) const;
  // The same ray, run-length encoded by octree leaf (RaySegment); one tree search per run.
  std::vector<RaySegment> raySegments(const Eigen::Vector3d& origin, const Eigen::Vector3d& end) const;

  // Every leaf overlapping the box [min, max], in OctoMap's iteration order.
  void forEachLeaf(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                   const std::function<void(const LeafBox&)>& fn) const;
  // Bounds of the observed cells [m]; nullopt when empty.
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bounds() const;

  OctreeStats stats() const;
  const SemanticModel& model() const { return model_; }
  const SemanticOctreeConfig& config() const { return config_; }

 private:
  struct Impl;
  SemanticOctreeConfig config_;
  SemanticModel model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsgx::ssmi
