#include "dsgx/spectral/lanczos.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {
namespace {
constexpr double kDgks = 0.70710678118654752;  // 1/√2
}  // namespace

void LanczosConfig::validate() const {
  if (max_iterations < 1) throw PoseGraphError("lanczos.max_iterations must be >= 1");
  if (!(relative_tolerance > 0.0)) throw PoseGraphError("lanczos.relative_tolerance must be > 0");
}

LanczosResult lanczos(const LinearOperator& op, Eigen::Index n, EigenTarget target,
                      const LanczosConfig& config, const Eigen::VectorXd* start,
                      Eigen::VectorXd* ritz_vector) {
  config.validate();
  LanczosResult result;
  if (n <= 0) return result;
  const Eigen::Index kMax = std::min<Eigen::Index>(config.max_iterations, n);
  // The basis grows on demand (most solves converge in a few dozen iterations).
  Eigen::MatrixXd basis(n, std::min<Eigen::Index>(kMax, 32));
  Eigen::VectorXd alpha(kMax), beta(kMax);
  Eigen::VectorXd v;
  if (start) {
    v = *start;
  } else {
    std::mt19937_64 rng(config.seed);
    std::normal_distribution<double> normal;
    v.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = normal(rng);
  }
  double norm = v.norm();
  if (!(norm > 0.0)) return result;
  basis.col(0) = v / norm;
  Eigen::VectorXd w(n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri;
  auto next = [&](Eigen::Index col) {
    if (col >= basis.cols())
      basis.conservativeResize(Eigen::NoChange, std::min<Eigen::Index>(kMax, 2 * basis.cols()));
    basis.col(col) = w / beta[col - 1];
  };
  for (Eigen::Index k = 0; k < kMax; ++k) {
    op(basis.col(k), w);
    // Three-term recurrence, then full reorthogonalisation against the whole basis: one
    // projection, repeated only when it removed more than 1 − 1/√2 of w (the DGKS "twice is
    // enough" test), which after the recurrence is rare. The diagonal entry v_kᵀ A v_k
    // accumulates every pass's component along v_k.
    if (k > 0) w.noalias() -= beta[k - 1] * basis.col(k - 1);
    alpha[k] = basis.col(k).dot(w);
    w.noalias() -= alpha[k] * basis.col(k);
    for (int pass = 0; pass < 2; ++pass) {
      const double before = w.norm();
      const Eigen::VectorXd h = basis.leftCols(k + 1).transpose() * w;
      w.noalias() -= basis.leftCols(k + 1) * h;
      alpha[k] += h[k];
      if (w.norm() > kDgks * before) break;
    }
    beta[k] = w.norm();
    const Eigen::Index m = k + 1;
    // Ritz values are checked every iteration early on, then every ~m/8 iterations.
    const bool last = m == kMax || m == n;
    if (!last && beta[k] > 0.0 && m > 16 && m % std::max<Eigen::Index>(1, m / 8) != 0) {
      next(k + 1);
      continue;
    }
    Eigen::VectorXd diag = alpha.head(m);
    Eigen::VectorXd sub = beta.head(std::max<Eigen::Index>(m - 1, 0));
    tri.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
    const Eigen::Index idx = target == EigenTarget::kLargest ? m - 1 : 0;
    const double theta = tri.eigenvalues()[idx];
    const double residual = std::abs(beta[k] * tri.eigenvectors()(m - 1, idx));
    result.value = theta;
    result.iterations = static_cast<int>(m);
    result.residual = residual;
    const bool invariant = beta[k] <= 1e-14 * std::max(std::abs(alpha[k]), std::abs(theta));
    const bool done = residual <= config.relative_tolerance * std::abs(theta) || invariant || m == n;
    if (ritz_vector && (done || m == kMax)) {
      ritz_vector->noalias() = basis.leftCols(m) * tri.eigenvectors().col(idx);
      ritz_vector->normalize();
    }
    if (done) {
      result.converged = true;
      break;
    }
    if (k + 1 < kMax) next(k + 1);
  }
  return result;
}

}  // namespace dsgx::spectral
