// The objects layer per frame (ObjectExtractor::update: recluster the changed blocks near the
// sensor, match, merge, boxes, attach) beside VoxelMap::integrate of the same frames, on
// bundled scenes fed by the Embree sensor at 640x480 on 2 threads along the scene's ground-truth
// tour (every 2nd pose at 5 Hz; the app's camera height 1.0 m and pitch 0.2 rad).
//
// One iteration = the whole run. Counters: integrate_ms and objects_ms (per frame, median and
// mean), objects_over_integrate (ratio of the means), objects_max_ms (worst frame), obb_searches
// per frame (mean), object_nodes at the end; the Timings report splits the update into
// objects/cluster, objects/boxes and objects/attach.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <tbb/global_control.h>

#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/objects/object_extractor.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/sensor.h"

namespace dsgx::objects {
namespace {

constexpr int kThreads = 2;
constexpr std::size_t kStride = 2;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

void BM_Objects(benchmark::State& state, const std::string& scene_name, std::size_t max_frames) {
  mesh::Scene scene;
  try {
    scene = mesh::loadScene(scene_name, mesh::ImportConfig{});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, kThreads);
  const render::Sensor sensor(scene, render::SensorConfig{});
  const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
  const double floor_z = scene.ground_truth.start ? scene.ground_truth.start->position.z() : 0.0;
  std::vector<render::Frame> frames;
  for (std::size_t i = 0; i < tour.size() && frames.size() < max_frames; i += kStride) {
    const Eigen::Vector3d eye(tour[i].xy.x(), tour[i].xy.y(), floor_z + kCameraHeightM);
    frames.push_back(sensor.render(render::sensorPose(eye, tour[i].yaw_rad, kPitchRad), i));
  }
  for (auto _ : state) {
    core::Timings timings;
    places::VoxelMap map;
    dsg::SceneGraph graph;
    ObjectExtractor extractor;
    std::vector<double> integrate_s, objects_s;
    double searches = 0;
    for (const render::Frame& f : frames) {
      const auto t0 = Clock::now();
      map.integrate(f);
      integrate_s.push_back(since(t0));
      const auto t1 = Clock::now();
      const auto stats = extractor.update(map, graph, f.T_world_sensor.translation(), &timings);
      objects_s.push_back(since(t1));
      searches += static_cast<double>(stats.obb_searches);
    }
    auto& c = state.counters;
    c["frames"] = static_cast<double>(frames.size());
    c["integrate_ms"] = 1e3 * median(integrate_s);
    c["integrate_mean_ms"] = 1e3 * mean(integrate_s);
    c["objects_ms"] = 1e3 * median(objects_s);
    c["objects_mean_ms"] = 1e3 * mean(objects_s);
    c["objects_max_ms"] = 1e3 * *std::max_element(objects_s.begin(), objects_s.end());
    c["objects_over_integrate"] = mean(objects_s) / mean(integrate_s);
    c["obb_searches"] = searches / static_cast<double>(frames.size());
    c["object_nodes"] = static_cast<double>(extractor.objects().size());
    std::printf("%s: %zu frames\n%s", scene_name.c_str(), frames.size(), timings.report().c_str());
  }
}

}  // namespace
}  // namespace dsgx::objects

using dsgx::objects::BM_Objects;
BENCHMARK_CAPTURE(BM_Objects, studio, std::string("studio"), std::size_t{400})
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Objects, apartment_2bed, std::string("apartment_2bed"), std::size_t{400})
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
