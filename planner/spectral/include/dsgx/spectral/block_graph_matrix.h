#pragma once
// M = Σ_j E_j ⊗ W_j over a graph of n nodes with b×b symmetric edge blocks W_j (thesis eq. 4.22):
// the full FIM Y when W_j = Φ_j (b = ℓ), the weighted Laplacian L_γ when W_j = γ_j (b = 1).
//
// M is singular: its null space is {1 ⊗ v} (b-dimensional for a connected graph). Criteria
// use its pseudo-spectrum (the nonzero eigenvalues); numerically M is anchored at node 0:
//   M_r  = M without node 0's block row and column (SPD when the graph is connected),
//   pdet(M) = nᵇ · det(M_r),
//   M⁺   = P G P with G = M_r⁻¹ padded with zeros at node 0 and P = I − (1/n) 1 1ᵀ ⊗ I_b.
// The same anchor is used for Y and L_γ. The sparsity pattern (and CHOLMOD's symbolic
// analysis of M_r) is built once per graph; any number of weight sets can then be factorised.
#include <cstddef>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/sparse_cholesky.h"

namespace dsgx::spectral {

using EdgeEnds = std::vector<std::pair<std::size_t, std::size_t>>;

class BlockGraphMatrix {
 public:
  BlockGraphMatrix(std::size_t num_nodes, int block, EdgeEnds ends,
                   SparseCholesky::Mode mode = SparseCholesky::Mode::kAuto);

  std::size_t numNodes() const { return n_; }
  int block() const { return b_; }
  std::size_t numEdges() const { return ends_.size(); }
  Eigen::Index fullDim() const { return static_cast<Eigen::Index>(n_) * b_; }
  Eigen::Index reducedDim() const { return fullDim() - b_; }

  // Edge blocks: b×b each (setBlocks) or scalars when b == 1 (setWeights).
  void setBlocks(const std::vector<Eigen::MatrixXd>& blocks);
  void setWeights(const std::vector<double>& weights);
  // Σ_j 2 trace(W_j) = trace(M).
  double trace() const;
  // (i, k, c): the edge and diagonal component with the largest W_j(c, c).
  std::tuple<std::size_t, std::size_t, int> heaviestEntry() const;

  const EdgeEnds& ends() const { return ends_; }

  // Fill-reducing ordering of the reduced nodes (a permutation of 0..n−2 in elimination order)
  // for the symbolic analysis of the first factorize(), expanded block-wise (node q's b rows
  // consecutively); without one CHOLMOD orders M_r itself. Throws if not a permutation.
  void setNodeOrdering(std::vector<int> order);
  // After the analysis: the node ordering in use (block rows collapsed to their node, first
  // occurrence), nnz(L) of the analysis and nnz of M_r's upper triangle.
  std::vector<int> nodeOrdering() const;
  bool hasGivenOrdering() const { return !permutation_.empty(); }
  double analysisFactorNonZeros() const { return chol_ ? chol_->analysisFactorNonZeros() : 0.0; }
  std::size_t reducedNonZeros() const { return row_idx_.size(); }

  // Factorises M_r; false when it is not positive definite (disconnected graph, bad blocks).
  bool factorize();
  bool factorized() const { return chol_ && chol_->factorized(); }
  double logDetReduced() const;  // log det M_r
  double logPseudoDet() const;   // b log n + log det M_r
  // x = M_r⁻¹ b (both reducedDim()); needs factorize().
  void solveReduced(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  // z = L⁻¹ P e_r of the factor of M_r (reduced index r), sparse; needs Mode::kSimplicial.
  std::vector<std::pair<int, double>> unitForwardSolve(Eigen::Index reduced_index);
  // trace(M⁺) = trace(M_r⁻¹) − (1/n) Σ_c (1⊗e_c)ᵀ G (1⊗e_c); exact (block solves).
  double pseudoInverseTrace();

  // y = M x (full, n·b), straight from the edge blocks.
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  // y = M⁺ x (full, n·b); needs factorize().
  void multiplyPseudoInverse(const Eigen::VectorXd& x, Eigen::VectorXd& y);
  // x − its per-component mean over nodes (the projector P).
  void project(Eigen::VectorXd& x) const;

  // Dense full M (for the dense baseline and tests).
  Eigen::MatrixXd dense() const;

 private:
  std::size_t n_;
  int b_;
  EdgeEnds ends_;
  std::vector<double> blocks_;      // b×b per edge, column-major
  std::vector<int> col_ptr_, row_idx_;
  std::vector<int> edge_offdiag_rank_;  // per edge: rank of the lower node in the upper's column
  std::vector<double> values_;
  SparseCholesky::Mode mode_ = SparseCholesky::Mode::kAuto;
  std::unique_ptr<SparseCholesky> chol_;  // created (symbolic analysis) by the first factorize()
  std::vector<int> permutation_;          // scalar ordering for the analysis (empty: CHOLMOD's)
  Eigen::VectorXd rhs_;  // reduced right-hand side of multiplyPseudoInverse
};

}  // namespace dsgx::spectral
