// SSMI's closed-form MI (planner/ssmi) on a realistic semantic octree: the first kFrames frames
// of the apartment's ground-truth tour, 640 x 480, integrated as the exploration loop does
// (SsmiPlanner::observe). Each iteration evaluates the poses of the whole tour (every tour pose
// with 8 headings, the published rays: every 50th pixel of the top half) twice, on
// run-length-encoded octree segments and per cell, and candidate paths (3 m straight legs from
// every tenth tour pose; the published pose sampling: the goal pose, heading of the last leg,
// plus one every pose_spacing_m back) the same two ways.
// Counters: rle_rays_per_s, cell_rays_per_s, rle_speedup (per-cell time / RLE time),
// rle_paths_per_s, cell_paths_per_s, max_rel_diff (|I_rle - I_cell| / I_cell, a check),
// integrate_ms (per frame), leaves. Times are the thread's CPU time. max_rel_diff is not 0
// because both stop a ray once P(reach) < 1e-4, per cell vs per run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <memory>
#include <numbers>

#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/render/sensor.h"
#include "dsgx/ssmi/ssmi_planner.h"

namespace dsgx::ssmi {
namespace {

constexpr int kFrames = 120;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;

// The calling thread's CPU time: the machine is shared, and decision time is CPU time too.
struct Clock {
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};
double secondsSince(double t0) { return Clock::now() - t0; }

struct Fixture {
  std::unique_ptr<SsmiPlanner> rle, cell;
  std::vector<planner::Pose2> poses;
  double floor_z = 0.0;
  double integrate_ms = 0.0;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture out;
    const mesh::Scene scene = mesh::loadScene("apartment_2bed", mesh::ImportConfig{});
    const render::SensorConfig sensor_config;
    const render::Sensor sensor(scene, sensor_config);
    const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
    out.floor_z = scene.ground_truth.start->position.z();
    SsmiCamera camera;
    camera.intrinsics = render::Intrinsics::fromConfig(sensor_config.camera);
    camera.max_range_m = sensor_config.camera.max_range_m;
    camera.camera_height_m = kCameraHeightM;
    camera.camera_pitch_rad = kPitchRad;
    SsmiConfig config;
    out.rle = std::make_unique<SsmiPlanner>(config, camera, SsmiNavigation{});
    config.use_rle = false;
    out.cell = std::make_unique<SsmiPlanner>(config, camera, SsmiNavigation{});
    const int frames = std::min<int>(kFrames, static_cast<int>(tour.size()));
    double integrate_s = 0.0;
    for (int i = 0; i < frames; ++i) {
      const auto& p = tour[static_cast<std::size_t>(i)];
      const Eigen::Vector3d eye(p.xy.x(), p.xy.y(), out.floor_z + kCameraHeightM);
      const render::Frame frame =
          sensor.render(render::sensorPose(eye, p.yaw_rad, kPitchRad), static_cast<std::uint64_t>(i));
      const auto t0 = Clock::now();
      out.rle->observe(frame);
      integrate_s += secondsSince(t0);
      out.cell->observe(frame);
    }
    out.integrate_ms = 1e3 * integrate_s / frames;
    for (const auto& p : tour) out.poses.push_back({p.xy, p.yaw_rad});
    return out;
  }();
  return f;
}

void BM_InformationRleVsPerCell(benchmark::State& state) {
  Fixture& f = fixture();
  double rle_s = 0, cell_s = 0, rle_path_s = 0, cell_path_s = 0, max_rel = 0;
  std::size_t rays = 0, paths = 0, path_rays = 0;
  for (auto _ : state) {
    for (const auto& p : f.poses)
      for (int k = 0; k < 8; ++k) {
        const planner::Pose2 pose{p.xy, p.yaw_rad + k * std::numbers::pi / 4};
        std::size_t n = 0;
        auto t0 = Clock::now();
        const double a = f.rle->poseInformation(pose, f.floor_z, &n);
        rle_s += secondsSince(t0);
        t0 = Clock::now();
        const double b = f.cell->poseInformation(pose, f.floor_z);
        cell_s += secondsSince(t0);
        benchmark::DoNotOptimize(a + b);
        rays += n;
        if (b > 0) max_rel = std::max(max_rel, std::abs(a - b) / b);
      }
    for (std::size_t i = 0; i < f.poses.size(); i += 10) {
      const auto& p = f.poses[i];
      const std::vector<Eigen::Vector2d> path{
          p.xy, p.xy + 3.0 * Eigen::Vector2d(std::cos(p.yaw_rad), std::sin(p.yaw_rad))};
      planner::Pose2 goal;
      std::size_t n = 0, m = 0;
      auto t0 = Clock::now();
      const double a = f.rle->pathInformation(path, f.floor_z, goal, n);
      rle_path_s += secondsSince(t0);
      t0 = Clock::now();
      const double b = f.cell->pathInformation(path, f.floor_z, goal, m);
      cell_path_s += secondsSince(t0);
      benchmark::DoNotOptimize(a + b);
      ++paths;
      path_rays += n;
    }
  }
  state.counters["rle_rays_per_s"] = static_cast<double>(rays) / rle_s;
  state.counters["cell_rays_per_s"] = static_cast<double>(rays) / cell_s;
  state.counters["rle_speedup"] = cell_s / rle_s;
  state.counters["rle_paths_per_s"] = static_cast<double>(paths) / rle_path_s;
  state.counters["cell_paths_per_s"] = static_cast<double>(paths) / cell_path_s;
  state.counters["rays_per_path"] = static_cast<double>(path_rays) / static_cast<double>(paths);
  state.counters["max_rel_diff"] = max_rel;
  state.counters["integrate_ms"] = f.integrate_ms;
  state.counters["leaves"] = static_cast<double>(f.rle->octree().stats().leaves);
}
BENCHMARK(BM_InformationRleVsPerCell)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace dsgx::ssmi

BENCHMARK_MAIN();
