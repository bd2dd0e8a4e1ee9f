// Spectral pose-graph benchmarks. Each benchmark times our path and reports, as counters, a
// baseline measured in the same run and the ratio baseline / ours:
//   Laplacian/<criterion>/garage   one Laplacian criterion vs the same criterion of the sparse FIM
//   LaplacianAll/garage            all four Laplacian criteria vs the sparse FIM (T, D, E, Ẽ)
//   FimSparse/mit                  sparse FIM criteria vs the dense FIM (dense only on MIT: the
//                                  garage's dense Y is 9966×9966, minutes per evaluation)
//   FimSparse/garage               sparse FIM criteria (no dense baseline, see above)
//   Replay/<dataset>               cumulative Laplacian vs sparse-FIM time over a full replay
//                                  (warm-started Lanczos and ordering reuse on both paths)
//   ReplayScratch/<dataset>        the same, every step from scratch on both paths
// Benchmarks that need ../shared skip with a message when it is absent.
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

#include <benchmark/benchmark.h>

#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/graph_io.h"
#include "dsgx/spectral/laplacian.h"
#include "dsgx/spectral/optimizer.h"
#include "dsgx/spectral/replay.h"
#include "dsgx/version.h"

namespace dsgx::spectral {
namespace {

std::filesystem::path datasetPath(const std::string& file) {
  return std::filesystem::path(dsgx::kSourceDir) / ".." / "shared" / "datasets" / "posegraphs" /
         file;
}

struct Loaded {
  PoseGraph graph;
  std::vector<Eigen::MatrixXd> phi;
  EdgeWeights weights;
};

// Reads and optimises a dataset; false (and the benchmark skipped) if ../shared is absent.
bool load(benchmark::State& state, const std::string& file, Loaded& out) {
  const auto path = datasetPath(file);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("../shared is absent: " + path.string() + " not found").c_str());
    return false;
  }
  out.graph = readPoseGraph(path);
  optimizePoseGraph(out.graph);
  out.phi = worldInformations(out.graph);
  out.weights = EdgeWeights::fromInformation(out.phi);
  return true;
}

// Mean seconds of `f` over `reps` runs.
double timeIt(const std::function<void()>& f, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

void report(benchmark::State& state, double ours_s, double baseline_s) {
  state.counters["ours_ms"] = ours_s * 1e3;
  state.counters["baseline_ms"] = baseline_s * 1e3;
  state.counters["ratio"] = baseline_s / ours_s;
}

enum class Which { kT, kD, kE, kEtilde };

// One criterion from the weighted Laplacian (pattern + symbolic analysis included).
double laplacianCriterion(const Loaded& d, Which w) {
  LaplacianEstimator est(d.graph.numNodes(), edgeEnds(d.graph));
  BlockGraphMatrix& l = est.matrix();
  switch (w) {
    case Which::kT: l.setWeights(d.weights.t); return tOpt(l);
    case Which::kD: l.setWeights(d.weights.d); return dOpt(l);
    case Which::kE: l.setWeights(d.weights.e); return eOpt(l, {});
    case Which::kEtilde: l.setWeights(d.weights.e_tilde); return eTildeOpt(l, {});
  }
  return 0.0;
}

double fimCriterion(const Loaded& d, Which w) {
  BlockGraphMatrix y = fisherInformation(d.graph, d.phi);
  switch (w) {
    case Which::kT: return tOpt(y);
    case Which::kD: return dOpt(y);
    case Which::kE: return eOpt(y, {});
    case Which::kEtilde: return eTildeOpt(y, {});
  }
  return 0.0;
}

void BM_LaplacianCriterion(benchmark::State& state, Which w) {
  Loaded d;
  if (!load(state, "parking-garage.g2o", d)) return;
  for (auto _ : state) benchmark::DoNotOptimize(laplacianCriterion(d, w));
  const double ours = timeIt([&] { laplacianCriterion(d, w); }, 50);
  const double base = timeIt([&] { fimCriterion(d, w); }, 3);
  report(state, ours, base);
}
BENCHMARK_CAPTURE(BM_LaplacianCriterion, T/garage, Which::kT)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LaplacianCriterion, D/garage, Which::kD)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LaplacianCriterion, E/garage, Which::kE)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LaplacianCriterion, Etilde/garage, Which::kEtilde)
    ->Unit(benchmark::kMillisecond);

