#pragma once
// Replay of a pose graph as if it were built online (thesis §4.5, Table 4.1): at step s the
// graph holds nodes 0..s and every edge among them, and each criterion is computed from the
// weighted Laplacian, from the sparse FIM and (every dense_stride steps) from the dense FIM.
//
// Poses: the whole graph is optimised once and every prefix is evaluated at those poses (the
// thesis optimised at the end of the sequence as a global bundle adjustment). Edge weights
// γ_j = ‖Φ_j‖_p depend only on the poses, so each edge's weights are computed once, in the step
// that adds it, and that time is charged to the Laplacian path.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "dsgx/spectral/criteria.h"
#include "dsgx/spectral/optimizer.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

struct ReplayConfig {
  std::size_t dense_stride = 0;  // 0 = never run the dense FIM; else every K steps (and last)
  std::size_t max_nodes = 0;     // 0 = all nodes; else replay only the first N
  bool optimize = true;          // optimise the full graph once before replaying
  // Φ_j in the world frame through the adjoint (thesis eq. 4.20, default), or the edge's local
  // information as stored (diagnostic: closer to the thesis's published Table 4.1, see README).
  bool world_frame_information = true;
  // Devices of a growing graph, given to both the Laplacian and the sparse-FIM path alike:
  // warm-started Lanczos for E and Ẽ (criteria.h EigenWarmStart; same tolerance) and reuse of
  // the fill-reducing ordering with new nodes appended (ordering_reuse.h), re-ordered afresh
  // when nnz(L)/nnz(M_r) grows by more than max_fill_growth over the last fresh ordering.
  // Off, every step is evaluated from scratch (the thesis's replay).
  bool warm_start = true;
  bool reuse_ordering = true;
  double max_fill_growth = 0.1;
  OptimizerConfig optimizer;
  SpectralConfig spectral{LanczosConfig{}, /*compute_a_opt=*/false};
  void validate() const;
};

struct ReplayStep {
  std::size_t step = 0;   // index of the newest node
  std::size_t nodes = 0;  // step + 1
  std::size_t edges = 0;
  Criteria laplacian, fim_sparse, fim_dense;  // fim_dense NaN when the dense path did not run
  double time_laplacian_s = 0.0;   // wall time
  double time_fim_sparse_s = 0.0;
  double time_fim_dense_s = kNotComputed;
  // Process CPU time (all threads, CHOLMOD's OpenMP workers included) of the same sections:
  // on a shared, oversubscribed machine wall times include the time other processes ran.
  double cpu_laplacian_s = 0.0;
  double cpu_fim_sparse_s = 0.0;
  // nnz(L) of the symbolic analyses (Laplacian: the D/E factor of L_γ,r; FIM: of Y_r).
  double factor_nnz_laplacian = 0.0;
  double factor_nnz_fim = 0.0;
};

struct CriterionSummary {
  double median_error_pct = kNotComputed;  // |L − Y| / |Y| · 100, median over steps
  double max_error_pct = kNotComputed;
};

struct ReplaySummary {
  std::size_t nodes = 0, edges = 0;
  CriterionSummary t, d, e, e_tilde;
  double time_laplacian_s = 0.0;    // cumulative over all steps
  double time_fim_sparse_s = 0.0;
  double time_fim_dense_s = 0.0;    // cumulative over the steps where dense ran
  std::size_t dense_steps = 0;
  std::optional<double> time_reduction;  // 1 − Σ t_L / Σ t_dense over the dense steps
  double sparse_speedup = kNotComputed;  // Σ t_sparse / Σ t_L over all steps
  double cpu_laplacian_s = 0.0;          // cumulative process CPU times
  double cpu_fim_sparse_s = 0.0;
  double sparse_speedup_cpu = kNotComputed;  // Σ cpu_sparse / Σ cpu_L over all steps
  double max_sparse_dense_rel_diff = kNotComputed;  // consistency of the two FIM paths
  double factor_nnz_laplacian = 0.0;  // Σ over steps of nnz(L) (fill of the orderings)
  double factor_nnz_fim = 0.0;
  std::size_t fresh_orderings_laplacian = 0;  // steps ordered by CHOLMOD (all without reuse)
  std::size_t fresh_orderings_fim = 0;
  bool warm_start = false, reuse_ordering = false;  // the ReplayConfig's devices
  OptimizerReport optimizer;
};

struct ReplayResult {
  std::vector<ReplayStep> steps;
  ReplaySummary summary;
};

using ReplayProgress = std::function<void(std::size_t done, std::size_t total)>;

// `graph` is copied; it is optimised (if configured) before the replay.
ReplayResult replay(const PoseGraph& graph, const ReplayConfig& config,
                    const ReplayProgress& progress = {});

ReplaySummary summarize(const std::vector<ReplayStep>& steps);

}  // namespace dsgx::spectral
