// The weighted-entropy utility (planner/utility.h) on a realistic map: the default apartment
// mapped through render::Sensor + places::FrontEnd + places::PlaceExtractor along the first
// frames of its ground-truth tour. After a warm-up, for each further frame: the incremental
// update of an evaluator that saw every earlier frame, beside a full evaluation (a fresh
// evaluator) of the same graph and map. One iteration = the whole run. Counters (means over
// the measured frames): full_ms, incremental_ms, full_over_incremental, regions,
// recomputed (regions recomputed per incremental update), candidates, and mismatch (1 if an
// incremental value ever differed from the full one).
#include <benchmark/benchmark.h>

#include <chrono>

#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/front_end.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/planner/utility.h"
#include "dsgx/render/camera.h"
#include "dsgx/render/sensor.h"

namespace dsgx::planner {
namespace {

constexpr int kWarmupFrames = 40;
constexpr int kMeasuredFrames = 20;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void BM_UtilityFullVsIncremental(benchmark::State& state) {
  const mesh::Scene scene = mesh::loadScene("apartment_2bed", mesh::ImportConfig{});
  const render::Sensor sensor(scene, render::SensorConfig{});
  const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
  const double floor_z = scene.ground_truth.start->position.z();
  for (auto _ : state) {
    places::FrontEnd front_end;
    places::PlaceExtractor extractor;
    dsg::SceneGraph graph;
    UtilityEvaluator incremental;
    double full_ms = 0, inc_ms = 0, regions = 0, recomputed = 0, candidates = 0;
    bool mismatch = false;
    const int frames = std::min<int>(kWarmupFrames + kMeasuredFrames, static_cast<int>(tour.size()));
    for (int i = 0; i < frames; ++i) {
      const auto& p = tour[static_cast<std::size_t>(i)];
      const Eigen::Vector3d eye(p.xy.x(), p.xy.y(), floor_z + kCameraHeightM);
      front_end.processFrame(sensor.render(render::sensorPose(eye, p.yaw_rad, kPitchRad),
                                           static_cast<std::uint64_t>(i)));
      extractor.update(front_end.esdf(), graph, eye);
      const auto t_inc = Clock::now();
      const UtilityUpdateStats s = incremental.update(graph, front_end.map());
      const double inc = msSince(t_inc);
      if (i < kWarmupFrames) continue;
      UtilityEvaluator full;
      const auto t_full = Clock::now();
      full.update(graph, front_end.map());
      full_ms += msSince(t_full);
      inc_ms += inc;
      regions += static_cast<double>(s.regions);
      recomputed += static_cast<double>(s.regions_recomputed);
      candidates += static_cast<double>(full.candidates().size());
      mismatch = mismatch || full.total() != incremental.total();
    }
    const double n = frames - kWarmupFrames;
    state.counters["full_ms"] = full_ms / n;
    state.counters["incremental_ms"] = inc_ms / n;
    state.counters["full_over_incremental"] = full_ms / inc_ms;
    state.counters["regions"] = regions / n;
    state.counters["recomputed"] = recomputed / n;
    state.counters["candidates"] = candidates / n;
    state.counters["mismatch"] = mismatch ? 1 : 0;
  }
}
BENCHMARK(BM_UtilityFullVsIncremental)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace dsgx::planner

BENCHMARK_MAIN();
