#pragma once
// Configuration of the weighted-entropy utility of the scene graph (thesis Section 7.3, eq.
// 7.17-7.31; utility.h has the formulas). Entropies are in nats. Validated by the
// UtilityEvaluator constructor (config key prefix "utility").
#include <map>
#include <string>

#include "dsgx/core/config.h"
#include "dsgx/places/map_config.h"

namespace dsgx::planner {

// The occupancy probability of a voxel observed once free (one `occupancy_miss_log_odds` from
// the prior, stored as float like the map does), plus 1e-9 so that this voxel compares as
// settled (p <= bound) whatever the rounding of exp; the next state a sequence of hits and
// misses reaches (a hit and three misses with the defaults, p = 0.413) is far above it.
double settledFreeProbabilityMax(const places::MapConfig& map);
// The same for one hit (`occupancy_hit_log_odds`), minus 1e-9.
double settledOccupiedProbabilityMin(const places::MapConfig& map);

struct UtilityConfig {
  // Weights of the weighted sum of eq. 7.8 / 7.12: geometric entropy of the places' and the
  // objects' voxels of interest (w^{g_p}, w^{g_o}).
  double w_geometric_places = 1.0;
  double w_geometric_objects = 1.0;
  // Per-class semantic weight w^{s,l} (eq. 7.25/7.26) for object and room classes; a class
  // not listed in `semantic_class_weights` gets `semantic_default_weight`. E.g.
  // {"fire_extinguisher": 10} biases exploration towards identifying fire extinguishers.
  double semantic_default_weight = 1.0;
  std::map<std::string, double> semantic_class_weights;
  // Weight of the trajectory term (eq. 7.8): w_trajectory x the relative change of the pose
  // graph's D-optimality a candidate path would cause (viewpoint utilities are ~100-250 nats,
  // relative changes estimated ~0.1-5 %, so weights that matter are ~1e3-1e4). 0 by default, from
  // measurements (planner/spectral/README.md, "Integration defaults"): no consistent coverage
  // gain on the studio and the 2-bedroom apartment, 1.3-5x the median decision time.
  double w_trajectory = 0.0;

  // An object class is room-determining when max_r P(o|r) / min_r P(o|r) exceeds this ratio
  // (eq. 7.21's split into o_1..o_H and o_{H+1}..o_J, which the thesis leaves open).
  double room_determining_ratio = 5.0;
  // Candidates are places and objects whose own utility exceeds this [nats] (50 nats = 72
  // unobserved voxels at log 2 each, about 0.07 m³ of 0.10 m voxels).
  double epsilon = 50.0;

  // Voxels of interest: unobserved voxels (p = 0.5, entropy log 2) and observed voxels whose
  // occupancy probability lies strictly between these two bounds (uncertain: conflicting
  // observations); voxels at or beyond them are settled, weight 0. The defaults are the front
  // end's own single observations (places::MapConfig: one miss -0.4 -> p = 0.401, one hit
  // +0.85 -> 0.701; settledFreeProbabilityMax / settledOccupiedProbabilityMin): one clean
  // observation settles a voxel, as in the thesis's reduction of the geometric entropy to a
  // count of unobserved voxels (Ch. 7, after eq. 7.16), while a hit and a miss (+0.45 ->
  // 0.61) or a hit and two misses (0.51) still count. The old 0.35 / 0.65 left a voxel seen
  // once free uncertain (0.67 nats, near an unobserved voxel's 0.69): 59 % of the utility
  // left on a generated office, so places kept their utility after being seen. These two
  // values are used as set only with `band_from_map` false; with it (the default) a run takes
  // both from its own map's hit / miss log-odds (useMapBand).
  double free_probability_max = settledFreeProbabilityMax(places::MapConfig{});
  double occupied_probability_min = settledOccupiedProbabilityMin(places::MapConfig{});
  // Whether the band follows the run's map (`front_end.map.occupancy_hit_log_odds` /
  // `occupancy_miss_log_odds`): the application replaces the two bounds above with that map's
  // single observations (useMapBand). False uses free_probability_max / occupied_probability_min.
  bool band_from_map = true;
  // Observability (dsgx's addition; the thesis counts every unobserved voxel): an unobserved
  // voxel is of interest only when a face neighbour is observed free space, i.e. on the
  // boundary a sensor can see across. Without it the never-observable voxels inside walls and
  // furniture, or under the camera's blind band near the floor, keep entities' utility above ε
  // forever. Off gives eq. 7.13 over every unobserved voxel.
  bool unobserved_at_frontier_only = true;

