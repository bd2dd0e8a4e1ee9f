#include "dsgx/spectral/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>

#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/laplacian.h"
#include "dsgx/spectral/ordering_reuse.h"

namespace dsgx::spectral {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double relErrorPct(double estimate, double reference) {
  if (!std::isfinite(estimate) || !std::isfinite(reference) || reference == 0.0)
    return kNotComputed;
  return 100.0 * std::abs(estimate - reference) / std::abs(reference);
}

CriterionSummary summarizeErrors(std::vector<double> errors) {
  CriterionSummary s;
  errors.erase(std::remove_if(errors.begin(), errors.end(), [](double x) { return std::isnan(x); }),
               errors.end());
  if (errors.empty()) return s;
  std::sort(errors.begin(), errors.end());
  const std::size_t n = errors.size();
  s.median_error_pct = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  s.max_error_pct = errors.back();
  return s;
}

}  // namespace

void ReplayConfig::validate() const {
  if (!(max_fill_growth >= 0.0)) throw PoseGraphError("replay.max_fill_growth must be >= 0");
  optimizer.validate();
  spectral.validate();
}

ReplaySummary summarize(const std::vector<ReplayStep>& steps) {
  ReplaySummary s;
  std::vector<double> et, ed, ee, eet;
  double lapOnDense = 0.0, maxDiff = 0.0;
  for (const ReplayStep& st : steps) {
    s.nodes = std::max(s.nodes, st.nodes);
    s.edges = std::max(s.edges, st.edges);
    et.push_back(relErrorPct(st.laplacian.t, st.fim_sparse.t));
    ed.push_back(relErrorPct(st.laplacian.d, st.fim_sparse.d));
    ee.push_back(relErrorPct(st.laplacian.e, st.fim_sparse.e));
    eet.push_back(relErrorPct(st.laplacian.e_tilde, st.fim_sparse.e_tilde));
    s.time_laplacian_s += st.time_laplacian_s;
    s.time_fim_sparse_s += st.time_fim_sparse_s;
    s.cpu_laplacian_s += st.cpu_laplacian_s;
    s.cpu_fim_sparse_s += st.cpu_fim_sparse_s;
    s.factor_nnz_laplacian += st.factor_nnz_laplacian;
    s.factor_nnz_fim += st.factor_nnz_fim;
    if (std::isfinite(st.time_fim_dense_s)) {
      ++s.dense_steps;
      s.time_fim_dense_s += st.time_fim_dense_s;
      lapOnDense += st.time_laplacian_s;
      for (auto [a, b] : {std::pair{st.fim_sparse.t, st.fim_dense.t},
                          {st.fim_sparse.d, st.fim_dense.d},
                          {st.fim_sparse.e, st.fim_dense.e},
                          {st.fim_sparse.e_tilde, st.fim_dense.e_tilde}})
        if (std::isfinite(a) && std::isfinite(b) && b != 0.0)
          maxDiff = std::max(maxDiff, std::abs(a - b) / std::abs(b));
    }
  }
  s.t = summarizeErrors(et);
  s.d = summarizeErrors(ed);
  s.e = summarizeErrors(ee);
  s.e_tilde = summarizeErrors(eet);
  if (s.dense_steps > 0 && s.time_fim_dense_s > 0) {
    s.time_reduction = 1.0 - lapOnDense / s.time_fim_dense_s;
    s.max_sparse_dense_rel_diff = maxDiff;
  }
  if (s.time_laplacian_s > 0) s.sparse_speedup = s.time_fim_sparse_s / s.time_laplacian_s;
  if (s.cpu_laplacian_s > 0) s.sparse_speedup_cpu = s.cpu_fim_sparse_s / s.cpu_laplacian_s;
  return s;
}

