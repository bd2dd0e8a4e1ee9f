// `dsgx compare`: the fair comparison of exploration planners as one command (thesis Section
// 7.5.1, Table 7.1). Every (scene, planner, seed) is one independent `dsgx explore` process with
// the same sensor, start pose and budget, plus the exhaustive ground-truth tour per scene (`dsgx
// map --tour`, the ceiling). `--plan` only writes the manifest (compare_manifest.h), `--collect
// DIR` only builds the table and plots from finished run folders, and the plain command does
// both around a local process pool (compare_pool.h). `--resume DIR` runs only the lines of DIR's
// manifest that have not finished cleanly, then collects every line.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app_config.h"
#include "commands.h"
#include "compare_manifest.h"
#include "compare_plots.h"
#include "compare_pool.h"
#include "compare_table.h"
#include "dsgx/core/error.h"
#include "dsgx/core/log.h"
#include "dsgx/core/progress.h"
#include "dsgx/mesh/scene_io.h"
#include "planner_factory.h"
#include "run_support.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct CompareOptions {
  std::vector<std::string> scenes;
  std::vector<std::string> planners;
  std::optional<double> budget_s;
  std::optional<std::uint32_t> seeds;
  std::optional<unsigned> jobs;
  std::string profile = "quick";
  std::string out = "results/compare";
  bool plan_only = false;
  std::string collect;
  std::string resume;
};

void rejectDuplicates(const std::vector<std::string>& names, const char* option) {
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second) throw InputError(fmt::format("{}: '{}' is given twice", option, n));
}

std::vector<std::string> checkedPlanners(const CompareOptions& opt) {
  const std::vector<std::string> known = plannerNames();
  const std::vector<std::string> planners = opt.planners.empty() ? known : opt.planners;
  rejectDuplicates(planners, "--planners");
  for (const auto& p : planners)
    if (std::find(known.begin(), known.end(), p) == known.end())
      throw InputError(fmt::format("--planners: unknown planner '{}' (available: {})", p,
                                   fmt::join(known, ", ")));
  return planners;
}

// Each scene's budget: --budget-s, else the profile's, else the bundled scene's own, else
// exploration.budget_s.
std::map<std::string, double> checkedBudgets(const CompareOptions& opt,
                                             const std::vector<std::string>& scenes,
                                             const CompareProfile& profile, const AppConfig& cfg) {
  if (opt.budget_s && !(*opt.budget_s > 0))
    throw InputError(fmt::format("--budget-s: {} is not a positive number of seconds", *opt.budget_s));
  std::vector<std::string> bundled;
  for (const auto& s : mesh::bundledScenes()) bundled.push_back(s.name);
  std::map<std::string, double> budgets;
  std::set<std::string> keys;
  for (const auto& scene : scenes) {
    const auto b = mesh::findBundledScene(scene);
    if (!b && !fs::is_regular_file(scene))
      throw InputError(fmt::format("--scenes: unknown scene '{}' (bundled: {}; or a scene file)",
                                   scene, fmt::join(bundled, ", ")));
    if (!keys.insert(sceneKey(scene)).second)
      throw InputError(fmt::format("--scenes: two scenes share the folder name '{}'", sceneKey(scene)));
    double budget = cfg.exploration.budget_s;
    if (opt.budget_s) budget = *opt.budget_s;
    else if (profile.budget_s) budget = *profile.budget_s;
    else if (b && b->budget_s > 0) budget = b->budget_s;
    budgets[scene] = budget;
  }
  return budgets;
}

// The global options every run gets: --config (absolute), the user's --set, --log-level.
std::vector<std::string> passThroughArgs(const GlobalOptions& g) {
  std::vector<std::string> args;
  if (!g.config_file.empty()) args.insert(args.end(), {"--config", fs::absolute(g.config_file).string()});
  for (const auto& o : g.overrides) args.insert(args.end(), {"--set", o});
  if (g.log_level != GlobalOptions{}.log_level) args.insert(args.end(), {"--log-level", g.log_level});
  return args;
}

std::vector<CompareRun> plan(const GlobalOptions& global, const CompareOptions& opt) {
  const CompareProfile profile = compareProfile(opt.profile);
  if (opt.seeds && *opt.seeds == 0) throw InputError("--seeds: must be at least 1");
  if (opt.jobs && *opt.jobs == 0) throw InputError("--jobs: must be at least 1");
  // The runs' configuration, checked once here rather than failing in every run.
  GlobalOptions effective = global;
  effective.overrides = profile.overrides;
  effective.overrides.insert(effective.overrides.end(), global.overrides.begin(), global.overrides.end());
  const AppConfig cfg = loadAppConfig(effective);

  ComparePlanRequest req;
  req.scenes = opt.scenes.empty() ? std::vector<std::string>{defaultSceneName()} : opt.scenes;
  rejectDuplicates(req.scenes, "--scenes");
  req.planners = checkedPlanners(opt);
  req.seeds = opt.seeds.value_or(profile.default_seeds);
  req.budget_s = checkedBudgets(opt, req.scenes, profile, cfg);
  req.profile = profile;
  req.dsgx_exe = fs::read_symlink("/proc/self/exe").string();
  req.out_dir = fs::absolute(opt.out).lexically_normal();
  req.global_args = passThroughArgs(global);
  return planComparison(req);
}

