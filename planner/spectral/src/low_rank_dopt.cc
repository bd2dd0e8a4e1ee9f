#include "dsgx/spectral/low_rank_dopt.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "dsgx/spectral/agent_graph.h"
#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/hallucination.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {
namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

// The incidence of one new edge, split into its existing (reduced, anchor dropped) and its new
// rows; an edge has at most two ends, so no allocation.
struct Incidence {
  struct End {
    std::size_t node = 0;  // existing: node index (> 0); new: node − n
    double sign = 0.0;
    Eigen::Index slot = 0;  // existing only: position among the touched nodes
  };
  std::array<End, 2> existing{};
  std::array<End, 2> added{};
  std::size_t num_existing = 0;
  std::size_t num_added = 0;
};

}  // namespace

double DOptUpdate::d_opt() const { return std::exp(log_d_opt); }

double logDOptFromLogDet(std::size_t nodes, double log_det_reduced) {
  if (nodes == 0) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(nodes);
  return (std::log(n) + log_det_reduced) / n;
}

DOptEvaluator::DOptEvaluator(std::size_t num_nodes, EdgeEnds ends,
                             const std::vector<double>& weights)
    : n_(num_nodes) {
  if (n_ == 0) throw PoseGraphError("D-opt of an empty graph");
  if (weights.size() != ends.size()) throw PoseGraphError("one weight per edge is required");
  for (std::size_t j = 0; j < ends.size(); ++j)
    if ((ends[j].first == 0) != (ends[j].second == 0)) anchor_degree_ += weights[j];
  if (n_ < 2) return;
  laplacian_.emplace(n_, 1, std::move(ends), SparseCholesky::Mode::kSimplicial);
  laplacian_->setWeights(weights);
  if (!laplacian_->factorize())
    throw PoseGraphError("the reduced Laplacian is not positive definite (disconnected graph?)");
  log_det_ = laplacian_->logDetReduced();
}

DOptEvaluator DOptEvaluator::fromAgentGraph(const AgentGraph& graph) {
  return DOptEvaluator(graph.numKeyframes(), edgeEnds(graph.poseGraph()), graph.edgeWeights());
}

double DOptEvaluator::dOpt() const { return std::exp(logDOpt()); }

const DOptEvaluator::SparseVector& DOptEvaluator::column(std::size_t node, std::size_t& solves) {
  auto it = columns_.find(node);
  if (it != columns_.end()) return it->second;
  ++solves;
  return columns_.emplace(node, laplacian_->unitForwardSolve(static_cast<Eigen::Index>(node) - 1))
      .first->second;
}

double DOptEvaluator::marginalInformation(std::size_t node) {
  if (node >= n_) throw PoseGraphError("marginal information of node " + std::to_string(node) +
                                       " of a graph of " + std::to_string(n_) + " nodes");
  if (node == 0) return anchor_degree_;
  std::size_t solves = 0;
  const SparseVector& z = column(node, solves);
  double resistance = 0.0;  // (L_r⁻¹)_ii = ‖z_i‖²
  for (const auto& entry : z) resistance += entry.second * entry.second;
  return resistance > 0.0 ? 1.0 / resistance : 0.0;
}

DOptUpdate DOptEvaluator::evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges) {
  return evaluate(extra_nodes, edges, nullptr);
}