ReplayResult replay(const PoseGraph& input, const ReplayConfig& config,
                    const ReplayProgress& progress) {
  config.validate();
  PoseGraph graph = input;
  OptimizerReport optReport;
  if (config.optimize) optReport = optimizePoseGraph(graph, config.optimizer);
  const std::size_t total =
      config.max_nodes ? std::min(config.max_nodes, graph.numNodes()) : graph.numNodes();
  // Edges in the order the replay adds them (by their newer end node).
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < graph.numEdges(); ++j)
    if (std::max(graph.edges()[j].from, graph.edges()[j].to) < total) order.push_back(j);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Edge &ea = graph.edges()[a], &eb = graph.edges()[b];
    return std::max(ea.from, ea.to) < std::max(eb.from, eb.to);
  });
  ReplayResult result;
  // Each path keeps its own warm start and ordering (nothing is shared between them).
  EigenWarmStart warmLaplacian, warmFim;
  OrderingReuse orderLaplacian(config.max_fill_growth), orderFim(config.max_fill_growth);
  EdgeEnds ends;
  std::vector<Eigen::MatrixXd> phi;
  EdgeWeights weights;
  std::size_t next = 0;
  for (std::size_t s = 1; s < total; ++s) {
    ReplayStep st;
    st.step = s;
    st.nodes = s + 1;
    const std::size_t firstNew = phi.size();
    for (; next < order.size(); ++next) {
      const Edge& e = graph.edges()[order[next]];
      if (std::max(e.from, e.to) > s) break;
      ends.emplace_back(e.from, e.to);
      phi.push_back(config.world_frame_information ? worldInformation(graph, e) : e.information);
    }
    st.edges = ends.size();
    auto t0 = Clock::now();
    double cpu0 = processCpuSeconds();
    for (std::size_t j = firstNew; j < phi.size(); ++j) weights.append(phi[j]);
    LaplacianEstimator lap(st.nodes, ends, config.spectral.lanczos);
    if (config.reuse_ordering) orderLaplacian.apply(lap.matrix());
    st.laplacian = lap.estimate(weights, config.warm_start ? &warmLaplacian : nullptr);
    if (config.reuse_ordering) orderLaplacian.record(lap.matrix());
    st.time_laplacian_s = since(t0);
    st.cpu_laplacian_s = processCpuSeconds() - cpu0;
    st.factor_nnz_laplacian = lap.matrix().analysisFactorNonZeros();
    t0 = Clock::now();
    cpu0 = processCpuSeconds();
    // Simplicial, as CHOLMOD chooses for L_γ: the faster mode for Y on every dataset (fim.h).
    BlockGraphMatrix y(st.nodes, graph.dof(), ends, SparseCholesky::Mode::kSimplicial);
    y.setBlocks(phi);
    if (config.reuse_ordering) orderFim.apply(y);
    st.fim_sparse = sparseCriteria(y, config.spectral, config.warm_start ? &warmFim : nullptr);
    if (config.reuse_ordering) orderFim.record(y);
    st.time_fim_sparse_s = since(t0);
    st.cpu_fim_sparse_s = processCpuSeconds() - cpu0;
    st.factor_nnz_fim = y.analysisFactorNonZeros();
    if (config.dense_stride > 0 && (s % config.dense_stride == 0 || s + 1 == total)) {
      t0 = Clock::now();
      BlockGraphMatrix yd(st.nodes, graph.dof(), ends, SparseCholesky::Mode::kNone);
      yd.setBlocks(phi);
      st.fim_dense = denseCriteria(yd);
      st.time_fim_dense_s = since(t0);
    }
    result.steps.push_back(st);
    if (progress) progress(s + 1, total);
  }
  result.summary = summarize(result.steps);
  result.summary.warm_start = config.warm_start;
  result.summary.reuse_ordering = config.reuse_ordering;
  result.summary.fresh_orderings_laplacian =
      config.reuse_ordering ? orderLaplacian.freshOrderings() : result.steps.size();
  result.summary.fresh_orderings_fim =
      config.reuse_ordering ? orderFim.freshOrderings() : result.steps.size();
  result.summary.optimizer = optReport;
  return result;
}

}  // namespace dsgx::spectral
