#pragma once
// Symmetric Lanczos with full reorthogonalisation, for one extreme eigenvalue of a large sparse
// operator (Spectra is not packaged in Debian 12). Every new Lanczos vector is orthogonalised
// twice against all previous ones (classical Gram–Schmidt, "twice is enough"), so Ritz values
// do not duplicate; the Krylov basis is kept in memory (n × iterations doubles).
// Smallest eigenvalues are obtained by the caller through an inverse operator (shift-invert
// with a Cholesky factor), which converges far faster than Lanczos on the operator itself.
#include <cstdint>
#include <functional>

#include <Eigen/Core>

namespace dsgx::spectral {

// y = A x for a symmetric A; y has the size of x and is preallocated.
using LinearOperator = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& y)>;

struct LanczosConfig {
  int max_iterations = 400;        // Krylov dimension cap (also capped by n)
  double relative_tolerance = 1e-8;  // stop when ‖A u − θ u‖ ≤ tol·|θ| (eigenvalue error ≲ tol²·θ²/gap)
  std::uint64_t seed = 0x5eed5eedULL;  // start vector when none is given
  void validate() const;  // throws PoseGraphError on a bad value
};

enum class EigenTarget { kLargest, kSmallest };

struct LanczosResult {
  double value = 0.0;  // the target eigenvalue estimate
  int iterations = 0;
  bool converged = false;
  double residual = 0.0;  // ‖A u − θ u‖ of the returned Ritz pair
};

// `start` (optional) must lie in the subspace of interest (e.g. orthogonal to a known null
// space when the operator maps into that subspace). `ritz_vector` (optional) receives the unit
// Ritz vector of the returned value (basis × tridiagonal eigenvector: O(n·iterations)), e.g. to
// warm-start the solve of a slightly changed operator.
LanczosResult lanczos(const LinearOperator& op, Eigen::Index n, EigenTarget target,
                      const LanczosConfig& config = {}, const Eigen::VectorXd* start = nullptr,
                      Eigen::VectorXd* ritz_vector = nullptr);

}  // namespace dsgx::spectral