DOptUpdate DOptEvaluator::evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges,
                                   std::vector<double>* new_marginals) {
  if (new_marginals) new_marginals->assign(extra_nodes, 0.0);
  const std::size_t total = n_ + extra_nodes;
  DOptUpdate out;
  out.nodes = total;
  // Incidence of each new edge; "coupled" edges are those with an existing non-anchor end.
  // Only they give nonzero rows of G (an uncoupled edge's row of U_E is zero), so H and K are
  // block diagonal: H = diag(H_c, I), K = diag(W_c^½ H_c⁻¹ W_c^½, W_u), and the dense work is
  // on the coupled edges only (the closures and the branch's first odometry edge).
  std::vector<Incidence> inc(edges.size());
  std::vector<std::size_t> touched;
  std::vector<std::size_t> coupled;
  for (std::size_t j = 0; j < edges.size(); ++j) {
    const WeightedEdge& e = edges[j];
    if (e.from >= total || e.to >= total || e.from == e.to)
      throw PoseGraphError("candidate edge with invalid end nodes");
    if (!std::isfinite(e.weight) || e.weight < 0.0)
      throw PoseGraphError("candidate edge weight must be finite and non-negative");
    Incidence& i = inc[j];
    for (const auto& [node, sign] : {std::pair{e.from, 1.0}, std::pair{e.to, -1.0}}) {
      if (node >= n_) i.added[i.num_added++] = {node - n_, sign, 0};
      else if (node > 0) i.existing[i.num_existing++] = {node, sign, 0};
    }
    for (std::size_t a = 0; a < i.num_existing; ++a) touched.push_back(i.existing[a].node);
    if (i.num_existing > 0) coupled.push_back(j);
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const std::size_t j : coupled)
    for (std::size_t a = 0; a < inc[j].num_existing; ++a) {
      Incidence::End& end = inc[j].existing[a];
      end.slot = std::lower_bound(touched.begin(), touched.end(), end.node) - touched.begin();
    }
  // (L_r⁻¹) among the touched nodes = ZᵀZ, Z = [z_u] (the cached sparse columns L⁻¹ P e_u)
  // scattered into a dense block over the union of their elimination-tree paths.
  const Eigen::Index t = static_cast<Eigen::Index>(touched.size());
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(t, t);
  if (t > 0) {
    std::vector<const SparseVector*> cols(touched.size());
    for (std::size_t a = 0; a < touched.size(); ++a)
      cols[a] = &column(touched[a], out.new_solves);
    if (row_of_.size() != n_ - 1) row_of_.assign(n_ - 1, -1);
    std::vector<int> rows;
    for (const SparseVector* z : cols)
      for (const auto& entry : *z)
        if (row_of_[static_cast<std::size_t>(entry.first)] < 0) {
          row_of_[static_cast<std::size_t>(entry.first)] = static_cast<int>(rows.size());
          rows.push_back(entry.first);
        }
    Eigen::MatrixXd z = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), t);
    for (Eigen::Index a = 0; a < t; ++a)
      for (const auto& [pivot, value] : *cols[static_cast<std::size_t>(a)])
        z(row_of_[static_cast<std::size_t>(pivot)], a) = value;
    for (const int pivot : rows) row_of_[static_cast<std::size_t>(pivot)] = -1;
    inv.noalias() = z.transpose() * z;
  }
  // G_c = U_Eᵀ L_r⁻¹ U_E on the coupled edges, H_c = I + W_c^½ G_c W_c^½.
  const Eigen::Index mc = static_cast<Eigen::Index>(coupled.size());
  Eigen::VectorXd w_half(mc);
  for (Eigen::Index p = 0; p < mc; ++p)
    w_half[p] = std::sqrt(edges[coupled[static_cast<std::size_t>(p)]].weight);
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(mc, mc);
  for (Eigen::Index p = 0; p < mc; ++p) {
    const Incidence& ip = inc[coupled[static_cast<std::size_t>(p)]];
    for (Eigen::Index q = 0; q <= p; ++q) {
      const Incidence& iq = inc[coupled[static_cast<std::size_t>(q)]];
      double g = 0.0;
      for (std::size_t a = 0; a < ip.num_existing; ++a)
        for (std::size_t b = 0; b < iq.num_existing; ++b) {
          const Incidence::End& x = ip.existing[a];
          const Incidence::End& y = iq.existing[b];
          g += x.sign * y.sign * inv(x.slot, y.slot);
        }
      h(p, q) += w_half[p] * g * w_half[q];
      h(q, p) = h(p, q);
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> h_llt(h);
  if (h_llt.info() != Eigen::Success) throw PoseGraphError("low-rank update: H is not SPD");
  const double log_det_h = 2.0 * h_llt.matrixLLT().diagonal().array().log().sum();
  // S = U_N K U_Nᵀ: uncoupled edges add w_j a_N a_Nᵀ, coupled ones K_c = W_c^½ H_c⁻¹ W_c^½.
  const Eigen::Index kn = static_cast<Eigen::Index>(extra_nodes);
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(kn, kn);
  for (std::size_t j = 0; j < edges.size(); ++j) {
    const Incidence& i = inc[j];
    if (i.num_existing > 0) continue;
    for (std::size_t a = 0; a < i.num_added; ++a)
      for (std::size_t b = 0; b < i.num_added; ++b) {
        const Incidence::End& x = i.added[a];
        const Incidence::End& y = i.added[b];
        s(static_cast<Eigen::Index>(x.node), static_cast<Eigen::Index>(y.node)) +=
            x.sign * y.sign * edges[j].weight;
      }
  }
  if (mc > 0) {
    const Eigen::MatrixXd k =
        w_half.asDiagonal() * h_llt.solve(Eigen::MatrixXd(w_half.asDiagonal()));
    for (Eigen::Index p = 0; p < mc; ++p) {
      const Incidence& ip = inc[coupled[static_cast<std::size_t>(p)]];
      for (Eigen::Index q = 0; q < mc; ++q) {
        const Incidence& iq = inc[coupled[static_cast<std::size_t>(q)]];
        for (std::size_t a = 0; a < ip.num_added; ++a)
          for (std::size_t b = 0; b < iq.num_added; ++b) {
            const Incidence::End& x = ip.added[a];
            const Incidence::End& y = iq.added[b];
            s(static_cast<Eigen::Index>(x.node), static_cast<Eigen::Index>(y.node)) +=
                x.sign * y.sign * k(p, q);
          }
      }
    }
  }
  double log_det_s = 0.0;
  if (kn > 0) {
    const Eigen::LLT<Eigen::MatrixXd> s_llt(s);
    if (s_llt.info() != Eigen::Success) {
      out.log_det_reduced = kMinusInf;
      out.log_d_opt = kMinusInf;
      return out;
    }
    log_det_s = 2.0 * s_llt.matrixLLT().diagonal().array().log().sum();
    // S is the Schur complement of the existing block, so (L'_r⁻¹) on the new nodes is S⁻¹.
    if (new_marginals) {
      const Eigen::MatrixXd s_inv = s_llt.solve(Eigen::MatrixXd::Identity(kn, kn));
      for (Eigen::Index a = 0; a < kn; ++a)
        (*new_marginals)[static_cast<std::size_t>(a)] = s_inv(a, a) > 0.0 ? 1.0 / s_inv(a, a) : 0.0;
    }
  }
  out.log_det_reduced = log_det_ + log_det_h + log_det_s;
  out.log_d_opt = logDOptFromLogDet(total, out.log_det_reduced);
  return out;
}

std::vector<WeightedEdge> weightedEdges(const Branch& branch) {
  std::vector<WeightedEdge> out;
  out.reserve(branch.edges.size());
  for (const BranchEdge& e : branch.edges) out.push_back({e.from, e.to, e.weight});
  return out;
}

DOptUpdate DOptEvaluator::evaluate(const Branch& branch) {
  if (branch.base_nodes != n_)
    throw PoseGraphError("the branch was hallucinated from a graph of another size");
  return evaluate(branch.numNodes(), weightedEdges(branch));
}

double refactorizedLogDetReduced(std::size_t num_nodes, const EdgeEnds& ends,
                                 const std::vector<double>& weights, std::size_t extra_nodes,
                                 const std::vector<WeightedEdge>& edges) {
  const std::size_t total = num_nodes + extra_nodes;
  if (total < 2) return 0.0;
  EdgeEnds all = ends;
  std::vector<double> w = weights;
  for (const WeightedEdge& e : edges) {
    all.emplace_back(e.from, e.to);
    w.push_back(e.weight);
  }
  BlockGraphMatrix l(total, 1, std::move(all), SparseCholesky::Mode::kAuto);
  l.setWeights(w);
  if (!l.factorize()) return kMinusInf;
  return l.logDetReduced();
}

}  // namespace dsgx::spectral
