#pragma once
// Weighted-Laplacian estimates of the FIM criteria (thesis eq. 4.33–4.39). Each criterion p is
// estimated on L_γ with γ_j = ‖Φ_j‖_p of the same world-frame Φ_j used in Y (eq. 4.34):
//   T: T(L_γ) = 2 Σγ / n = d̄ γ̄ (4.36, equal to T(Y))
//   D: exp((log n + log det L_γ,r) / n) = (n t(G_γ))^{1/n} (4.37, 4.39)
//   E: α(G_γ) = μ₂(L_γ), by Lanczos on L_γ⁺ (shift-invert on the factor of L_γ,r) (4.38)
//   Ẽ: μ_max(L_γ), by Lanczos on L_γ (4.35)
// with the normalisation of criteria.h (pseudo-spectrum, divisor n; node 0 anchored as in Y).
// The pattern of L_γ,r and its CHOLMOD symbolic analysis are built once per graph and shared
// by the D and E factorisations. The bound of eq. 4.33 is allCriteria(γ = ‖Φ_j‖_∞).
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/block_graph_matrix.h"
#include "dsgx/spectral/criteria.h"

namespace dsgx::spectral {

// γ_j = ‖Φ_j‖_p for each criterion, from one eigen-decomposition of each Φ_j.
struct EdgeWeights {
  std::vector<double> t, d, a, e, e_tilde;
  static EdgeWeights fromInformation(const std::vector<Eigen::MatrixXd>& phi);
  void append(const Eigen::MatrixXd& phi);
};

class LaplacianEstimator {
 public:
  LaplacianEstimator(std::size_t num_nodes, EdgeEnds ends, const LanczosConfig& lanczos = {});
  // T, D, E, Ẽ each from its own weights (A is not estimated: thesis §4.4). `warm`
  // (optional, in/out): Lanczos warm start of a growing graph (criteria.h).
  Criteria estimate(const EdgeWeights& weights, EigenWarmStart* warm = nullptr);
  // Every criterion (A included) of one weighted Laplacian, e.g. the eq. 4.33 bound.
  Criteria allCriteria(const std::vector<double>& weights);
  BlockGraphMatrix& matrix() { return laplacian_; }

 private:
  BlockGraphMatrix laplacian_;
  LanczosConfig lanczos_;
};

}  // namespace dsgx::spectral