void BM_LaplacianAll(benchmark::State& state) {
  Loaded d;
  if (!load(state, "parking-garage.g2o", d)) return;
  auto ours = [&] {
    LaplacianEstimator est(d.graph.numNodes(), edgeEnds(d.graph));
    benchmark::DoNotOptimize(est.estimate(d.weights));
  };
  for (auto _ : state) ours();
  SpectralConfig noA;
  noA.compute_a_opt = false;
  report(state, timeIt(ours, 50),
         timeIt([&] { benchmark::DoNotOptimize(sparseFimCriteria(d.graph, d.phi, noA)); }, 3));
}
BENCHMARK(BM_LaplacianAll)->Name("LaplacianAll/garage")->Unit(benchmark::kMillisecond);

void BM_FimSparse(benchmark::State& state, const std::string& file, bool dense_baseline) {
  Loaded d;
  if (!load(state, file, d)) return;
  SpectralConfig noA;
  noA.compute_a_opt = false;
  auto ours = [&] { benchmark::DoNotOptimize(sparseFimCriteria(d.graph, d.phi, noA)); };
  for (auto _ : state) ours();
  const double oursS = timeIt(ours, 5);
  if (dense_baseline)
    report(state, oursS,
           timeIt([&] { benchmark::DoNotOptimize(denseFimCriteria(d.graph, d.phi)); }, 1));
  else
    state.counters["ours_ms"] = oursS * 1e3;
}
BENCHMARK_CAPTURE(BM_FimSparse, mit_vs_dense, "MIT.g2o", true)
    ->Name("FimSparse/mit_vs_dense")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_FimSparse, garage, "parking-garage.g2o", false)
    ->Name("FimSparse/garage")->Unit(benchmark::kMillisecond)->Iterations(3);

// `devices`: warm-started Lanczos and ordering reuse on both paths (the replay's default);
// without them every step is evaluated from scratch on both paths.
void BM_Replay(benchmark::State& state, const std::string& file, bool devices) {
  const auto path = datasetPath(file);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("../shared is absent: " + path.string() + " not found").c_str());
    return;
  }
  const PoseGraph g = readPoseGraph(path);
  ReplayConfig config;
  config.warm_start = devices;
  config.reuse_ordering = devices;
  ReplaySummary s;
  for (auto _ : state) s = replay(g, config).summary;
  state.counters["laplacian_s"] = s.time_laplacian_s;
  state.counters["fim_sparse_s"] = s.time_fim_sparse_s;
  state.counters["ratio"] = s.time_fim_sparse_s / s.time_laplacian_s;
  state.counters["laplacian_cpu_s"] = s.cpu_laplacian_s;
  state.counters["fim_sparse_cpu_s"] = s.cpu_fim_sparse_s;
  state.counters["ratio_cpu"] = s.sparse_speedup_cpu;
}
#define DSGX_REPLAY_BENCH(tag, file)                                                  \
  BENCHMARK_CAPTURE(BM_Replay, tag, file, true)                                       \
      ->Name("Replay/" #tag)->Unit(benchmark::kSecond)->Iterations(1);                \
  BENCHMARK_CAPTURE(BM_Replay, tag##_scratch, file, false)                            \
      ->Name("ReplayScratch/" #tag)->Unit(benchmark::kSecond)->Iterations(1)
DSGX_REPLAY_BENCH(mit, "MIT.g2o");
DSGX_REPLAY_BENCH(fr079, "FR079.g2o");
DSGX_REPLAY_BENCH(intel, "intel.g2o");
DSGX_REPLAY_BENCH(garage, "parking-garage.g2o");
#undef DSGX_REPLAY_BENCH

}  // namespace
}  // namespace dsgx::spectral

BENCHMARK_MAIN();
