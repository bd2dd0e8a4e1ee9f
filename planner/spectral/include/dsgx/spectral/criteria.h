#pragma once
// Kiefer's optimality criteria (thesis eq. 3.18–3.24) of an information matrix M, i.e. of
// ‖M‖_p = ((1/N) Σ λ_kᵖ)^{1/p}, with the normalisation of the proof of eq. 4.27:
//
//   the eigenvalues λ_k are the pseudo-spectrum of M (its nonzero eigenvalues: (n−1)·b of them
//   for a connected graph of n nodes with b×b blocks), and the divisor is N = n·b,
//
// so that with Y = L ⊗ Φ̄ (constant world-frame Φ̄) every identity of eq. 4.27–4.32 holds
// exactly: ‖Y‖_p = ‖L‖_p ‖Φ̄‖_p (p ≠ 0), D(Y) = D(L) D(Φ̄)^{1−1/n}, T(L) = 2m/n = d̄,
// D(L) = (n t(G))^{1/n}, A(L) = n²/K(G), E(L) = α(G) = μ₂. For a single ℓ×ℓ matrix (an edge's Φ)
// the spectrum is the whole spectrum and N = ℓ.
//
//   T = (1/N) Σ λ      D = exp((1/N) Σ log λ)      A = ((1/N) Σ λ⁻¹)⁻¹
//   E = min λ          Ẽ = max λ
#include <limits>

#include <Eigen/Core>

#include "dsgx/spectral/block_graph_matrix.h"
#include "dsgx/spectral/lanczos.h"

namespace dsgx::spectral {

inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

struct Criteria {
  double t = kNotComputed;        // T-opt (p = 1)
  double d = kNotComputed;        // D-opt (p = 0)
  double a = kNotComputed;        // A-opt (p = −1)
  double e = kNotComputed;        // E-opt (p = −∞, smallest)
  double e_tilde = kNotComputed;  // Ẽ-opt (p = +∞, largest)
};

// Criteria of a list of positive eigenvalues with divisor N (see above).
Criteria criteriaFromEigenvalues(const Eigen::VectorXd& eigenvalues, double divisor);
// Criteria of a small SPD matrix (all eigenvalues, N = rows).
Criteria matrixCriteria(const Eigen::MatrixXd& m);

struct SpectralConfig {
  LanczosConfig lanczos;
  bool compute_a_opt = true;  // exact trace(M⁺) by block solves: ~(n·b) solves, slow on big Y
  void validate() const;
};

// Warm start of the E and Ẽ Lanczos runs of a growing graph (a replay, an exploring robot's
// keyframe graph: one node per step). Each vector is the previous evaluation's unit Ritz vector
// (full dimension n_prev·b, nodes 0..n_prev−1 of the same numbering); the next solve pads it for
// the new nodes with the mean of their earlier neighbours' entries, applies P, adds a small
// deterministic random part (no direction may be missing from the Krylov space) and, for Ẽ, the
// dipole across the heaviest entry when that entry is on a new edge (a heavy new edge moves the
// top eigenvector there). The convergence test is unchanged, so warm and cold solves agree to
// the Lanczos tolerance (tested). Empty vectors = cold start; every solve stores its vector.
struct EigenWarmStart {
  Eigen::VectorXd e;        // eigenvector of λmax(M⁺) (E-opt)
  Eigen::VectorXd e_tilde;  // eigenvector of λmax(M) (Ẽ-opt)
};

// Individual criteria of M = Σ E_j ⊗ W_j (blocks already set). The factor-based ones
// factorise M_r first (reusing the symbolic analysis); NaN if M_r is not positive definite.
// `warm` (optional): see EigenWarmStart (in/out).
double tOpt(const BlockGraphMatrix& m);
double dOpt(BlockGraphMatrix& m);
double aOpt(BlockGraphMatrix& m);
double eOpt(BlockGraphMatrix& m, const LanczosConfig& config,  // 1 / λmax(M⁺)
            Eigen::VectorXd* warm = nullptr);
double eTildeOpt(const BlockGraphMatrix& m, const LanczosConfig& config,  // λmax(M)
                 Eigen::VectorXd* warm = nullptr);
// Every criterion with one factorisation.
Criteria sparseCriteria(BlockGraphMatrix& m, const SpectralConfig& config = {},
                        EigenWarmStart* warm = nullptr);
// Dense baseline: all eigenvalues of the dense M restricted to range(P) (Householder basis of
// 1⊥ ⊗ I_b), Eigen's SelfAdjointEigenSolver, criteria from the eigenvalues.
Criteria denseCriteria(const BlockGraphMatrix& m);
// The pseudo-spectrum itself (ascending), for tests.
Eigen::VectorXd densePseudoSpectrum(const BlockGraphMatrix& m);

}  // namespace dsgx::spectral