  // Places: the sphere of influence has radius = the place's `distance` + this margin [m].
  double sphere_margin_m = 0.0;
  // Places: straight segments to every other place whose centre lies within this distance
  // (potential undiscovered edges); 0 turns segments off [m]. The thesis says "nearby places"
  // without a number. The pairs grow with the square of this length and each costs its tube:
  // office_600 (about 4 100 places on 600 m², 0.4 m apart), quick, 1800 s, seeds 0 / 1, with
  // session 14's frontier defaults (dsg_planner.h): 3 m matched 27 / 26 rooms at 148 / 132 ms
  // median decision, 2 m 27 / 27 at 72 / 75 ms, 1.5 m 27 / 27 at 58 / 57 ms (README).
  double edge_max_length_m = 1.5;
  // Places: a voxel lies on a segment when its centre is within this distance of it [m].
  double edge_tube_radius_m = 0.05;

  // Objects: voxels of interest are those in the shell of this thickness around the object's
  // box (outside the box) [m].
  double object_shell_m = 0.2;
  // Objects: a size prior per class [m]: each edge of the object's box is grown (about its
  // centre) to at least this length before the shell is added.
  std::map<std::string, double> object_size_prior_m;

  template <class V>
  void declare(V& v) {
    using config::Range;
    v.field("w_geometric_places", w_geometric_places, "weight of the places' geometric entropy",
            Range{0.0, 1e6});
    v.field("w_geometric_objects", w_geometric_objects,
            "weight of the objects' geometric entropy", Range{0.0, 1e6});
    v.field("semantic_default_weight", semantic_default_weight,
            "semantic weight of a class not in semantic_class_weights", Range{0.0, 1e6});
    v.field("semantic_class_weights", semantic_class_weights,
            "semantic weight per object or room class", Range{0.0, 1e6});
    v.field("w_trajectory", w_trajectory,
            "weight of a path's relative D-optimality change", Range{0.0, 1e6});
    v.field("room_determining_ratio", room_determining_ratio,
            "max_r P(o|r) / min_r P(o|r) above which a class determines the room",
            Range{1.0, 1e12});
    v.field("epsilon", epsilon, "least own utility of a candidate, nats", Range{0.0, 1e9});
    v.field("free_probability_max", free_probability_max,
            "occupancy probability at or below which an observed voxel is settled free",
            Range{0.0, 0.5});
    v.field("occupied_probability_min", occupied_probability_min,
            "occupancy probability at or above which an observed voxel is settled occupied",
            Range{0.5, 1.0});
    v.field("band_from_map", band_from_map,
            "the uncertain band is the run's map's single observations (false: the two bounds)");
    v.field("unobserved_at_frontier_only", unobserved_at_frontier_only,
            "unobserved voxels count only next to observed free space");
    v.field("sphere_margin_m", sphere_margin_m, "added to a place's radius", Range{-10.0, 10.0});
    v.field("edge_max_length_m", edge_max_length_m,
            "places closer than this get a potential-edge segment (0 = off)", Range{0.0, 100.0});
    v.field("edge_tube_radius_m", edge_tube_radius_m, "half-width of a potential-edge segment",
            Range{0.0, 10.0});
    v.field("object_shell_m", object_shell_m, "thickness of the shell around an object's box",
            Range{0.0, 10.0});
    v.field("object_size_prior_m", object_size_prior_m, "least box edge per object class",
            Range{0.0, 100.0});
  }
};

// validateConfig plus the cross-field rules (all weights zero; unknown class names in
// semantic_class_weights / object_size_prior_m are checked by the evaluator, which knows the
// room classes). Throws InputError naming the key(s).
void validateUtilityConfig(const UtilityConfig& config, const std::string& prefix = "utility");

// With `band_from_map`, sets free_probability_max / occupied_probability_min to `map`'s single
// observations (settledFreeProbabilityMax / settledOccupiedProbabilityMin); without it, leaves
// them. Throws InputError naming the keys when band_from_map is on and either bound differs from
// its default, since the bound set would be silently replaced.
void useMapBand(UtilityConfig& config, const places::MapConfig& map,
                const std::string& prefix = "utility");

}  // namespace dsgx::planner
