#pragma once
// RAII wrapper of a CHOLMOD Cholesky factor A = Pᵀ L Lᵀ P of a sparse SPD matrix given by the
// upper triangle of a fixed pattern: analyse the pattern once, then factorise any number of
// value sets on it (the symbolic analysis and the fill-reducing ordering are reused).
#include <memory>
#include <utility>
#include <vector>

namespace dsgx::spectral {

class SparseCholesky {
 public:
  enum class Mode { kAuto, kSupernodal, kSimplicial, kNone };  // kNone: no factor (dense use)

  // Compressed-column upper triangle: col_ptr (n+1), row_idx (nnz), rows ascending per column.
  // `permutation` (optional, size n): a fill-reducing ordering to use as given (CHOLMOD_GIVEN,
  // then CHOLMOD's etree postorder); without it CHOLMOD orders (AMD, METIS if AMD fills badly).
  SparseCholesky(int n, std::vector<int> col_ptr, std::vector<int> row_idx, Mode mode,
                 const std::vector<int>* permutation = nullptr);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  int size() const { return n_; }
  std::size_t nonZeros() const { return row_idx_.size(); }
  // Numeric factorisation of `values` (nnz, aligned with row_idx); false if not positive
  // definite (the factor is then unusable).
  bool factorize(const std::vector<double>& values);
  bool factorized() const { return ok_; }
  // log det A = 2 Σ log diag(L).
  double logDeterminant() const;
  // x = A⁻¹ b (both of size n; x may not alias b).
  void solve(const double* b, double* x);
  // trace(A⁻¹) = ‖L⁻¹‖²_F, computed exactly by forward solves on blocks of identity columns.
  double inverseTrace(int block_columns = 64);
  // uᵀ A⁻¹ u = ‖L⁻¹ P u‖².
  double inverseQuadraticForm(const double* u);
  std::size_t factorNonZeros() const;
  // nnz(L) of the symbolic analysis (without supernodal padding), known before factorising.
  double analysisFactorNonZeros() const { return analysis_lnz_; }
  // The fill-reducing permutation in use: row perm[k] of A is pivot k.
  std::vector<int> permutation() const;
  // z = L⁻¹ P e_k for a unit right-hand side, pruned to the elimination-tree path of k's pivot
  // (the only entries that can be nonzero): (pivot position, value) pairs, ascending. Then
  // (A⁻¹)_{kl} = z_kᵀ z_l. Needs a simplicial factor (Mode::kSimplicial); throws otherwise.
  std::vector<std::pair<int, double>> unitForwardSolve(int k);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_;
  std::vector<int> col_ptr_, row_idx_;
  std::vector<int> pivot_of_;  // inverse fill-reducing permutation, built on first use
  std::vector<double> work_;   // dense scratch of unitForwardSolve, all zero between calls
  double analysis_lnz_ = 0.0;
  bool ok_ = false;
};

}  // namespace dsgx::spectral
