#include "dsgx/spectral/laplacian.h"

#include <Eigen/Eigenvalues>

namespace dsgx::spectral {

void EdgeWeights::append(const Eigen::MatrixXd& phi) {
  const Criteria c = matrixCriteria(phi);
  t.push_back(c.t);
  d.push_back(c.d);
  a.push_back(c.a);
  e.push_back(c.e);
  e_tilde.push_back(c.e_tilde);
}

EdgeWeights EdgeWeights::fromInformation(const std::vector<Eigen::MatrixXd>& phi) {
  EdgeWeights w;
  for (const Eigen::MatrixXd& p : phi) w.append(p);
  return w;
}

LaplacianEstimator::LaplacianEstimator(std::size_t num_nodes, EdgeEnds ends,
                                       const LanczosConfig& lanczos)
    : laplacian_(num_nodes, 1, std::move(ends), SparseCholesky::Mode::kAuto), lanczos_(lanczos) {}

Criteria LaplacianEstimator::estimate(const EdgeWeights& w, EigenWarmStart* warm) {
  Criteria c;
  if (laplacian_.numNodes() < 2) return c;
  laplacian_.setWeights(w.t);
  c.t = tOpt(laplacian_);
  laplacian_.setWeights(w.e_tilde);
  c.e_tilde = eTildeOpt(laplacian_, lanczos_, warm ? &warm->e_tilde : nullptr);
  laplacian_.setWeights(w.d);
  c.d = dOpt(laplacian_);
  laplacian_.setWeights(w.e);
  c.e = eOpt(laplacian_, lanczos_, warm ? &warm->e : nullptr);
  return c;
}

Criteria LaplacianEstimator::allCriteria(const std::vector<double>& weights) {
  laplacian_.setWeights(weights);
  SpectralConfig config;
  config.lanczos = lanczos_;
  return sparseCriteria(laplacian_, config);
}

}  // namespace dsgx::spectral
