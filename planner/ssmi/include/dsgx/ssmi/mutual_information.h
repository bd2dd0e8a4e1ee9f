#pragma once
// Shannon mutual information between the semantic octree and one semantic range measurement
// (a ray that returns the range and the class of the first occupied cell), in closed form, as
// in Asgharivaskasi & Atanasov's theorem: a sum over the ray's cells of per-cell terms weighted
// by the probabilities of the first hit.
//
// Derivation (what this code computes). A ray crosses cells 1..N with independent beliefs p_n
// over {free, class 1..K}. With a noise-free sensor the measurement is z = (n, k): the first
// non-free cell n and its class k, with probability
//     p(n, k) = p_n(k) * prod_{j<n} p_j(free).
// Given z the map update is deterministic (semantic_octree.h's inverse model): cells j < n get
// the pass-through update, cell n the hit update of class k, cells beyond are untouched. The
// information z brings about the map, I = E_z[ KL(p(m | z) || p(m)) ], factors over the
// independent cells:
//     I = sum_n sum_k p(n, k) [ KL_hit(n, k) + sum_{j<n} KL_miss(j) ]
//       = sum_n P_n [ H_n + (1 - p_n(free)) F_n ],
// with P_n = prod_{j<n} p_j(free), F_n = sum_{j<n} KL_miss(j), H_n = sum_k p_n(k) KL_hit(n, k)
// and KL(q || p) of two beliefs in log-odds h, h' against free:
//     KL = sum_c p'(c) (h'_c - h_c) - log(1 + sum e^{h'}) + log(1 + sum e^{h}).
// As in the paper, only hit outcomes are summed: the no-return outcome (all N cells free,
// probability P_{N+1}) would add P_{N+1} F_{N+1} >= 0, so the sum is a lower bound of the
// expectation over every outcome; the sum over the rays of a set of poses is the paper's lower
// bound of the information of the whole set (overlaps between rays are not discounted).
// A hit on a class outside a cell's top-k is evaluated on the full K-class belief (that class
// from the rest value), so all rest classes share one term, multiplied by their count.
//
// Run-length encoding (the paper's speed-up). Consecutive cells of one octree leaf (or of one
// unobserved region) have one belief: a run of w cells with p(free) = q, H, M = KL_miss,
// o = 1 - q entered with P and F contributes
//     P [ (H + o F) S0 + o M S1 ],  S0 = sum_{i<w} q^i,  S1 = sum_{i<w} i q^i,
// then P <- P q^w and F <- F + w M, so each run costs one belief evaluation and one tree search.
// Both evaluations stop once P < min_reach_probability (further cells cannot change I by more
// than P times the ray's remaining terms).
#include <vector>

#include "dsgx/ssmi/semantic_octree.h"

namespace dsgx::ssmi {

// The per-cell quantities of the closed form [nats].
struct CellInformation {
  double free_probability = 1.0;  // p(free)
  double hit_information = 0.0;   // H = sum_k p(k) KL(hit k posterior || belief)
  double miss_information = 0.0;  // M = KL(pass-through posterior || belief)
};

CellInformation cellInformation(const SemanticModel& model, const CellBelief& belief);

// KL(posterior || prior) of two beliefs over {free, K classes} [nats].
double klDivergence(const SemanticModel& model, const CellBelief& posterior, const CellBelief& prior);

// I of one ray from its cells, one term per cell (the reference).
double rayInformation(const SemanticModel& model, const std::vector<CellBelief>& cells,
                      double min_reach_probability = 0.0);
// I of one ray from its run-length-encoded segments.
double rayInformation(const SemanticModel& model, const std::vector<RaySegment>& segments,
                      double min_reach_probability = 0.0);

}  // namespace dsgx::ssmi
