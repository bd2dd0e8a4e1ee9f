#include "dsgx/spectral/block_graph_matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

BlockGraphMatrix::BlockGraphMatrix(std::size_t num_nodes, int block, EdgeEnds ends,
                                   SparseCholesky::Mode mode)
    : n_(num_nodes), b_(block), ends_(std::move(ends)) {
  if (b_ < 1) throw PoseGraphError("block size must be >= 1");
  for (const auto& [i, k] : ends_)
    if (i >= n_ || k >= n_ || i == k) throw PoseGraphError("edge with invalid end nodes");
  blocks_.assign(ends_.size() * b_ * b_, 0.0);
  if (n_ < 2) return;
  // Reduced node r = node − 1. Column block q holds rows of the neighbours p < q, then q.
  // The neighbour lists are one counting-sorted array (no per-node allocation): pattern
  // construction is a per-step cost of the replay on both paths.
  const std::size_t nr = n_ - 1;
  std::vector<int> start(nr + 1, 0);
  for (const auto& [i, k] : ends_)
    if (i != 0 && k != 0) ++start[std::max(i, k)];  // column q = max − 1, counted at q + 1
  for (std::size_t q = 0; q < nr; ++q) start[q + 1] += start[q];
  std::vector<int> lower(static_cast<std::size_t>(start[nr]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& [i, k] : ends_)
      if (i != 0 && k != 0)
        lower[static_cast<std::size_t>(fill[std::max(i, k) - 1]++)] =
            static_cast<int>(std::min(i, k)) - 1;
  }
  // Sort and deduplicate each column's neighbours in place; count[q] = distinct neighbours.
  std::vector<int> count(nr, 0);
  for (std::size_t q = 0; q < nr; ++q) {
    const auto first = lower.begin() + start[q], last = lower.begin() + start[q + 1];
    std::sort(first, last);
    count[q] = static_cast<int>(std::unique(first, last) - first);
  }
  const std::size_t dim = nr * b_;
  col_ptr_.assign(dim + 1, 0);
  for (std::size_t q = 0; q < nr; ++q)
    for (int c = 0; c < b_; ++c) {
      const std::size_t col = q * b_ + c;
      col_ptr_[col + 1] = col_ptr_[col] + count[q] * b_ + c + 1;
    }
  row_idx_.resize(col_ptr_.back());
  for (std::size_t q = 0; q < nr; ++q)
    for (int c = 0; c < b_; ++c) {
      int pos = col_ptr_[q * b_ + c];
      for (int l = start[q]; l < start[q] + count[q]; ++l)
        for (int r = 0; r < b_; ++r) row_idx_[pos++] = lower[static_cast<std::size_t>(l)] * b_ + r;
      for (int r = 0; r <= c; ++r) row_idx_[pos++] = static_cast<int>(q) * b_ + r;
    }
  edge_offdiag_rank_.assign(ends_.size(), -1);
  for (std::size_t j = 0; j < ends_.size(); ++j) {
    const auto [i, k] = ends_[j];
    if (i == 0 || k == 0) continue;
    const int p = static_cast<int>(std::min(i, k)) - 1;
    const std::size_t q = std::max(i, k) - 1;
    const auto first = lower.begin() + start[q];
    edge_offdiag_rank_[j] =
        static_cast<int>(std::lower_bound(first, first + count[q], p) - first);
  }
  values_.assign(row_idx_.size(), 0.0);
  mode_ = mode;
}

void BlockGraphMatrix::setBlocks(const std::vector<Eigen::MatrixXd>& blocks) {
  if (blocks.size() != ends_.size()) throw PoseGraphError("one block per edge is required");
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    if (blocks[j].rows() != b_ || blocks[j].cols() != b_)
      throw PoseGraphError("edge block has the wrong size");
    std::copy(blocks[j].data(), blocks[j].data() + bb, blocks_.begin() + j * bb);
  }
}

void BlockGraphMatrix::setWeights(const std::vector<double>& weights) {
  if (b_ != 1 || weights.size() != ends_.size())
    throw PoseGraphError("scalar weights need block size 1 and one weight per edge");
  std::copy(weights.begin(), weights.end(), blocks_.begin());
}

