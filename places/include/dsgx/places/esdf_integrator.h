#pragma once
// Incremental Euclidean signed distance field (ESDF) and generalized Voronoi diagram (GVD) built
// from the TSDF, in the spirit of voxblox's raise/lower wavefronts with nearest-site ("parent")
// tracking as in Hydra's GVD.
//
// Sites. A TSDF voxel with weight > 0 and |tsdf| < band_voxels * voxel_size is a fixed "site":
// its ESDF distance is its TSDF value and its parent is itself. Every other observed voxel with
// tsdf >= band is free; its distance is min over sites s of |x - s| + d(s) (metres, between voxel
// centres), found by propagation: each voxel takes the best of |x - parent(n)| + d(parent(n))
// over its 26 neighbours n, so the distance is always exact for its parent (quasi-Euclidean
// only in the choice of the parent). Observed voxels with tsdf <= -band are "inside": distance =
// TSDF value (negative), never propagated. Distances are capped at max_distance_m.
//
// Unknown space. TSDF voxels with weight 0 (or in unallocated blocks) stay unknown in the ESDF
// and nothing propagates into or through them: a free voxel only learns of sites reachable
// through a 26-connected chain of observed free voxels. (Conservative: unknown is never treated
// as free, so the GVD never lies in unknown space.)
//
// Incremental update. update() takes the TSDF blocks whose voxels changed. A site whose distance
// grows by more than raise_tolerance_voxels, or that stops being a site, starts a raise wave:
// every free voxel reachable from it whose parent is no longer valid is reset, and the valid
// voxels bordering the reset region are queued. A free voxel that becomes unknown also starts
// one, resetting the connected voxels that shared its parent (their path may have run through
// it). Newly observed free voxels pull their best neighbour's parent. New or lowered sites and
// the queued border then start the lower wave: a bucketed queue (quarter-voxel distance buckets,
// each first in first out), so voxels settle nearly nearest-first, deterministically. Only
// voxels within max_distance_m of a changed site are touched. Sites whose distance grows within
// the tolerance leave their dependents up to raise_tolerance_voxels too small.
//
// Measured accuracy (tests/places/test_esdf.cc, 0.10 m voxels, box scenes, Release):
//   vs brute force min over all sites s of |x - s| + d(s) (the quasi-Euclidean error of parent
//   propagation): furnished room max 0.074 voxel, mean 0.0017 voxel; room with nine 1-voxel
//   pillars max 0.074 voxel, mean 0.0001 voxel;
//   vs the analytic distance to the box surfaces (adds the band's discretisation): max 0.27
//   voxel, mean 0.013 voxel;
//   incremental vs batch recompute of the same TSDF: reveal in 4 frames, remove / move / shift
//   obstacles: identical distances; 10 randomised frames (boxes added, removed, shifted by
//   sub-voxel steps, blocks dropped to unknown and re-observed): max difference 0.04 voxel (the
//   raise tolerance); GVD sets within one voxel of each other (ties pick other parents).
//
// GVD. After each update the GVD flags of voxels whose distance, parent or state changed (and of
// their 26 neighbours) are re-evaluated; see gvd.h for the criterion and the query API.
#include <cstddef>
#include <vector>

#include "dsgx/core/config.h"
#include "dsgx/core/timing.h"
#include "dsgx/places/gvd.h"
#include "dsgx/places/index.h"
#include "dsgx/places/layer.h"
#include "dsgx/places/voxels.h"

namespace dsgx::places {

struct EsdfConfig {
  double max_distance_m = 2.0;  // propagation cap [m]; free voxels farther from any site hold it
  // |tsdf| < band_voxels * voxel_size is a fixed site [voxels]. 2 rather than 1: surfaces seen
  // at a grazing angle (the floor from across a room) have no TSDF value within one voxel of
  // zero, and a 1-voxel band loses them as sites, which inflates clearances and merges rooms
  // (apartment_2bed tour: 2 rooms found with band 1, 5 with band 2).
  double band_voxels = 2.0;
  // GVD: two parents are distinct basis points when, seen from the voxel, the angle between
  // them is >= min_gvd_angle_deg, or when they are more than min_basis_separation_voxels apart.
  double min_gvd_angle_deg = 120.0;          // [deg]
  double min_basis_separation_voxels = 4.0;  // Euclidean distance between parent indices [voxels]
  // A site whose distance grows by at most this much keeps its dependents (no raise) [voxels].
  double raise_tolerance_voxels = 0.05;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("max_distance_m", max_distance_m, "ESDF propagation cap [m]", Range{0.1, 10.0});
    v.field("band_voxels", band_voxels, "fixed TSDF band half-width [voxels]", Range{0.75, 4.0});
    v.field("min_gvd_angle_deg", min_gvd_angle_deg,
            "angle between two parents that makes them distinct basis points [deg]",
            Range{10.0, 180.0});
    v.field("min_basis_separation_voxels", min_basis_separation_voxels,
            "parent separation that makes them distinct basis points [voxels]", Range{1.0, 100.0});
    v.field("raise_tolerance_voxels", raise_tolerance_voxels,
            "site distance growth tolerated without a raise wave [voxels]", Range{0.0, 1.0});
  }
};

