#include "dsgx/spectral/low_rank_dopt.h"

#include <algorithm>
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

struct Incidence {
  std::vector<std::pair<std::size_t, double>> existing;  // (reduced node + 1, sign), anchor skipped
  std::vector<std::pair<std::size_t, double>> added;     // (new node − n, sign)
};

// Dot product of two sparse vectors with ascending indices.
double sparseDot(const std::vector<std::pair<int, double>>& a,
                 const std::vector<std::pair<int, double>>& b) {
  double sum = 0.0;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].first < b[j].first) ++i;
    else if (b[j].first < a[i].first) ++j;
    else sum += a[i++].second * b[j++].second;
  }
  return sum;
}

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
  const double resistance = sparseDot(z, z);
  return resistance > 0.0 ? 1.0 / resistance : 0.0;
}

DOptUpdate DOptEvaluator::evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges) {
  return evaluate(extra_nodes, edges, nullptr);
}

DOptUpdate DOptEvaluator::evaluate(std::size_t extra_nodes, const std::vector<WeightedEdge>& edges,
                                   std::vector<double>* new_marginals) {
  if (new_marginals) new_marginals->assign(extra_nodes, 0.0);
  const std::size_t total = n_ + extra_nodes;
  const Eigen::Index m = static_cast<Eigen::Index>(edges.size());
  DOptUpdate out;
  out.nodes = total;
  // Incidence of each new edge, split into existing (reduced) and new rows.
  std::vector<Incidence> inc(edges.size());
  for (std::size_t j = 0; j < edges.size(); ++j) {
    const WeightedEdge& e = edges[j];
    if (e.from >= total || e.to >= total || e.from == e.to)
      throw PoseGraphError("candidate edge with invalid end nodes");
    if (!std::isfinite(e.weight) || e.weight < 0.0)
      throw PoseGraphError("candidate edge weight must be finite and non-negative");
    for (const auto& [node, sign] : {std::pair{e.from, 1.0}, std::pair{e.to, -1.0}}) {
      if (node >= n_) inc[j].added.emplace_back(node - n_, sign);
      else if (node > 0) inc[j].existing.emplace_back(node, sign);
    }
  }
  // G = U_Eᵀ L_r⁻¹ U_E = (L⁻¹ P U_E)ᵀ (L⁻¹ P U_E) from the cached sparse z_u.
  std::vector<std::size_t> touched;
  for (const Incidence& i : inc)
    for (const auto& [x, sx] : i.existing) touched.push_back(x);
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  const Eigen::Index t = static_cast<Eigen::Index>(touched.size());
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(t, t);  // (L_r⁻¹) among touched nodes
  for (Eigen::Index a = 0; a < t; ++a)
    for (Eigen::Index b = 0; b <= a; ++b)
      inv(a, b) = inv(b, a) = sparseDot(column(touched[a], out.new_solves),
                                        column(touched[b], out.new_solves));
  auto slot = [&](std::size_t x) {
    return std::lower_bound(touched.begin(), touched.end(), x) - touched.begin();
  };
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index l = 0; l < m; ++l)
    for (const auto& [y, sy] : inc[l].existing)
      for (Eigen::Index j = 0; j <= l; ++j)
        for (const auto& [x, sx] : inc[j].existing) g(j, l) += sx * sy * inv(slot(x), slot(y));
  const Eigen::MatrixXd g_full = g.selfadjointView<Eigen::Upper>();
  Eigen::VectorXd w_half(m);
  for (Eigen::Index j = 0; j < m; ++j) w_half[j] = std::sqrt(edges[j].weight);
  const Eigen::MatrixXd h = Eigen::MatrixXd::Identity(m, m) +
                            w_half.asDiagonal() * g_full * w_half.asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> h_llt(h);
  if (h_llt.info() != Eigen::Success) throw PoseGraphError("low-rank update: H is not SPD");
  const double log_det_h = 2.0 * h_llt.matrixLLT().diagonal().array().log().sum();
  // S = U_N K U_Nᵀ with K = W^½ H⁻¹ W^½.
  const Eigen::MatrixXd k =
      w_half.asDiagonal() * h_llt.solve(Eigen::MatrixXd(w_half.asDiagonal()));
  const Eigen::Index kn = static_cast<Eigen::Index>(extra_nodes);
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(kn, kn);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index l = 0; l < m; ++l)
      for (const auto& [a, sa] : inc[j].added)
        for (const auto& [b, sb] : inc[l].added)
          s(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) += sa * sb * k(j, l);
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
