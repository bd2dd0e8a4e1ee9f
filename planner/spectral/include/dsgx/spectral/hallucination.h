#pragma once
// Graph hallucination towards a candidate (thesis eq. 5.1–5.4, 5.9–5.14): the agent graph is
// extended along the candidate path with predicted keyframes, odometry edges and the loop
// closures the path would make, as a *branch* that refers to the agent graph instead of copying
// it (new nodes are numbered n, n+1, ... after the graph's n keyframes).
//
// Nodes: keyframes placed along the path by the agent graph's own keyframe rule (every
// keyframe_distance_m or keyframe_angle_rad, measured from the graph's last keyframe, exact
// crossings on the path's segments with linearly interpolated position and heading), plus one
// final node at the path's end (thesis: "one final node at the frontier's location"). Longer or
// more winding paths therefore get more nodes.
//
// Edges and weights (γ_j = ‖Φ_j‖₀, eq. 5.13–5.14, using the (1 + σ) form of eq. 5.13 — eq. 5.2
// is singular at σ = 0):
//   odometry  p−1 → p:  Φ = (1 + σ_p) Σ⁻¹(eq. 5.1 for that edge's motion)
//   loop      c  → p:   c an existing keyframe or an earlier node of the branch satisfying the
//                       agent graph's loop-closure rule (distance, overlapping views;
//                       agent_graph.h), with the path length to p continuing the graph's travel.
// σ_p ∈ [0, 1] is the novelty near p (share of unobserved space expected there, supplied by the
// caller from its map; 0 when no callback) and P(lc) ∈ [0, 1] the loop-closure probability
// (callback or HallucinationConfig::loop_closure_probability); closures with P(lc) = 0 are
// dropped.
//
// A predicted closure's weight follows eq. 5.3, Φ_lc = P(lc) · ΔΦ_{n_k,n_c} · ψ, made precise:
//   * a node's marginal information in the weighted-Laplacian model is J_i = 1 / (L_r⁻¹)_ii,
//     the inverse effective resistance between i and the anchor (the D-opt of node i's
//     marginal FIM block when Φ is constant, up to the common scale); the anchor, perfectly
//     known, gets its weighted degree, the upper bound of every J_i ((L_r⁻¹)_ii ≥ 1/(L_r)_ii);
//   * ΔΦ_{n_k,n_c} = |J_k − J_c| with n_k the robot's last keyframe and n_c the closure's
//     existing keyframe: revisiting a place known much better (or worse) than where the robot
//     is pays, re-observing a neighbour of equal information does not (the thesis's intent);
//   * ψ = (index_p − c + 1) / (n + k) ∈ (0, 1], the share of the augmented graph's nodes on the
//     loop (c … p along the sequence);
//   γ_lc = (1 + σ_p) · P(lc) · ψ · ΔΦ, with Φ_lc = γ_lc · Φ̂ (Φ̂ the measurement's information,
//   agent_graph.h, scaled to unit D-opt weight) so that ‖Φ_lc‖₀ = γ_lc.
// The J_i come from a MarginalInformationFunction (DOptEvaluator::marginalInformation, from the
// factor the candidates are evaluated against). Without one, or with
// information_difference = false, or for a closure between two predicted nodes (which have no
// marginal yet), the closure takes the measurement's own weight (1 + σ_p) · P(lc) · ω‖Φ̂‖₀,
// ω the view overlap. Note that even then the determinant rewards long loops: the gain of a
// closure of weight γ between p and c in the weighted number of spanning trees is exactly
// 1 + γ·R_eff(p, c).
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/agent_graph.h"
#include "dsgx/spectral/config_fields.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

struct HallucinationConfig {
  double loop_closure_probability = 1.0;  // P(lc) when no callback is given
  double max_novelty = 1.0;               // σ is clamped to [0, max_novelty]
  bool information_difference = true;     // eq. 5.3 closure weights (ΔΦ · ψ); else measurement
  // For callers that derive σ and P(lc) from a map (planner/trajectory_terms.h): the
  // neighbourhood of a node (thesis: 1.5 m) and the share of structured (occupied) columns in
  // it at which a closure is certain (P(lc) = min(1, share / structure_share_for_certain)).
  double neighbourhood_radius_m = 1.5;
  double structure_share_for_certain = 0.3;

  template <class V, class Range = config::Range>
  void declare(V& v) {
    v.field("loop_closure_probability", loop_closure_probability,
            "P(lc) of a predicted loop closure (eq. 5.3)", Range{0.0, 1.0});
    v.field("max_novelty", max_novelty, "upper clamp of the novelty sigma (eq. 5.13)",
            Range{0.0, 1.0});
    v.field("information_difference", information_difference,
            "weigh predicted loop closures by eq. 5.3 (information difference x loop share)");
    v.field("neighbourhood_radius_m", neighbourhood_radius_m,
            "radius around a node for novelty and structure [m]", Range{0.05, 20.0});
    v.field("structure_share_for_certain", structure_share_for_certain,
            "occupied share of the neighbourhood at which P(lc) = 1", Range{1e-3, 1.0});
  }
  void validate() const;  // throws PoseGraphError naming the key
};

// σ ∈ [0, 1] at a predicted keyframe (share of unobserved space expected near it).
using NoveltyFunction = std::function<double(const Pose2& keyframe)>;
// P(lc) ∈ [0, 1] of a predicted closure between a predicted keyframe and an earlier one.
using LoopProbabilityFunction =
    std::function<double(const Pose2& predicted, const Pose2& earlier)>;
// J_i ≥ 0 of an existing keyframe i (see above).
using MarginalInformationFunction = std::function<double(std::size_t keyframe)>;

// An edge of the augmented graph (node indices: < base_nodes existing, ≥ base_nodes new).
struct BranchEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  double weight = 0.0;  // ‖information‖₀
  bool loop_closure = false;
};

struct Branch {
  std::size_t base_nodes = 0;     // n: keyframes of the agent graph
  std::vector<Pose2> keyframes;   // predicted nodes n, n+1, ...
  std::vector<double> novelty;    // σ per predicted node
  std::vector<BranchEdge> edges;  // odometry and predicted loop closures

  std::size_t numNodes() const { return keyframes.size(); }
  std::size_t numLoopClosures() const;
  // The augmented graph as a full PoseGraph copy (for tests and the refactorisation baseline).
  PoseGraph materialize(const AgentGraph& graph) const;
};

// Keyframes along `path` by the keyframe rule, starting from `last_keyframe` (not included);
// the path's last pose is always included (unless it coincides with the last keyframe made).
std::vector<Pose2> keyframesAlongPath(const Pose2& last_keyframe, const std::vector<Pose2>& path,
                                      double keyframe_distance_m, double keyframe_angle_rad);

// Poses along a polyline of waypoints with the heading of travel on each segment (the first
// waypoint keeps `start_yaw_rad`); a turn in place is a pose repeated with the new heading.
std::vector<Pose2> posesAlongPolyline(const std::vector<Eigen::Vector2d>& waypoints,
                                      double start_yaw_rad);

// The branch of `graph` along `path` (SE(2) poses from the robot to the goal). An empty graph
// gets no branch (throws PoseGraphError); an empty path gives an empty branch.
Branch hallucinate(const AgentGraph& graph, const std::vector<Pose2>& path,
                   const HallucinationConfig& config = {}, const NoveltyFunction& novelty = {},
                   const LoopProbabilityFunction& probability = {},
                   const MarginalInformationFunction& marginal = {});

}  // namespace dsgx::spectral