double BlockGraphMatrix::trace() const {
  double t = 0.0;
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  for (std::size_t j = 0; j < ends_.size(); ++j)
    for (int d = 0; d < b_; ++d) t += 2.0 * blocks_[j * bb + d * b_ + d];
  return t;
}

std::tuple<std::size_t, std::size_t, int> BlockGraphMatrix::heaviestEntry() const {
  std::tuple<std::size_t, std::size_t, int> best{0, 1, 0};
  double top = -std::numeric_limits<double>::infinity();
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  for (std::size_t j = 0; j < ends_.size(); ++j)
    for (int d = 0; d < b_; ++d)
      if (blocks_[j * bb + d * b_ + d] > top) {
        top = blocks_[j * bb + d * b_ + d];
        best = {ends_[j].first, ends_[j].second, d};
      }
  return best;
}

void BlockGraphMatrix::setNodeOrdering(std::vector<int> order) {
  const std::size_t nr = n_ < 2 ? 0 : n_ - 1;
  std::vector<char> seen(nr, 0);
  if (order.size() != nr) throw PoseGraphError("node ordering: one entry per reduced node");
  for (int q : order) {
    if (q < 0 || static_cast<std::size_t>(q) >= nr || seen[static_cast<std::size_t>(q)])
      throw PoseGraphError("node ordering is not a permutation of the reduced nodes");
    seen[static_cast<std::size_t>(q)] = 1;
  }
  permutation_.resize(nr * b_);
  for (std::size_t k = 0; k < nr; ++k)
    for (int c = 0; c < b_; ++c) permutation_[k * b_ + c] = order[k] * b_ + c;
  chol_.reset();  // the next factorize() analyses with it
}

std::vector<int> BlockGraphMatrix::nodeOrdering() const {
  if (!chol_) return {};
  std::vector<int> order;
  order.reserve(n_ - 1);
  std::vector<char> seen(n_ - 1, 0);
  for (int row : chol_->permutation()) {
    const int q = row / b_;
    if (!seen[static_cast<std::size_t>(q)]) {
      seen[static_cast<std::size_t>(q)] = 1;
      order.push_back(q);
    }
  }
  return order;
}

bool BlockGraphMatrix::factorize() {
  if (n_ < 2 || mode_ == SparseCholesky::Mode::kNone) return false;
  if (!chol_) {  // symbolic analysis on first use, then reused by every factorisation
    chol_ = std::make_unique<SparseCholesky>(static_cast<int>(reducedDim()), col_ptr_, row_idx_,
                                             mode_, permutation_.empty() ? nullptr : &permutation_);
    rhs_.resize(reducedDim());
  }
  std::fill(values_.begin(), values_.end(), 0.0);
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  for (std::size_t j = 0; j < ends_.size(); ++j) {
    const double* w = &blocks_[j * bb];
    const auto [i, k] = ends_[j];
    for (std::size_t node : {i, k}) {
      if (node == 0) continue;
      const std::size_t q = node - 1;
      for (int c = 0; c < b_; ++c) {
        // The diagonal block sits at the end of each column: rows q·b .. q·b + c.
        const int end = col_ptr_[q * b_ + c + 1];
        for (int r = 0; r <= c; ++r) values_[end - (c + 1) + r] += w[c * b_ + r];
      }
    }
    const int rank = edge_offdiag_rank_[j];
    if (rank < 0) continue;
    const std::size_t q = std::max(i, k) - 1;
    for (int c = 0; c < b_; ++c) {
      const int start = col_ptr_[q * b_ + c] + rank * b_;
      for (int r = 0; r < b_; ++r) values_[start + r] -= w[c * b_ + r];
    }
  }
  return chol_->factorize(values_);
}

double BlockGraphMatrix::logDetReduced() const {
  return factorized() ? chol_->logDeterminant() : std::numeric_limits<double>::quiet_NaN();
}