int collect(const fs::path& dir, const std::vector<CompareRun>& runs) {
  std::vector<RunResult> results;
  std::size_t failed = 0;
  for (const auto& run : runs) {
    results.push_back(readRunResult(dir, run));
    if (!results.back().ok) {
      ++failed;
      DSGX_WARN("compare: {} failed ({})", run.out, results.back().reason);
    }
  }
  const ComparisonTable table = buildComparisonTable(results);
  writeComparisonTable(dir, table);
  const auto plots = writeComparisonPlots(dir, table);
  std::vector<std::string> names;
  for (const auto& p : plots) names.push_back(fs::relative(p, dir).string());
  std::cout << fmt::format("{} runs, {} failed. Wrote {}/{{table.md, table.json, {}}}\n", runs.size(),
                           failed, dir.string(), fmt::join(names, ", "));
  return 0;
}

// Runs `pending` (a subset of `runs`) in the local pool, then collects every run of `runs`.
int runAndCollect(const fs::path& dir, const std::vector<CompareRun>& runs,
                  const std::vector<CompareRun>& pending, const CompareOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  PoolOptions pool;
  pool.jobs = opt.jobs.value_or(std::max(1u, std::thread::hardware_concurrency()));
  InterruptGuard guard;
  pool.interrupted = [&guard] { return guard.interrupted(); };
  core::Progress progress(fmt::format("compare ({} at once)", pool.jobs), pending.size(), "runs");
  pool.on_progress = [&progress](std::size_t done, std::size_t) { progress.update(done); };
  runProcessPool(pending, dir, pool);
  progress.finish();
  const int rc = collect(dir, runs);
  std::cout << fmt::format("compare: {:.1f} s wall\n", std::chrono::duration<double>(
                                                           std::chrono::steady_clock::now() - wall_start)
                                                           .count());
  return guard.interrupted() ? kInterruptedExitCode : rc;
}

// The runs of DIR's manifest still to do: those without a clean exit of the same command, or
// whose outputs do not read back (missing metrics, an interrupted stop).
std::vector<CompareRun> unfinishedRuns(const fs::path& dir, const std::vector<CompareRun>& runs) {
  std::vector<CompareRun> pending;
  for (const auto& run : runs)
    if (!runExitedCleanly(run, dir) || !readRunResult(dir, run).ok) pending.push_back(run);
  return pending;
}

int runCompare(const GlobalOptions& global, const CompareOptions& opt) {
  if (!opt.collect.empty()) {
    if (opt.plan_only) throw InputError("--collect: cannot be combined with --plan");
    const fs::path dir = fs::absolute(opt.collect).lexically_normal();
    return collect(dir, readManifest(dir));
  }
  if (!opt.resume.empty()) {
    if (opt.plan_only) throw InputError("--resume: cannot be combined with --plan");
    const fs::path dir = fs::absolute(opt.resume).lexically_normal();
    const std::vector<CompareRun> runs = readManifest(dir, "--resume", /*anchor=*/true);
    const std::vector<CompareRun> pending = unfinishedRuns(dir, runs);
    std::cout << fmt::format("compare --resume: {} of {} runs left to do\n", pending.size(), runs.size());
    return runAndCollect(dir, runs, pending, opt);
  }
  const std::vector<CompareRun> runs = plan(global, opt);
  const fs::path dir = fs::absolute(opt.out).lexically_normal();
  fs::create_directories(dir);
  writeManifest(dir, runs);
  if (opt.plan_only) {
    std::cout << fmt::format("Wrote {} ({} runs)\n", (dir / kManifestFile).string(), runs.size());
    return 0;
  }
  return runAndCollect(dir, runs, runs, opt);
}

}  // namespace

void registerCompareCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand(
      "compare", "Compare exploration planners on scenes (the thesis's Table 7.1), one process per run");
  auto opt = std::make_shared<CompareOptions>();
  cmd->add_option("--scenes", opt->scenes, "Comma-separated bundled scenes or scene files "
                                           "(default: the default bundled scene)")
      ->delimiter(',');
  cmd->add_option("--planners", opt->planners,
                  "Comma-separated planners (default: every registered one: " +
                      fmt::format("{}", fmt::join(plannerNames(), ",")) + ")")
      ->delimiter(',');
  cmd->add_option("--budget-s", opt->budget_s,
                  "Simulated navigation time per run, s (default: the profile's, else each "
                  "bundled scene's budget_s)");
  cmd->add_option("--seeds", opt->seeds, "Seeds per (scene, planner), 0..K-1 (default: the "
                                         "profile's: quick 1, full 3)");
  cmd->add_option("--jobs", opt->jobs, "Runs at once (default: the number of cores)");
  cmd->add_option("--profile", opt->profile,
                  "quick (320x240, 2 Hz, per-scene budgets) or full (the thesis: 640x480, 1800 s, "
                  "3 seeds)")
      ->capture_default_str();
  cmd->add_option("--out", opt->out, "Comparison folder")->capture_default_str();
  cmd->add_flag("--plan", opt->plan_only, "Only write OUT/manifest.jsonl (one run per line)");
  auto* collect_opt = cmd->add_option(
      "--collect", opt->collect,
      "Only build table.md/json and the plots from the finished runs of DIR's manifest");
  auto* resume_opt = cmd->add_option(
      "--resume", opt->resume,
      "Run only the lines of DIR's manifest without a clean exit of the same command, then "
      "build the table from all of them");
  resume_opt->excludes(collect_opt);
  for (const char* planning : {"--scenes", "--planners", "--budget-s", "--seeds", "--profile", "--out"})
    resume_opt->excludes(cmd->get_option(planning));
  cmd->callback([&ctx, opt]() { ctx.action = [&ctx, opt]() { return runCompare(ctx.global, *opt); }; });
}

}  // namespace dsgx::app
