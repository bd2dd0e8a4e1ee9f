#pragma once
// D-opt of candidate branches by a low-rank (bordered) update of the current graph's reduced
// weighted Laplacian, instead of refactorising the augmented graph per candidate.
//
// L_γ of the current graph (n nodes, weights γ_j = ‖Φ_j‖₀) is anchored at node 0 and its
// reduced form L_r (n−1)² is factorised once (CHOLMOD). A branch adds k nodes and m' edges;
// with a_j = e_u − e_v per new edge and W = diag(w_j), the augmented reduced Laplacian is
//
//   L'_r = [L_r 0; 0 0] + A W Aᵀ,   A = [U_E; U_N]  (rows of existing / new nodes).
//
// By the Schur complement of the existing block and the matrix determinant lemma,
//   log det L'_r = log det L_r + log det H + log det S,
//   G = U_Eᵀ L_r⁻¹ U_E (m'×m'),  H = I + W^½ G W^½,
//   S = U_N K U_Nᵀ (k×k),        K = W^½ H⁻¹ W^½  (= W (I + G W)⁻¹, Woodbury),
// exact up to rounding. G needs the entries of L_r⁻¹ between the existing nodes the new edges
// touch: with the simplicial factor L_r = Pᵀ L Lᵀ P, (L_r⁻¹)_{uv} = z_uᵀ z_v, z_u = L⁻¹ P e_u,
// a forward solve that is nonzero only on the elimination-tree path of u (pruned, sparse);
// the z_u are cached across candidates (every branch starts at the robot's last keyframe and
// nearby candidates close loops with the same keyframes). The Laplacian D estimate (eq. 4.37, normalisation of
// criteria.h) is then D = exp((log n' + log det L'_r) / n'), n' = n + k.
#include <cstddef>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/block_graph_matrix.h"

namespace dsgx::spectral {

class AgentGraph;
struct Branch;

// A weighted edge of the augmented graph (indices < n existing, ≥ n new).
struct WeightedEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  double weight = 0.0;
};

struct DOptUpdate {
  std::size_t nodes = 0;            // n' = n + k
  double log_det_reduced = 0.0;     // log det L'_r
  double log_d_opt = 0.0;           // (log n' + log det L'_r) / n'
  double d_opt() const;             // exp(log_d_opt)
  std::size_t new_solves = 0;       // factor solves this evaluation needed (cache misses)
};

// The Laplacian D estimate from log det L_r of a graph with `nodes` nodes (n = 1: D = 1).
double logDOptFromLogDet(std::size_t nodes, double log_det_reduced);

class DOptEvaluator {
 public:
  // Factorises L_r of the graph; throws PoseGraphError if it is not connected (or bad weights).
  DOptEvaluator(std::size_t num_nodes, EdgeEnds ends, const std::vector<double>& weights);
  // The agent graph's Laplacian with its edge weights (AgentGraph::edgeWeights()).
  static DOptEvaluator fromAgentGraph(const AgentGraph& graph);

  std::size_t numNodes() const { return n_; }
  double logDetReduced() const { return log_det_; }
  double logDOpt() const { return logDOptFromLogDet(n_, log_det_); }
  double dOpt() const;

  // The augmented graph: `extra_nodes` new nodes and `edges` (each with ≥ 1 end, any ends
  // allowed). log_det_reduced is −∞ when a new node is left unconnected.
  DOptUpdate evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges);
  DOptUpdate evaluate(const Branch& branch);
  // The same, also giving each new node's marginal information 1 / (L'_r⁻¹)_jj in the
  // augmented graph (from the Schur complement S: (L'_r⁻¹) restricted to the new nodes = S⁻¹).
  DOptUpdate evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges,
                      std::vector<double>* new_marginals);

  // J_i = 1 / (L_r⁻¹)_ii (the inverse effective resistance between node i and the anchor,
  // node 0), the node's marginal information in the weighted-Laplacian model (eq. 5.3's ΔΦ,
  // hallucination.h); the anchor gets its weighted degree, the upper bound of every J_i.
  // One cached forward solve per node. Throws PoseGraphError for a node out of range.
  double marginalInformation(std::size_t node);

  std::size_t cachedColumns() const { return columns_.size(); }
  void clearCache() { columns_.clear(); }

 private:
  using SparseVector = std::vector<std::pair<int, double>>;  // (pivot, value), ascending
  const SparseVector& column(std::size_t node, std::size_t& solves);  // L⁻¹ P e_{node−1}

  std::size_t n_;
  double anchor_degree_ = 0.0;                 // Σ of the weights of the anchor's edges
  std::optional<BlockGraphMatrix> laplacian_;  // absent when n < 2
  double log_det_ = 0.0;
  std::unordered_map<std::size_t, SparseVector> columns_;
  std::vector<int> row_of_;  // scratch of evaluate(): pivot → row of the dense block, −1 between calls
};

// Baseline: log det L'_r of the augmented graph by building and factorising it from scratch
// (pattern, symbolic analysis, numeric factorisation).
double refactorizedLogDetReduced(std::size_t num_nodes, const EdgeEnds& ends,
                                 const std::vector<double>& weights, std::size_t extra_nodes,
                                 const std::vector<WeightedEdge>& edges);

// The branch's new edges as WeightedEdges.
std::vector<WeightedEdge> weightedEdges(const Branch& branch);

}  // namespace dsgx::spectral