double BlockGraphMatrix::logPseudoDet() const {
  return b_ * std::log(static_cast<double>(n_)) + logDetReduced();
}

void BlockGraphMatrix::solveReduced(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!factorized()) throw PoseGraphError("solveReduced needs a factorised matrix");
  if (b.size() != reducedDim()) throw PoseGraphError("solveReduced: wrong right-hand side size");
  x.resize(reducedDim());
  chol_->solve(b.data(), x.data());
}

std::vector<std::pair<int, double>> BlockGraphMatrix::unitForwardSolve(Eigen::Index reduced_index) {
  if (!factorized()) throw PoseGraphError("unitForwardSolve needs a factorised matrix");
  return chol_->unitForwardSolve(static_cast<int>(reduced_index));
}

double BlockGraphMatrix::pseudoInverseTrace() {
  if (!factorized()) return std::numeric_limits<double>::quiet_NaN();
  double t = chol_->inverseTrace();
  Eigen::VectorXd u(reducedDim());
  for (int c = 0; c < b_; ++c) {
    u.setZero();
    for (std::size_t q = 0; q + 1 < n_; ++q) u[static_cast<Eigen::Index>(q) * b_ + c] = 1.0;
    t -= chol_->inverseQuadraticForm(u.data()) / static_cast<double>(n_);
  }
  return t;
}

void BlockGraphMatrix::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.setZero(fullDim());
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  if (b_ == 1) {
    for (std::size_t j = 0; j < ends_.size(); ++j) {
      const auto [i, k] = ends_[j];
      const double d = blocks_[j] * (x[i] - x[k]);
      y[i] += d;
      y[k] -= d;
    }
    return;
  }
  Eigen::VectorXd d(b_);
  for (std::size_t j = 0; j < ends_.size(); ++j) {
    const auto [i, k] = ends_[j];
    Eigen::Map<const Eigen::MatrixXd> w(&blocks_[j * bb], b_, b_);
    d.noalias() = w * (x.segment(i * b_, b_) - x.segment(k * b_, b_));
    y.segment(i * b_, b_) += d;
    y.segment(k * b_, b_) -= d;
  }
}

void BlockGraphMatrix::project(Eigen::VectorXd& x) const {
  for (int c = 0; c < b_; ++c) {
    double mean = 0.0;
    for (std::size_t i = 0; i < n_; ++i) mean += x[i * b_ + c];
    mean /= static_cast<double>(n_);
    for (std::size_t i = 0; i < n_; ++i) x[i * b_ + c] -= mean;
  }
}

void BlockGraphMatrix::multiplyPseudoInverse(const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  // y = P G P x with G = M_r⁻¹ padded at node 0: (P x) restricted to the reduced rows is the
  // tail of x minus the per-component means, so no full-size temporary is needed.
  const Eigen::Index nb = fullDim();
  for (int c = 0; c < b_; ++c) {
    double mean = 0.0;
    for (Eigen::Index k = c; k < nb; k += b_) mean += x[k];
    mean /= static_cast<double>(n_);
    for (Eigen::Index k = b_ + c; k < nb; k += b_) rhs_[k - b_] = x[k] - mean;
  }
  y.resize(nb);
  y.head(b_).setZero();
  chol_->solve(rhs_.data(), y.data() + b_);
  project(y);
}

Eigen::MatrixXd BlockGraphMatrix::dense() const {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(fullDim(), fullDim());
  const std::size_t bb = static_cast<std::size_t>(b_) * b_;
  for (std::size_t j = 0; j < ends_.size(); ++j) {
    const auto [i, k] = ends_[j];
    Eigen::Map<const Eigen::MatrixXd> w(&blocks_[j * bb], b_, b_);
    const Eigen::Index a = static_cast<Eigen::Index>(i) * b_, c = static_cast<Eigen::Index>(k) * b_;
    m.block(a, a, b_, b_) += w;
    m.block(c, c, b_, b_) += w;
    m.block(a, c, b_, b_) -= w;
    m.block(c, a, b_, b_) -= w;
  }
  return m;
}

}  // namespace dsgx::spectral
