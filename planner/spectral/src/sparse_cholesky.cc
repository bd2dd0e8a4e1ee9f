#include "dsgx/spectral/sparse_cholesky.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_sparse* a = nullptr;
  cholmod_factor* factor = nullptr;
  cholmod_dense* b = nullptr;  // n×1 right-hand side, reused
  cholmod_dense* x = nullptr;  // solution, reused by cholmod_solve2
  cholmod_dense* y = nullptr;  // workspace of cholmod_solve2
  cholmod_dense* e = nullptr;  // workspace of cholmod_solve2
};

SparseCholesky::SparseCholesky(int n, std::vector<int> col_ptr, std::vector<int> row_idx,
                               Mode mode, const std::vector<int>* permutation)
    : impl_(std::make_unique<Impl>()), n_(n), col_ptr_(std::move(col_ptr)),
      row_idx_(std::move(row_idx)) {
  cholmod_common& c = impl_->common;
  cholmod_start(&c);
  c.print = 0;
  c.final_ll = 1;  // keep L Lᵀ (not L D Lᵀ) so that log-det and forward solves are uniform
  c.supernodal = mode == Mode::kSupernodal  ? CHOLMOD_SUPERNODAL
                 : mode == Mode::kSimplicial ? CHOLMOD_SIMPLICIAL
                                             : CHOLMOD_AUTO;
  if (n_ <= 0) return;
  impl_->a = cholmod_allocate_sparse(n_, n_, row_idx_.size(), 1, 1, 1, CHOLMOD_REAL, &c);
  std::memcpy(impl_->a->p, col_ptr_.data(), sizeof(int) * col_ptr_.size());
  std::memcpy(impl_->a->i, row_idx_.data(), sizeof(int) * row_idx_.size());
  std::fill_n(static_cast<double*>(impl_->a->x), row_idx_.size(), 0.0);
  if (permutation) {
    if (permutation->size() != static_cast<std::size_t>(n_))
      throw PoseGraphError("SparseCholesky: the permutation must have one entry per row");
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 1;
    impl_->factor =
        cholmod_analyze_p(impl_->a, const_cast<int*>(permutation->data()), nullptr, 0, &c);
  } else {
    impl_->factor = cholmod_analyze(impl_->a, &c);
  }
  if (!impl_->factor) throw PoseGraphError("CHOLMOD symbolic analysis failed");
  analysis_lnz_ = c.lnz;
  impl_->b = cholmod_zeros(n_, 1, CHOLMOD_REAL, &c);
}

SparseCholesky::~SparseCholesky() {
  cholmod_common& c = impl_->common;
  for (cholmod_dense** d : {&impl_->b, &impl_->x, &impl_->y, &impl_->e})
    if (*d) cholmod_free_dense(d, &c);
  if (impl_->factor) cholmod_free_factor(&impl_->factor, &c);
  if (impl_->a) cholmod_free_sparse(&impl_->a, &c);
  cholmod_finish(&c);
}

bool SparseCholesky::factorize(const std::vector<double>& values) {
  ok_ = false;
  if (n_ <= 0) return false;
  std::memcpy(impl_->a->x, values.data(), sizeof(double) * row_idx_.size());
  cholmod_common& c = impl_->common;
  const int status = cholmod_factorize(impl_->a, impl_->factor, &c);
  ok_ = status != 0 && c.status == CHOLMOD_OK &&
        impl_->factor->minor == static_cast<std::size_t>(n_);
  pivot_of_.clear();
  return ok_;
}

double SparseCholesky::logDeterminant() const {
  if (!ok_) return std::numeric_limits<double>::quiet_NaN();
  const cholmod_factor* f = impl_->factor;
  const double* x = static_cast<const double*>(f->x);
  double sum = 0.0;
  if (f->is_super) {
    const int* super = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    const int* px = static_cast<const int*>(f->px);
    for (std::size_t s = 0; s < f->nsuper; ++s) {
      const int cols = super[s + 1] - super[s];
      const int rows = pi[s + 1] - pi[s];
      for (int j = 0; j < cols; ++j) sum += std::log(x[px[s] + j * rows + j]);
    }
  } else {
    const int* p = static_cast<const int*>(f->p);
    for (int j = 0; j < n_; ++j) sum += std::log(x[p[j]]);
  }
  return 2.0 * sum;
}

void SparseCholesky::solve(const double* b, double* xOut) {
  cholmod_common& c = impl_->common;
  std::memcpy(impl_->b->x, b, sizeof(double) * n_);
  cholmod_solve2(CHOLMOD_A, impl_->factor, impl_->b, nullptr, &impl_->x, nullptr, &impl_->y,
                 &impl_->e, &c);
  std::memcpy(xOut, impl_->x->x, sizeof(double) * n_);
}