// What one update() did.
struct EsdfUpdateStats {
  std::size_t blocks = 0;          // TSDF blocks ingested
  std::size_t raise_seeds = 0;     // sites removed or grown
  std::size_t raised_voxels = 0;   // free voxels reset by the raise wave
  std::size_t lower_pops = 0;      // voxels settled by the lower wave
  std::size_t changed_voxels = 0;  // voxels whose distance, parent or state changed
  std::size_t gvd_evaluated = 0;   // voxels whose GVD flag was re-evaluated
};

// Sorted indices of the blocks whose `updated` flag is set (does not clear the flags).
std::vector<BlockIndex> updatedBlocks(const Layer<TsdfVoxel>& tsdf);

// Owns the ESDF layer and the GVD. Not thread-safe: one update at a time, no reads during it.
class EsdfIntegrator {
 public:
  // Throws InputError (key "esdf.<field>") on a bad config. `timings` may be nullptr; timers
  // "places/esdf_update" and "places/gvd_update".
  EsdfIntegrator(const GridGeometry& geometry, EsdfConfig config,
                 core::Timings* timings = nullptr);

  // Re-reads the given TSDF blocks (unallocated ones are skipped) and propagates the changes.
  // The TSDF layer must share this integrator's geometry.
  EsdfUpdateStats update(const Layer<TsdfVoxel>& tsdf, const std::vector<BlockIndex>& blocks);
  // Clears the ESDF and GVD and rebuilds them from every allocated TSDF block.
  EsdfUpdateStats recompute(const Layer<TsdfVoxel>& tsdf);

  const Layer<EsdfVoxel>& layer() const { return layer_; }
  const Gvd& gvd() const { return gvd_; }
  const EsdfConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return layer_.geometry(); }

 private:
  void ingestBlock(const Block<TsdfVoxel>& tsdf_block);
  void ingestVoxel(const TsdfVoxel& t, EsdfVoxel& e, const GlobalIndex& g, bool may_pull);
  void raise();
  void pull();
  void lower();
  void markChanged(EsdfVoxel& e, const GlobalIndex& g);
  void pushLower(const EsdfVoxel& e, const GlobalIndex& g);
  template <typename Access>
  void propagateFrom(Access& access, const GlobalIndex& g, const EsdfVoxel& e);
  bool parentValid(const EsdfVoxel& e, const GlobalIndex& g);

  EsdfConfig config_;
  core::Timings* timings_;
  Layer<EsdfVoxel> layer_;
  Gvd gvd_;
  float voxel_m_;
  float band_m_;
  float max_distance_m_;
  float raise_tolerance_m_;
  // Per-update work lists (kept as members to reuse their storage).
  // A raise-wave entry: resets neighbours whose parent is invalid, and, for a free voxel that
  // became unknown (severing the paths through it), neighbours that share its old parent.
  struct RaiseSeed {
    GlobalIndex index;
    GlobalIndex severed_parent;
    bool severs = false;
  };
  std::vector<RaiseSeed> raise_seeds_;
  std::vector<GlobalIndex> pull_;
  std::vector<GlobalIndex> changed_;
  // Lower-wave queue: buckets of kBucketVoxels * voxel size in distance, each processed first
  // in first out (near-Dijkstra order, deterministic; a voxel improved again is re-queued).
  static constexpr float kBucketVoxels = 0.25f;
  struct Queued {
    GlobalIndex index;
    float distance_m;  // the voxel's distance when queued; stale entries are skipped
  };
  std::vector<std::vector<Queued>> buckets_;
  std::size_t current_bucket_ = 0;
  std::size_t queued_ = 0;
  EsdfUpdateStats stats_;
};

}  // namespace dsgx::places
