// `dsgx spectral replay|criteria`: spectral pose-graph uncertainty (thesis ch. 4). Input errors
// of the spectral library (PoseGraphError) become dsgx::InputError, i.e. exit code 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dsgx/core/error.h"
#include "dsgx/core/log.h"
#include "dsgx/core/progress.h"
#include "dsgx/core/timing.h"
#include "dsgx/spectral/fim.h"
#include "dsgx/spectral/graph_io.h"
#include "dsgx/spectral/laplacian.h"
#include "dsgx/spectral/optimizer.h"
#include "dsgx/spectral/replay.h"
#include "dsgx/spectral/replay_report.h"

namespace dsgx::app {
namespace {

namespace sp = dsgx::spectral;

template <typename F>
int convertingErrors(F&& body) {
  try {
    return body();
  } catch (const sp::PoseGraphError& e) {
    throw InputError(e.what());
  }
}

sp::PoseGraph load(const std::string& file) {
  sp::ReadReport report;
  sp::PoseGraph g = sp::readPoseGraph(file, &report);
  for (const auto& [tag, count] : report.skipped_tags)
    DSGX_INFO("{}: skipped {} '{}' line(s)", file, count, tag);
  if (report.poses_from_odometry) DSGX_INFO("{}: no vertices, poses composed from edges", file);
  if (g.numNodes() < 2) throw InputError(file + ": needs at least two nodes");
  if (g.numEdges() == 0)
    throw InputError(fmt::format("{}: {} nodes and no edge (a truncated file?); the criteria "
                                 "need a connected graph", file, g.numNodes()));
  const std::vector<std::size_t> component = g.components();
  const std::size_t count = *std::max_element(component.begin(), component.end()) + 1;
  if (count > 1) {
    std::size_t first = 0;
    while (component[first] == 0) ++first;
    throw InputError(fmt::format(
        "{}: the graph is not connected: {} nodes, {} edges, {} components (vertex {} is not "
        "reachable from vertex {}; a truncated file?); the FIM anchored at one node would be "
        "singular", file, g.numNodes(), g.numEdges(), count, g.nodes()[first].id, g.nodes()[0].id));
  }
  return g;
}

struct ReplayOptions {
  std::string file;
  std::size_t dense_stride = 0;
  std::size_t max_nodes = 0;
  std::string out_dir;
  bool no_optimize = false;
  bool local_frame = false;
  bool from_scratch = false;
};

struct CriteriaOptions {
  std::string file;
  bool json = false;
  bool no_optimize = false;
  bool no_a_opt = false;
};

int runReplay(const ReplayOptions& o) {
  const sp::PoseGraph g = load(o.file);
  sp::ReplayConfig config;
  config.dense_stride = o.dense_stride;
  config.max_nodes = o.max_nodes;
  config.optimize = !o.no_optimize;
  config.world_frame_information = !o.local_frame;
  config.warm_start = !o.from_scratch;
  config.reuse_ordering = !o.from_scratch;
  const std::string stem = std::filesystem::path(o.file).stem().string();
  const std::filesystem::path out =
      o.out_dir.empty() ? std::filesystem::path("out") / "spectral" / stem
                        : std::filesystem::path(o.out_dir);
  core::Timings timings;
  const std::size_t total = o.max_nodes ? std::min(o.max_nodes, g.numNodes()) : g.numNodes();
  core::Progress progress("replay " + stem, total, "nodes");
  sp::ReplayResult r;
  {
    core::ScopedTimer timer(&timings, "spectral/replay");
    r = sp::replay(g, config, [&](std::size_t done, std::size_t) { progress.update(done); });
  }
  progress.finish();
  {
    core::ScopedTimer timer(&timings, "spectral/write_outputs");
    sp::writeReplayOutputs(r, out, stem);
  }
  const sp::ReplaySummary& s = r.summary;
  std::printf("%s: %zu nodes, %zu edges, %zu steps (%zu dense)\n", stem.c_str(), s.nodes, s.edges,
              r.steps.size(), s.dense_steps);
  std::printf("median error %%:  T %.3g  D %.3g  E %.3g  Etilde %.3g\n", s.t.median_error_pct,
              s.d.median_error_pct, s.e.median_error_pct, s.e_tilde.median_error_pct);
  std::printf("time (s): laplacian %.3f  fim sparse %.3f  fim dense %.3f", s.time_laplacian_s,
              s.time_fim_sparse_s, s.time_fim_dense_s);
  if (s.time_reduction) std::printf("  reduction vs dense %.2f %%", 100.0 * *s.time_reduction);
  std::printf("\nwrote %s/{steps.csv,summary.json,criteria.png}\n", out.string().c_str());
  DSGX_DEBUG("timings:\n{}", timings.report());
  return 0;
}

int runCriteria(const CriteriaOptions& o) {
  sp::PoseGraph g = load(o.file);
  sp::OptimizerReport opt;
  if (!o.no_optimize) opt = sp::optimizePoseGraph(g);
  const auto phi = sp::worldInformations(g);
  sp::SpectralConfig config;
  config.compute_a_opt = !o.no_a_opt;
  const sp::Criteria fim = sp::sparseFimCriteria(g, phi, config);
  const sp::EdgeWeights w = sp::EdgeWeights::fromInformation(phi);
  sp::LaplacianEstimator est(g.numNodes(), sp::edgeEnds(g));
  const sp::Criteria lap = est.estimate(w);
  const sp::Criteria bound = est.allCriteria(w.e_tilde);
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["nodes"] = g.numNodes();
    j["edges"] = g.numEdges();
    j["optimized"] = !o.no_optimize;
    j["optimizer"] = {{"initial_cost", opt.initial_cost}, {"final_cost", opt.final_cost},
                      {"iterations", opt.iterations}};
    j["fim"] = sp::criteriaJson(fim);
    j["laplacian"] = sp::criteriaJson(lap);
    j["laplacian_bound_inf"] = sp::criteriaJson(bound);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: %zu nodes, %zu edges%s\n", o.file.c_str(), g.numNodes(), g.numEdges(),
              o.no_optimize ? " (not optimised)" : "");
  if (!o.no_optimize)
    std::printf("optimised: cost %.6g -> %.6g in %d iterations\n", opt.initial_cost,
                opt.final_cost, opt.iterations);
  std::printf("%-8s %16s %16s %16s\n", "", "FIM Y", "L_gamma(p)", "L_gamma(inf) bound");
  // A NaN is a criterion not estimated (the Laplacian's A-opt; the FIM's with --no-a-opt).
  auto cell = [](double v) {
    return std::isnan(v) ? std::string("not estimated") : fmt::format("{:.8g}", v);
  };
  auto row = [&cell](const char* name, double a, double b, double c) {
    std::printf("%-8s %16s %16s %16s\n", name, cell(a).c_str(), cell(b).c_str(), cell(c).c_str());
  };
  row("T-opt", fim.t, lap.t, bound.t);
  row("D-opt", fim.d, lap.d, bound.d);
  row("A-opt", fim.a, lap.a, bound.a);
  row("E-opt", fim.e, lap.e, bound.e);
  row("Et-opt", fim.e_tilde, lap.e_tilde, bound.e_tilde);
  return 0;
}

}  // namespace

