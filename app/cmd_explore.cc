// `dsgx explore`: the main job. The simulated robot explores a scene it has never seen with an
// exploration planner (default: dsgx's scene-graph planner, thesis Chapter 7), building the
// DSG as it goes, until the planner has nothing left, the budget of simulated time runs out or
// it is interrupted; then it writes the run's outputs (run_outputs.h).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/log.h"
#include "dsgx/core/progress.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/planner/dsg_planner.h"
#include "dsgx/planner/exploration.h"
#include "planner_factory.h"
#include "run_outputs.h"
#include "run_support.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct ExploreOptions {
  std::string scene;
  std::string out = "results/explore";
  std::string planner = "dsg";
  std::optional<double> budget_s;  // unset: exploration.budget_s
  std::uint64_t seed = 0;
};

int runExplore(const GlobalOptions& global, const ExploreOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  AppConfig cfg = loadAppConfig(global);
  const std::string scene_name = opt.scene.empty() ? defaultSceneName() : opt.scene;
  if (opt.budget_s) {
    if (!(*opt.budget_s > 0))
      throw InputError(fmt::format("--budget-s: {} is not a positive number of seconds", *opt.budget_s));
    cfg.exploration.budget_s = *opt.budget_s;
  } else if (cfg.exploration.budget_s == planner::ExplorationConfig{}.budget_s) {
    // Not set by the user: a bundled scene's own budget (scenes/index.json), if it has one.
    if (const auto b = mesh::findBundledScene(scene_name); b && b->budget_s > 0)
      cfg.exploration.budget_s = b->budget_s;
  }
  checkOutputFolder(opt.out);
  cfg.sensor.noise.seed = opt.seed;
  core::Timings timings;
  mesh::Scene scene;
  {
    core::ScopedTimer t(&timings, "mesh/import");
    scene = mesh::loadScene(scene_name, cfg.import);
  }
  if (!scene.ground_truth.start)
    throw InputError(fmt::format("scene '{}' has no start pose", scene.name));
  const mesh::StartPose start = *scene.ground_truth.start;
  if (!scene.ground_truth.footprint.empty() &&
      !scene.ground_truth.footprint.navigable(start.position.head<2>()))
    throw InputError(fmt::format("scene '{}': the start pose ({:.2f}, {:.2f}) is not in navigable "
                                 "free space", scene.name, start.position.x(), start.position.y()));
  std::unique_ptr<planner::Planner> planner = makePlanner(opt.planner, cfg, scene, opt.seed, &timings);
  builder::MappingSession session(scene, cfg.sensor, sessionConfig(cfg, scene), &timings);
  builder::SimulatedAgent agent(cfg.agent, {start.position.head<2>(), start.yaw_rad},
                                start.position.z());
  const bool gt_navigation = cfg.planner.navigation.mode == "ground_truth";
  planner::ExplorationLoop loop(cfg.exploration, session, agent, *planner,
                                plannerConfig(cfg, scene, opt.seed).clearance,
                                gt_navigation ? &scene.ground_truth : nullptr);
  planner::ExplorationResult result;
  {
    InterruptGuard guard;
    const auto budget_frames =
        static_cast<std::size_t>(cfg.exploration.budget_s * cfg.agent.frame_rate_hz);
    core::Progress progress(fmt::format("explore {} ({})", scene.name, planner->name()),
                            budget_frames, "frames");
    result = loop.run([&guard] { return guard.interrupted(); },
                      [&](double) { progress.update(session.frames()); });
    progress.finish();
    session.finish();
  }
  if (auto* dsg_planner = dynamic_cast<planner::DsgPlanner*>(planner.get()))
    dsg_planner->annotate(session.dsg().graph());

  RunReport report;
  report.planner = planner->name();
  report.seed = opt.seed;
  report.stop_reason = result.stop_reason;
  report.decision_time_s = result.decision_cpu_s;
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (const auto& g : result.goals) report.viewpoints.push_back({g.pose.xy, g.pose.yaw_rad});
  report.tour.push_back(agent.pose().xy);
  for (const auto& v : result.last_tour) report.tour.push_back(v.pose.xy);
  std::vector<double> cpu_ms;
  nlohmann::json decisions = nlohmann::json::array();
  for (const auto& d : result.decisions) {
    cpu_ms.push_back(d.cpu_s * 1e3);
    decisions.push_back({{"t_s", d.t_s}, {"cpu_ms", d.cpu_s * 1e3}, {"status", d.status},
                         {"message", d.message}, {"path_length_m", d.path_length_m}});
  }
  std::sort(cpu_ms.begin(), cpu_ms.end());
  report.extra = {
      {"budget_s", cfg.exploration.budget_s},
      {"navigation", cfg.planner.navigation.mode},
      {"decisions", result.decisions.size()},
      {"decision_ms", {{"median", cpu_ms.empty() ? 0.0 : cpu_ms[cpu_ms.size() / 2]},
                       {"max", cpu_ms.empty() ? 0.0 : cpu_ms.back()}}},
      {"decision_share_of_sim_time",
       session.lastTimeS() > 0 ? result.decision_cpu_s / session.lastTimeS() : 0.0},
      {"planner_upkeep_time_s", result.upkeep_cpu_s},
      {"decision_map_time_s", result.decision_map_cpu_s},
      {"decision_time_excluding_map_s", result.decision_cpu_s - result.decision_map_cpu_s},
      {"distance_m", agent.distanceTravelledM()},
      {"decision_log", decisions}};
  const fs::path dir(opt.out);
  const RunOutputs written = writeRunOutputs(dir, scene, session, cfg, report, timings);
  std::cout << describeRun(dir, written.summary, written.metrics);
  return result.stop_reason == "interrupted" ? kInterruptedExitCode : 0;
}

}  // namespace

void registerExploreCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("explore", "Explore a scene and build its scene graph");
  auto opt = std::make_shared<ExploreOptions>();
  cmd->add_option("--scene", opt->scene, "Bundled scene name or scene file (default: the default "
                                         "bundled scene)");
  cmd->add_option("--out", opt->out, "Output folder")->capture_default_str();
  cmd->add_option("--planner", opt->planner, "Exploration strategy")->capture_default_str();
  cmd->add_option("--budget-s", opt->budget_s,
                  "Simulated navigation time budget, s (default: the bundled scene's budget_s, "
                  "else exploration.budget_s)");
  cmd->add_option("--seed", opt->seed, "Random seed (sensor noise, viewpoint sampling, TSP)")
      ->capture_default_str();
  cmd->callback([&ctx, opt]() { ctx.action = [&ctx, opt]() { return runExplore(ctx.global, *opt); }; });
}

}  // namespace dsgx::app
