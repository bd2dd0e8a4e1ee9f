#include "dsgx/spectral/criteria.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

Criteria criteriaFromEigenvalues(const Eigen::VectorXd& ev, double divisor) {
  Criteria c;
  if (ev.size() == 0 || !(divisor > 0)) return c;
  c.t = ev.sum() / divisor;
  c.d = std::exp(ev.array().log().sum() / divisor);
  c.a = divisor / ev.array().inverse().sum();
  c.e = ev.minCoeff();
  c.e_tilde = ev.maxCoeff();
  return c;
}

Criteria matrixCriteria(const Eigen::MatrixXd& m) {
  // World-frame Φ_j = Adᵀ Φ̃ Ad can reach condition numbers ~1e13 (garage pivots ~1e9 times
  // the adjoint's |t|² terms), where eigenvalues below ε‖Φ‖ are lost or turn negative. The
  // Cholesky factor keeps relative accuracy: D from its log-diagonal, A from trace(Φ⁻¹), and
  // λ_min as 1/λ_max(Φ⁻¹); T and λ_max are well conditioned anyway.
  const double l = static_cast<double>(m.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m, Eigen::EigenvaluesOnly);
  Criteria c = criteriaFromEigenvalues(es.eigenvalues(), l);
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) return c;
  const Eigen::VectorXd diag = Eigen::MatrixXd(llt.matrixL()).diagonal();
  if (!(diag.minCoeff() > 0.0)) return c;
  const Eigen::MatrixXd inv = llt.solve(Eigen::MatrixXd::Identity(m.rows(), m.cols()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> esInv(0.5 * (inv + inv.transpose()),
                                                       Eigen::EigenvaluesOnly);
  c.t = m.trace() / l;
  c.d = std::exp(2.0 * diag.array().log().sum() / l);
  c.a = l / inv.trace();
  c.e = 1.0 / esInv.eigenvalues().maxCoeff();
  return c;
}

void SpectralConfig::validate() const { lanczos.validate(); }

namespace {
double divisor(const BlockGraphMatrix& m) {
  return static_cast<double>(m.numNodes()) * m.block();
}
}  // namespace

double tOpt(const BlockGraphMatrix& m) { return m.trace() / divisor(m); }

double dOpt(BlockGraphMatrix& m) {
  if (!m.factorize()) return kNotComputed;
  return std::exp(m.logPseudoDet() / divisor(m));
}

double aOpt(BlockGraphMatrix& m) {
  if (!m.factorize()) return kNotComputed;
  return divisor(m) / m.pseudoInverseTrace();
}

namespace {
Eigen::VectorXd randomStart(Eigen::Index n, std::uint64_t seed) {
  Eigen::VectorXd v(n);
  std::uint64_t s = seed;
  for (Eigen::Index i = 0; i < n; ++i) {  // splitmix64: deterministic, cheap
    s += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    v[i] = static_cast<double>(z ^ (z >> 31)) / 1.8446744073709552e19 - 0.5;
  }
  return v;
}

// Deterministic random part of a start vector, projected by P (it must lie in range(P) for the
// pseudo-inverse; for M itself the null space is harmless but wasted).
Eigen::VectorXd projectedRandom(const BlockGraphMatrix& m, std::uint64_t seed) {
  Eigen::VectorXd v = randomStart(m.fullDim(), seed);
  m.project(v);
  return v;
}

// Share of a warm start vector's norm given to the random part: small enough to keep the warm
// vector's head start (1e-2 cost Ẽ 1.7 more iterations per solve on MIT), large enough that
// Lanczos resolves any direction it missed (warm and cold agree to 1e-14 on all four datasets).
constexpr double kWarmRandomShare = 1e-5;

// The previous Ritz vector extended to m's nodes (see EigenWarmStart), unit norm, in range(P);
// empty when it does not fit (more previous nodes than now, wrong block size, degenerate).
Eigen::VectorXd paddedWarmStart(const BlockGraphMatrix& m, const Eigen::VectorXd& prev,
                                std::uint64_t seed) {
  const Eigen::Index b = m.block();
  if (prev.size() == 0 || prev.size() % b != 0 || prev.size() > m.fullDim()) return {};
  const std::size_t nPrev = static_cast<std::size_t>(prev.size() / b);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.fullDim());
  v.head(prev.size()) = prev;
  // New nodes in ascending order: the mean of their earlier neighbours (new ones included).
  for (std::size_t node = nPrev; node < m.numNodes(); ++node) {
    int count = 0;
    for (const auto& [i, k] : m.ends()) {
      const std::size_t other = i == node ? k : k == node ? i : node;
      if (other >= node) continue;
      v.segment(static_cast<Eigen::Index>(node) * b, b) +=
          v.segment(static_cast<Eigen::Index>(other) * b, b);
      ++count;
    }
    if (count > 1) v.segment(static_cast<Eigen::Index>(node) * b, b) /= count;
  }
  m.project(v);
  const double norm = v.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return {};
  v /= norm;
  const Eigen::VectorXd r = projectedRandom(m, seed);
  v += (kWarmRandomShare / r.norm()) * r;
  return v;
}

double eOptFactored(BlockGraphMatrix& m, const LanczosConfig& config, Eigen::VectorXd* warm) {
  Eigen::VectorXd start;
  if (warm) start = paddedWarmStart(m, *warm, config.seed);
  if (start.size() == 0) start = projectedRandom(m, config.seed);
  LinearOperator op = [&m](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    m.multiplyPseudoInverse(x, y);
  };
  const LanczosResult r = lanczos(op, m.fullDim(), EigenTarget::kLargest, config, &start, warm);
  return r.value > 0 ? 1.0 / r.value : kNotComputed;
}
}  // namespace

