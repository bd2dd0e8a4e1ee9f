// `dsgx map`: passive mapping. The robot follows a given trajectory (`--trajectory T.tum`, one
// frame per line: the camera poses `dsgx explore` writes, so mapping an exploration's
// trajectory again reproduces its map to millimetres: the file rounds poses) or its own exhaustive tour from the ground truth
// (`--tour`: every room, a full turn in place at each, and a look at each object no room
// viewpoint sees: render/tour_visibility.h) — the reference "exhaustive"
// DSG that explorers are compared with. Same sensor, front end and DSG stages as `dsgx explore`.
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/progress.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/render/tour_visibility.h"
#include "run_outputs.h"
#include "run_support.h"
#include "tum_trajectory.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct MapOptions {
  std::string scene;
  std::string trajectory;
  bool tour = false;
  std::string out = "results/map";
  std::uint64_t seed = 0;
};

// The camera poses to map from, with their times.
std::vector<builder::TrajectorySample> posesToMap(const MapOptions& opt, const mesh::Scene& scene,
                                                  const AppConfig& cfg) {
  if (!opt.trajectory.empty()) return readTumTrajectory(opt.trajectory);
  const auto tour = render::sceneTour(scene, cfg.tour, cfg.sensor.camera, cfg.agent.camera_height_m,
                                      cfg.agent.camera_pitch_rad);
  const double floor_z = scene.ground_truth.start->position.z();
  std::vector<builder::TrajectorySample> out;
  out.reserve(tour.size());
  for (const auto& p : tour)
    out.push_back({p.t_s, render::sensorPose({p.xy.x(), p.xy.y(), floor_z + cfg.agent.camera_height_m},
                                             p.yaw_rad, cfg.agent.camera_pitch_rad - p.tilt_up_rad)});
  return out;
}

int runMap(const GlobalOptions& global, const MapOptions& opt) {
  if (opt.tour == !opt.trajectory.empty())
    throw InputError("dsgx map: give exactly one of --trajectory FILE and --tour");
  const auto wall_start = std::chrono::steady_clock::now();
  AppConfig cfg = loadAppConfig(global);
  checkOutputFolder(opt.out);
  cfg.sensor.noise.seed = opt.seed;
  core::Timings timings;
  mesh::Scene scene;
  {
    core::ScopedTimer t(&timings, "mesh/import");
    scene = mesh::loadScene(opt.scene.empty() ? defaultSceneName() : opt.scene, cfg.import);
  }
  const auto poses = posesToMap(opt, scene, cfg);
  if (poses.empty()) throw InputError("dsgx map: the trajectory has no pose");
  builder::MappingSession session(scene, cfg.sensor, sessionConfig(cfg, scene), &timings);

  RunReport report;
  report.planner = opt.tour ? "exhaustive_tour" : "trajectory";
  report.seed = opt.seed;
  report.stop_reason = opt.tour ? "tour_completed" : "trajectory_completed";
  {
    InterruptGuard guard;
    core::Progress progress(fmt::format("map {}", scene.name), poses.size(), "frames");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (guard.interrupted()) {
        report.stop_reason = "interrupted";
        break;
      }
      session.processPose(poses[i].T_world_sensor, builder::robotPoseOf(poses[i].T_world_sensor),
                          poses[i].t_s);
      progress.update(i + 1);
    }
    progress.finish();
    session.finish();
  }
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const fs::path dir(opt.out);
  const RunOutputs written = writeRunOutputs(dir, scene, session, cfg, report, timings);
  std::cout << describeRun(dir, written.summary, written.metrics);
  return report.stop_reason == "interrupted" ? kInterruptedExitCode : 0;
}

}  // namespace

void registerMapCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("map", "Map a scene passively along a trajectory or the "
                                         "ground-truth tour and build its scene graph");
  auto opt = std::make_shared<MapOptions>();
  cmd->add_option("--scene", opt->scene, "Bundled scene name or scene file (default: the default "
                                         "bundled scene)");
  cmd->add_option("--trajectory", opt->trajectory,
                  "TUM file of camera poses (t x y z qx qy qz qw), one frame per line");
  cmd->add_flag("--tour", opt->tour, "Follow the exhaustive ground-truth tour of every room");
  cmd->add_option("--out", opt->out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Random seed (sensor noise)")->capture_default_str();
  cmd->callback([&ctx, opt]() { ctx.action = [&ctx, opt]() { return runMap(ctx.global, *opt); }; });
}

}  // namespace dsgx::app
