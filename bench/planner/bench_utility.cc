// The weighted-entropy utility (planner/utility.h) on realistic maps: a scene mapped through
// render::Sensor + places::FrontEnd + places::PlaceExtractor along the first frames of its
// ground-truth tour. After a warm-up of kWarmupFrames frames, the map advances by `stride`
// frames (1 = every frame; 5 = the exploration loop's ~1 Hz shouldReplan poll at 5 frames per
// simulated second), then an evaluator that saw every earlier update is updated, beside a full
// evaluation (a fresh evaluator) of the same graph and map. One iteration = the whole run.
// Args: scene (0 = apartment_2bed, 1 = office_600), stride.
// Times are thread CPU times. Counters (means over the kMeasuredUpdates measured updates): full_ms, incremental_ms,
// full_over_incremental, regions, recomputed (regions whose sum changed per incremental
// update), rebuilt (regions whose voxel lists were rebuilt: geometry changed), blocks (occupancy blocks whose voxel codes were recomputed), voxels (voxels re-read),
// candidates, segments (potential-edge segments cached), segment_checks (of which whose
// blocking was re-read), segments_built (of which new), and mismatch (1 if an incremental value ever differed from the full one).
#include <benchmark/benchmark.h>

#include <ctime>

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
constexpr int kMeasuredUpdates = 12;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;
const char* const kScenes[] = {"apartment_2bed", "office_600"};

// The calling thread's CPU time [ms], as the exploration loop measures decisions (the
// evaluator is single-threaded; wall time on a shared machine would count others' work).
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

void BM_UtilityFullVsIncremental(benchmark::State& state) {
  const std::string name = kScenes[state.range(0)];
  const int stride = static_cast<int>(state.range(1));
  const mesh::Scene scene = mesh::loadScene(name, mesh::ImportConfig{});
  const render::Sensor sensor(scene, render::SensorConfig{});
  const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
  const double floor_z = scene.ground_truth.start->position.z();
  state.SetLabel(name + " stride " + std::to_string(stride));
  for (auto _ : state) {
    places::FrontEnd front_end;
    places::PlaceExtractor extractor;
    dsg::SceneGraph graph;
    UtilityEvaluator incremental;
    double full_ms = 0, inc_ms = 0, regions = 0, recomputed = 0, rebuilt = 0, blocks = 0, voxels = 0,
           candidates = 0, segments = 0, checks = 0, built = 0;
    bool mismatch = false;
    const int frames = std::min<int>(kWarmupFrames + kMeasuredUpdates * stride,
                                     static_cast<int>(tour.size()));
    int measured = 0;
    for (int i = 0; i < frames; ++i) {
      const auto& p = tour[static_cast<std::size_t>(i)];
      const Eigen::Vector3d eye(p.xy.x(), p.xy.y(), floor_z + kCameraHeightM);
      front_end.processFrame(sensor.render(render::sensorPose(eye, p.yaw_rad, kPitchRad),
                                           static_cast<std::uint64_t>(i)));
      extractor.update(front_end.esdf(), graph, eye);
      const bool warm = i + 1 >= kWarmupFrames;
      if (warm && (i + 1 - kWarmupFrames) % stride != 0) continue;  // between two polls
      const double t_inc = threadCpuMs();
      const UtilityUpdateStats s = incremental.update(graph, front_end.map());
      const double inc = threadCpuMs() - t_inc;
      if (i + 1 == kWarmupFrames || !warm) continue;
      UtilityEvaluator full;
      const double t_full = threadCpuMs();
      full.update(graph, front_end.map());
      full_ms += threadCpuMs() - t_full;
      inc_ms += inc;
      ++measured;
      regions += static_cast<double>(s.regions);
      recomputed += static_cast<double>(s.regions_recomputed);
      rebuilt += static_cast<double>(s.regions_rebuilt);
      blocks += static_cast<double>(s.blocks_recomputed);
      voxels += static_cast<double>(s.voxels_visited);
      segments += static_cast<double>(s.segments);
      checks += static_cast<double>(s.segment_checks);
      built += static_cast<double>(s.segments_built);
      candidates += static_cast<double>(full.candidates().size());
      mismatch = mismatch || full.total() != incremental.total();
    }
    const double n = std::max(1, measured);
    state.counters["full_ms"] = full_ms / n;
    state.counters["incremental_ms"] = inc_ms / n;
    state.counters["full_over_incremental"] = inc_ms > 0 ? full_ms / inc_ms : 0.0;
    state.counters["regions"] = regions / n;
    state.counters["recomputed"] = recomputed / n;
    state.counters["rebuilt"] = rebuilt / n;
    state.counters["blocks"] = blocks / n;
    state.counters["voxels"] = voxels / n;
    state.counters["candidates"] = candidates / n;
    state.counters["segments"] = segments / n;
    state.counters["segment_checks"] = checks / n;
    state.counters["segments_built"] = built / n;
    state.counters["mismatch"] = mismatch ? 1 : 0;
  }
}
BENCHMARK(BM_UtilityFullVsIncremental)
    ->Args({0, 1})
    ->Args({0, 5})
    ->Args({1, 1})
    ->Args({1, 5})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace dsgx::planner

BENCHMARK_MAIN();