void registerSpectralCommands(CLI::App& root, AppContext& ctx) {
  CLI::App* spectral =
      root.add_subcommand("spectral", "Pose-graph uncertainty: FIM criteria vs weighted Laplacian");
  spectral->require_subcommand(1);

  auto replayOpts = std::make_shared<ReplayOptions>();
  CLI::App* rep = spectral->add_subcommand(
      "replay", "Grow the graph node by node; criteria from Laplacian, sparse and dense FIM");
  rep->add_option("FILE", replayOpts->file, "g2o or TORO pose graph")->required();
  rep->add_option("--dense-stride", replayOpts->dense_stride,
                  "Run the dense FIM every K steps (0 = never)");
  rep->add_option("--max-nodes", replayOpts->max_nodes, "Replay only the first N nodes (0 = all)");
  rep->add_option("--out", replayOpts->out_dir, "Output directory (default out/spectral/STEM)");
  rep->add_flag("--no-optimize", replayOpts->no_optimize, "Evaluate at the file's poses");
  rep->add_flag("--local-frame", replayOpts->local_frame,
                "Use each edge's local information instead of the world-frame Φ (diagnostic)");
  rep->add_flag("--from-scratch", replayOpts->from_scratch,
                "Every step cold: no warm-started eigen-solves, a fresh ordering (both paths)");
  rep->callback([&ctx, replayOpts]() {
    ctx.action = [replayOpts]() { return convertingErrors([&] { return runReplay(*replayOpts); }); };
  });

  auto critOpts = std::make_shared<CriteriaOptions>();
  CLI::App* crit = spectral->add_subcommand(
      "criteria", "Optimise, then print every criterion from the FIM and the Laplacian");
  crit->add_option("FILE", critOpts->file, "g2o or TORO pose graph")->required();
  crit->add_flag("--json", critOpts->json, "Print JSON on stdout");
  crit->add_flag("--no-optimize", critOpts->no_optimize, "Evaluate at the file's poses");
  crit->add_flag("--no-a-opt", critOpts->no_a_opt,
                 "Skip the exact A-opt of Y (trace of Y+; slow on large 3D graphs)");
  crit->callback([&ctx, critOpts]() {
    ctx.action = [critOpts]() { return convertingErrors([&] { return runCriteria(*critOpts); }); };
  });
}

}  // namespace dsgx::app