double SparseCholesky::inverseTrace(int block_columns) {
  if (!ok_) return std::numeric_limits<double>::quiet_NaN();
  cholmod_common& c = impl_->common;
  const int k = std::max(1, std::min(block_columns, n_));
  cholmod_dense* rhs = cholmod_zeros(n_, k, CHOLMOD_REAL, &c);
  double total = 0.0;
  for (int first = 0; first < n_; first += k) {
    const int cols = std::min(k, n_ - first);
    rhs->ncol = cols;
    rhs->nzmax = static_cast<std::size_t>(n_) * cols;
    double* r = static_cast<double*>(rhs->x);
    std::fill_n(r, static_cast<std::size_t>(n_) * cols, 0.0);
    for (int j = 0; j < cols; ++j) r[static_cast<std::size_t>(j) * n_ + first + j] = 1.0;
    cholmod_dense* sol = cholmod_solve(CHOLMOD_L, impl_->factor, rhs, &c);
    const double* s = static_cast<const double*>(sol->x);
    for (std::size_t i = 0; i < static_cast<std::size_t>(n_) * cols; ++i) total += s[i] * s[i];
    cholmod_free_dense(&sol, &c);
  }
  rhs->ncol = k;
  rhs->nzmax = static_cast<std::size_t>(n_) * k;
  cholmod_free_dense(&rhs, &c);
  return total;
}

double SparseCholesky::inverseQuadraticForm(const double* u) {
  cholmod_common& c = impl_->common;
  std::memcpy(impl_->b->x, u, sizeof(double) * n_);
  cholmod_dense* pu = cholmod_solve(CHOLMOD_P, impl_->factor, impl_->b, &c);
  cholmod_dense* lu = cholmod_solve(CHOLMOD_L, impl_->factor, pu, &c);
  const double* s = static_cast<const double*>(lu->x);
  double total = 0.0;
  for (int i = 0; i < n_; ++i) total += s[i] * s[i];
  cholmod_free_dense(&pu, &c);
  cholmod_free_dense(&lu, &c);
  return total;
}

std::size_t SparseCholesky::factorNonZeros() const {
  if (!impl_->factor) return 0;
  const cholmod_factor* f = impl_->factor;
  return f->is_super ? f->xsize : f->nzmax;
}

std::vector<int> SparseCholesky::permutation() const {
  std::vector<int> perm(static_cast<std::size_t>(std::max(n_, 0)));
  const int* p = impl_->factor ? static_cast<const int*>(impl_->factor->Perm) : nullptr;
  for (int k = 0; k < n_; ++k) perm[static_cast<std::size_t>(k)] = p ? p[k] : k;
  return perm;
}

std::vector<std::pair<int, double>> SparseCholesky::unitForwardSolve(int k) {
  const cholmod_factor* f = impl_->factor;
  if (!ok_ || f->is_super || !f->is_ll)
    throw PoseGraphError("unitForwardSolve needs a simplicial LL' factor");
  if (k < 0 || k >= n_) throw PoseGraphError("unitForwardSolve: index out of range");
  const int* perm = static_cast<const int*>(f->Perm);
  if (pivot_of_.empty()) {
    pivot_of_.resize(n_);
    for (int j = 0; j < n_; ++j) pivot_of_[perm ? perm[j] : j] = j;
  }
  const int* p = static_cast<const int*>(f->p);
  const int* nz = static_cast<const int*>(f->nz);
  const int* ri = static_cast<const int*>(f->i);
  const double* lx = static_cast<const double*>(f->x);
  // Column-oriented forward substitution along the path j → parent(j) → ... (the diagonal is
  // the first entry of each simplicial column; parent = smallest off-diagonal row). Every row
  // a column updates is an ancestor, i.e. on the path; work_ is zero again on return.
  if (work_.size() != static_cast<std::size_t>(n_)) work_.assign(n_, 0.0);
  std::vector<std::pair<int, double>> z;
  int j = pivot_of_[k];
  work_[j] = 1.0;
  while (j >= 0) {
    const double zj = work_[j] / lx[p[j]];
    work_[j] = 0.0;
    z.emplace_back(j, zj);
    int parent = -1;
    for (int q = p[j] + 1; q < p[j] + nz[j]; ++q) {
      work_[ri[q]] -= lx[q] * zj;
      if (parent < 0 || ri[q] < parent) parent = ri[q];
    }
    j = parent;
  }
  return z;
}

}  // namespace dsgx::spectral
