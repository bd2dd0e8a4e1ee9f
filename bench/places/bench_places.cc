// The places layer (PlaceExtractor::update) per frame on a bundled scene's ground-truth tour,
// beside the GVD update (and the whole ESDF + GVD update) of the same frames. The voxel map
// runs at 0.10 m voxels, fed by the Embree sensor at 640x480; each frame is integrated, the
// ESDF / GVD updated on the changed TSDF blocks, then the places, as in the mapping loop.
// Wall times come from the components' own timers; on a shared machine the thread CPU times
// (cpu_*) are the fairer comparison, as both run on the calling thread.
//
// One iteration = the whole tour (at most kMaxFrames frames, evenly subsampled). Counters:
//   place_ms, gvd_ms, esdf_gvd_ms: per-frame medians; place_mean_ms, gvd_mean_ms: means;
//   place_over_gvd, place_over_esdf_gvd: ratios of the means (wall);
//   cpu_place_ms, cpu_esdf_gvd_ms, cpu_place_over_esdf_gvd: thread CPU time means and ratio;
//   region_cells, region_voxels: mean cells / GVD voxels re-extracted per update;
//   places, place_edges: the final graph; batch_ms: one extractAll of the final GVD.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/esdf_integrator.h"
#include "dsgx/places/place_extractor.h"
#include "dsgx/places/voxel_map.h"
#include "dsgx/render/sensor.h"

namespace dsgx::places {
namespace {

constexpr std::size_t kMaxFrames = 150;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double threadCpuS() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double timerTotal(const core::Timings& t, const std::string& name) {
  const auto snap = t.snapshot();
  const auto it = snap.find(name);
  return it == snap.end() ? 0.0 : it->second.total_s;
}

void runTour(benchmark::State& state, const std::string& scene_name) {
  std::optional<mesh::Scene> scene;
  try {
    scene = mesh::loadScene(scene_name, mesh::ImportConfig{});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const mesh::GroundTruth& gt = scene->ground_truth;
  const auto tour = mesh::groundTruthTour(gt, mesh::TourConfig{});
  const double floor_z = gt.start ? gt.start->position.z() : 0.0;
  const std::size_t stride = std::max<std::size_t>(1, (tour.size() + kMaxFrames - 1) / kMaxFrames);
  const render::Sensor sensor(*scene, render::SensorConfig{});
  MapConfig mc;
  mc.voxel_size_m = 0.10;

  for (auto _ : state) {
    core::Timings timings;
    VoxelMap map(mc);
    EsdfIntegrator esdf(map.geometry(), EsdfConfig{}, &timings);
    PlaceExtractor extractor;
    dsg::SceneGraph graph;
    std::vector<double> place_s, gvd_s, esdf_gvd_s, cpu_place_s, cpu_esdf_s;
    double cells = 0.0, voxels = 0.0;
    for (std::size_t i = 0; i < tour.size(); i += stride) {
      const Eigen::Vector3d eye(tour[i].xy.x(), tour[i].xy.y(), floor_z + kCameraHeightM);
      const render::Frame frame = sensor.render(render::sensorPose(eye, tour[i].yaw_rad, kPitchRad), i);
      map.integrate(frame);
      const std::vector<BlockIndex> blocks = updatedBlocks(map.tsdf());
      const double gvd_before = timerTotal(timings, "places/gvd_update");
      const double esdf_before = timerTotal(timings, "places/esdf_update");
      double cpu = threadCpuS();
      esdf.update(map.tsdf(), blocks);
      cpu_esdf_s.push_back(threadCpuS() - cpu);
      for (const BlockIndex& b : blocks) map.tsdf().findBlock(b)->updated = false;
      gvd_s.push_back(timerTotal(timings, "places/gvd_update") - gvd_before);
      esdf_gvd_s.push_back(timerTotal(timings, "places/esdf_update") - esdf_before + gvd_s.back());
      // The robot's footprint, as DsgBuilder feeds it (dsg.footprint.radius_m's default).
      extractor.addFootprint({tour[i].xy.x(), tour[i].xy.y(), floor_z}, 0.2);
      cpu = threadCpuS();
      const PlaceUpdateStats ps = extractor.update(esdf, graph, eye, i);
      cpu_place_s.push_back(threadCpuS() - cpu);
      place_s.push_back(ps.elapsed_s);
      cells += static_cast<double>(ps.region_cells);
      voxels += static_cast<double>(ps.candidate_voxels);
    }
    dsg::SceneGraph batch;
    PlaceExtractor batch_extractor;
    const double batch_s = batch_extractor.extractAll(esdf, batch).elapsed_s;
    const double n = static_cast<double>(place_s.size());
    state.counters["frames"] = n;
    state.counters["place_ms"] = 1e3 * median(place_s);
    state.counters["gvd_ms"] = 1e3 * median(gvd_s);
    state.counters["esdf_gvd_ms"] = 1e3 * median(esdf_gvd_s);
    state.counters["place_mean_ms"] = 1e3 * mean(place_s);
    state.counters["gvd_mean_ms"] = 1e3 * mean(gvd_s);
    state.counters["place_over_gvd"] = mean(place_s) / std::max(1e-12, mean(gvd_s));
    state.counters["place_over_esdf_gvd"] = mean(place_s) / std::max(1e-12, mean(esdf_gvd_s));
    state.counters["cpu_place_ms"] = 1e3 * mean(cpu_place_s);
    state.counters["cpu_esdf_gvd_ms"] = 1e3 * mean(cpu_esdf_s);
    state.counters["cpu_place_over_esdf_gvd"] = mean(cpu_place_s) / std::max(1e-12, mean(cpu_esdf_s));
    state.counters["region_cells"] = cells / n;
    state.counters["region_voxels"] = voxels / n;
    state.counters["places"] = static_cast<double>(graph.numNodes(dsg::layout::kPlaceLayer));
    state.counters["place_edges"] =
        static_cast<double>(graph.intraLayerEdges(dsg::layout::kPlaceLayer).size());
    state.counters["batch_ms"] = 1e3 * batch_s;
    std::printf("%s: %zu frames, %zu places; place update mean %.2f ms vs GVD %.2f ms (ratio %.2f), "
                "vs ESDF + GVD %.2f ms (ratio %.2f); thread CPU: places %.2f ms vs ESDF + GVD %.2f ms "
                "(ratio %.2f); batch extraction %.1f ms\n",
                scene_name.c_str(), place_s.size(), graph.numNodes(dsg::layout::kPlaceLayer),
                1e3 * mean(place_s), 1e3 * mean(gvd_s), mean(place_s) / std::max(1e-12, mean(gvd_s)),
                1e3 * mean(esdf_gvd_s), mean(place_s) / std::max(1e-12, mean(esdf_gvd_s)),
                1e3 * mean(cpu_place_s), 1e3 * mean(cpu_esdf_s),
                mean(cpu_place_s) / std::max(1e-12, mean(cpu_esdf_s)), 1e3 * batch_s);
  }
}

void BM_PlacesStudio(benchmark::State& state) { runTour(state, "studio"); }
void BM_PlacesApartment(benchmark::State& state) { runTour(state, "apartment_2bed"); }
BENCHMARK(BM_PlacesStudio)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_PlacesApartment)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace dsgx::places

BENCHMARK_MAIN();
