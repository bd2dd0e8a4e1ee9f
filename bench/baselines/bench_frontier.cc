// Voxel-frontier extraction (baselines/frontier_voxels.h) per map update on the office: the map
// is built through render::Sensor + places::FrontEnd along the first kWarmupFrames frames of
// the office's ground-truth tour; then, for each of kMeasuredFrames further frames, the
// incremental update of an extractor that saw every earlier frame, beside a full re-extraction
// of the same map (the baseline, measured in the same run), and the clustering of the result.
// Counters (means over the measured frames): incremental_ms, full_ms, full_over_incremental,
// cluster_ms, frontier_voxels, clusters, blocks_extracted, blocks_total, mismatch (1 if the
// incremental set ever differed from the full one). BM_FrontierLayerVsFreshClustering: the
// DSG's frontier nodes, below.
#include <benchmark/benchmark.h>

#include <chrono>

#include "dsgx/places/frontier_layer.h"
#include "dsgx/places/frontier_voxels.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"
#include "dsgx/places/front_end.h"
#include "dsgx/render/camera.h"
#include "dsgx/render/sensor.h"

namespace dsgx::baselines {
using places::FrontierConfig;
using places::FrontierExtractor;
using places::FrontierUpdateStats;
using places::clusterFrontiers;
namespace {

constexpr int kWarmupFrames = 200;
constexpr int kMeasuredFrames = 30;
constexpr double kCameraHeightM = 1.0;
constexpr double kPitchRad = 0.2;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Renders tour pose i (camera kCameraHeightM above floor_z_m, pitched kPitchRad) into the map.
template <class Tour>
void integrateTourFrame(places::FrontEnd& front_end, const render::Sensor& sensor,
                        const Tour& tour, int i, double floor_z_m) {
  const auto& p = tour[static_cast<std::size_t>(i)];
  const Eigen::Vector3d eye(p.xy.x(), p.xy.y(), floor_z_m + kCameraHeightM);
  front_end.processFrame(sensor.render(render::sensorPose(eye, p.yaw_rad, kPitchRad),
                                       static_cast<std::uint64_t>(i)));
}

void BM_FrontierIncrementalVsFull(benchmark::State& state) {
  const mesh::Scene scene = mesh::loadScene("office_600", mesh::ImportConfig{});
  const render::Sensor sensor(scene, render::SensorConfig{});
  const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
  const double floor_z = scene.ground_truth.start->position.z();
  const FrontierConfig config;
  for (auto _ : state) {
    places::FrontEnd front_end;
    FrontierExtractor incremental(config);
    double inc_ms = 0, full_ms = 0, cluster_ms = 0, voxels = 0, clusters = 0, blocks = 0, total = 0;
    bool mismatch = false;
    const int frames = std::min<int>(kWarmupFrames + kMeasuredFrames, static_cast<int>(tour.size()));
    for (int i = 0; i < frames; ++i) {
      integrateTourFrame(front_end, sensor, tour, i, floor_z);
      const auto t_inc = Clock::now();
      const FrontierUpdateStats s = incremental.update(front_end.map(), floor_z);
      const double inc = msSince(t_inc);
      if (i < kWarmupFrames) continue;
      const std::vector<places::GlobalIndex> inc_voxels = incremental.voxels();
      const auto t_full = Clock::now();
      const std::vector<places::GlobalIndex> full = extractAllFrontiers(front_end.map(), config, floor_z);
      full_ms += msSince(t_full);
      inc_ms += inc;
      const auto t_cluster = Clock::now();
      const auto cl = clusterFrontiers(inc_voxels, front_end.map().geometry(),
                                       config.max_cluster_voxels, config.min_cluster_voxels);
      cluster_ms += msSince(t_cluster);
      voxels += static_cast<double>(inc_voxels.size());
      clusters += static_cast<double>(cl.size());
      blocks += static_cast<double>(s.blocks_extracted);
      total += static_cast<double>(s.blocks_total);
      mismatch = mismatch || full != inc_voxels;
    }
    const double n = frames - kWarmupFrames;
    state.counters["incremental_ms"] = inc_ms / n;
    state.counters["full_ms"] = full_ms / n;
    state.counters["full_over_incremental"] = full_ms / inc_ms;
    state.counters["cluster_ms"] = cluster_ms / n;
    state.counters["frontier_voxels"] = voxels / n;
    state.counters["clusters"] = clusters / n;
    state.counters["blocks_extracted"] = blocks / n;
    state.counters["blocks_total"] = total / n;
    state.counters["mismatch"] = mismatch ? 1 : 0;
  }
}
BENCHMARK(BM_FrontierIncrementalVsFull)->Iterations(1)->Unit(benchmark::kSecond);

// The DSG's frontier nodes (places/frontier_layer.h, in the DSG planner's driving band): per
// measured frame, FrontierLayer::update (incremental extraction, incremental clustering, the
// nodes written into a graph) beside the baseline of the same run, a full extraction and a
// fresh clusterFrontiers of the same map. Counters: layer_ms, fresh_ms, fresh_over_layer,
// clusters, components_kept_share, mismatch (1 if the layer's clusters ever differed).
void BM_FrontierLayerVsFreshClustering(benchmark::State& state) {
  const mesh::Scene scene = mesh::loadScene("office_600", mesh::ImportConfig{});
  const render::Sensor sensor(scene, render::SensorConfig{});
  const auto tour = mesh::groundTruthTour(scene.ground_truth, mesh::TourConfig{});
  const double floor_z = scene.ground_truth.start->position.z();
  const places::FrontierLayerConfig config;  // 0.3-1.2 m, clusters of 5-200 voxels
  FrontierConfig voxel_config;
  voxel_config.min_height_m = config.min_height_m;
  voxel_config.max_height_m = config.max_height_m;
  for (auto _ : state) {
    places::FrontEnd front_end;
    places::FrontierLayer layer(config);
    dsg::SceneGraph graph;
    double layer_ms = 0, fresh_ms = 0, clusters = 0, kept = 0, components = 0;
    bool mismatch = false;
    const int frames = std::min<int>(kWarmupFrames + kMeasuredFrames, static_cast<int>(tour.size()));
    for (int i = 0; i < frames; ++i) {
      integrateTourFrame(front_end, sensor, tour, i, floor_z);
      const auto t_layer = Clock::now();
      const places::FrontierLayerStats s = layer.update(front_end.map(), floor_z, graph, 0);
      const double ms = msSince(t_layer);
      if (i < kWarmupFrames) continue;
      layer_ms += ms;
      const auto t_fresh = Clock::now();
      const auto fresh = clusterFrontiers(extractAllFrontiers(front_end.map(), voxel_config, floor_z),
                                          front_end.map().geometry(), config.max_cluster_voxels,
                                          config.min_cluster_voxels);
      fresh_ms += msSince(t_fresh);
      clusters += static_cast<double>(fresh.size());
      kept += static_cast<double>(s.components_kept);
      components += static_cast<double>(s.components);
      mismatch = mismatch || s.nodes != fresh.size();
      for (std::size_t k = 0; k < fresh.size() && !mismatch; ++k) {
        const places::FrontierCluster* c = layer.findCluster(places::frontierNodeId(k));
        mismatch = c == nullptr || c->voxels != fresh[k].voxels;
      }
    }
    const double n = frames - kWarmupFrames;
    state.counters["layer_ms"] = layer_ms / n;
    state.counters["fresh_ms"] = fresh_ms / n;
    state.counters["fresh_over_layer"] = fresh_ms / layer_ms;
    state.counters["clusters"] = clusters / n;
    state.counters["components_kept_share"] = components > 0 ? kept / components : 0.0;
    state.counters["mismatch"] = mismatch ? 1 : 0;
  }
}
BENCHMARK(BM_FrontierLayerVsFreshClustering)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace dsgx::baselines
BENCHMARK_MAIN();