double eOpt(BlockGraphMatrix& m, const LanczosConfig& config, Eigen::VectorXd* warm) {
  if (!m.factorize()) return kNotComputed;
  return eOptFactored(m, config, warm);
}

double eTildeOpt(const BlockGraphMatrix& m, const LanczosConfig& config, Eigen::VectorXd* warm) {
  if (m.numNodes() < 2) return kNotComputed;
  LinearOperator op = [&m](const Eigen::VectorXd& x, Eigen::VectorXd& y) { m.multiply(x, y); };
  // Cold start near the top eigenvector: a dipole across the heaviest edge entry (information
  // in SLAM graphs spans orders of magnitude, so the top eigenvectors are localised there),
  // plus a small random part so that no direction is missing from the Krylov space. Warm
  // start: the padded previous Ritz vector, plus that dipole if the entry is on a new edge.
  const std::size_t nPrev = warm ? static_cast<std::size_t>(warm->size() / m.block()) : 0;
  Eigen::VectorXd start;
  if (warm) start = paddedWarmStart(m, *warm, config.seed);
  const bool cold = start.size() == 0;
  if (cold) start = randomStart(m.fullDim(), config.seed);
  const auto [i, k, c] = m.heaviestEntry();
  if (cold || std::max(i, k) >= nPrev) {
    const double scale = start.norm() * (cold ? 10.0 : 1.0);
    start[static_cast<Eigen::Index>(i) * m.block() + c] += scale;
    start[static_cast<Eigen::Index>(k) * m.block() + c] -= scale;
  }
  return lanczos(op, m.fullDim(), EigenTarget::kLargest, config, &start, warm).value;
}

Criteria sparseCriteria(BlockGraphMatrix& m, const SpectralConfig& config, EigenWarmStart* warm) {
  Criteria c;
  if (m.numNodes() < 2) return c;
  c.t = tOpt(m);
  c.e_tilde = eTildeOpt(m, config.lanczos, warm ? &warm->e_tilde : nullptr);
  if (!m.factorize()) return c;
  c.d = std::exp(m.logPseudoDet() / divisor(m));
  if (config.compute_a_opt) c.a = divisor(m) / m.pseudoInverseTrace();
  c.e = eOptFactored(m, config.lanczos, warm ? &warm->e : nullptr);
  return c;
}

Eigen::VectorXd densePseudoSpectrum(const BlockGraphMatrix& m) {
  const Eigen::Index n = static_cast<Eigen::Index>(m.numNodes()), b = m.block();
  if (n < 2) return {};
  const Eigen::MatrixXd full = m.dense();
  // Householder H = I − c w wᵀ with H e₁ = 1/√n; columns 2..n of H span 1⊥. With W = w ⊗ I_b,
  // (H⊗I) M (H⊗I) = M − c Z Wᵀ − c W Zᵀ + c² W (Wᵀ Z) Wᵀ, Z = M W.
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n, -1.0 / std::sqrt(static_cast<double>(n)));
  w[0] += 1.0;
  const double c = 2.0 / w.squaredNorm();
  Eigen::MatrixXd big(n * b, b);
  for (Eigen::Index i = 0; i < n; ++i) big.block(i * b, 0, b, b) = w[i] * Eigen::MatrixXd::Identity(b, b);
  const Eigen::MatrixXd z = full * big;
  const Eigen::MatrixXd wz = big.transpose() * z;
  Eigen::MatrixXd h = full;
  h.noalias() -= c * z * big.transpose();
  h.noalias() -= c * big * z.transpose();
  h.noalias() += (c * c) * big * (wz * big.transpose());
  const Eigen::MatrixXd reduced = h.bottomRightCorner((n - 1) * b, (n - 1) * b);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(reduced, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

Criteria denseCriteria(const BlockGraphMatrix& m) {
  const Eigen::VectorXd ev = densePseudoSpectrum(m);
  if (ev.size() == 0 || !(ev.minCoeff() > 0)) return {};
  return criteriaFromEigenvalues(ev, static_cast<double>(m.numNodes()) * m.block());
}

}  // namespace dsgx::spectral
