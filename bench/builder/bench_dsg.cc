// The scene-graph back end on the bundled office (600 m²): the per-frame DSG update (places +
// objects + agent + rooms, builder::DsgBuilder through builder::MappingSession) beside the
// front end's time on the same frames, and writing the office's DSG with its mesh as Spark-DSG
// JSON beside nlohmann-json serialising the same document tree (the JSON library's own speed).
//
// One iteration of BM_DsgUpdateOffice = mapping along the first kFrames frames of the office's
// ground-truth tour (5 Hz, 1 m/s). Counters: dsg_median_ms, dsg_max_ms, fe_median_ms,
// dsg_over_fe (median DSG / median front end), places, objects, rooms.
// BM_DsgJsonWrite: dsgx's writer (dumpDsg, graph -> text) in MB/s beside nlohmann's dump of
// the parsed document (tree -> text); ours_over_dump_time = ratio of times.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include <nlohmann/json.hpp>

#include "dsgx/builder/mapping_session.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_tour.h"
#include "dsgx/mesh/scene_io.h"

namespace dsgx::builder {
namespace {

constexpr std::size_t kFrames = 600;  // 2 minutes of the tour

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Mapped {
  mesh::Scene scene;
  std::unique_ptr<MappingSession> session;
};

Mapped& office() {
  static Mapped m = [] {
    Mapped out;
    out.scene = mesh::loadScene("office_600", {});
    out.session = std::make_unique<MappingSession>(out.scene, render::SensorConfig{}, SessionConfig{});
    const auto tour = mesh::groundTruthTour(out.scene.ground_truth, {});
    const double floor_z = out.scene.ground_truth.start->position.z();
    const AgentConfig agent;
    for (std::size_t i = 0; i < std::min(kFrames, tour.size()); ++i) {
      const auto& p = tour[i];
      out.session->processPose(
          render::sensorPose({p.xy.x(), p.xy.y(), floor_z + agent.camera_height_m}, p.yaw_rad,
                             agent.camera_pitch_rad),
          {p.xy, p.yaw_rad}, p.t_s);
    }
    out.session->finish();
    return out;
  }();
  return m;
}

void BM_DsgUpdateOffice(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(office().session.get());
  const MappingSession& s = *office().session;
  std::vector<double> dsg, fe;
  for (const auto& f : s.frameTimings()) {
    dsg.push_back(f.dsg_s * 1e3);
    fe.push_back(f.front_end_s * 1e3);
  }
  const auto& g = s.dsg().graph();
  state.counters["frames"] = static_cast<double>(dsg.size());
  state.counters["dsg_median_ms"] = median(dsg);
  state.counters["dsg_max_ms"] = dsg.empty() ? 0.0 : *std::max_element(dsg.begin(), dsg.end());
  state.counters["fe_median_ms"] = median(fe);
  state.counters["dsg_over_fe"] = median(dsg) / std::max(1e-9, median(fe));
  state.counters["places"] = static_cast<double>(g.numNodes(dsg::layout::kPlaceLayer));
  state.counters["rooms"] = static_cast<double>(g.numNodes(dsg::layout::kRoomLayer));
  state.counters["objects"] = static_cast<double>(s.dsg().objectExtractor().objects().size());
}
BENCHMARK(BM_DsgUpdateOffice)->Iterations(1)->Unit(benchmark::kMillisecond);

dsg::SceneGraph& graphWithMesh() {
  static dsg::SceneGraph g = [] {
    const MappingSession& s = *office().session;
    dsg::SceneGraph out = s.dsg().graph();
    const auto m = s.frontEnd().mesh();
    dsg::DsgMesh mesh;
    for (const auto& v : m.vertices) mesh.points.push_back(v.cast<double>());
    for (const auto& c : m.colors) mesh.colors.push_back({c[0], c[1], c[2], 255});
    for (const auto c : m.classes) mesh.labels.push_back(c);
    for (const auto& t : m.triangles) mesh.faces.push_back({t[0], t[1], t[2]});
    out.setMesh(std::move(mesh));
    return out;
  }();
  return g;
}

// dsgx's writer (graph -> text), and nlohmann-json dumping the same document tree (the JSON
// library's own serialisation, the floor for any writer built on it) timed in the same run.
void BM_DsgJsonWrite(benchmark::State& state) {
  const dsg::SceneGraph& g = graphWithMesh();
  dsg::WriteOptions options;
  options.with_mesh = true;
  std::size_t bytes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const std::string text = dsg::dumpDsg(g, options);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  const double ours_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
      static_cast<double>(state.iterations());
  const nlohmann::json doc = nlohmann::json::parse(dsg::dumpDsg(g, options));
  const auto t1 = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < state.iterations(); ++i) {
    const std::string text = doc.dump(options.indent);
    benchmark::DoNotOptimize(text.data());
  }
  const double base_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() /
      static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes * state.iterations()));
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["ours_MB_s"] = static_cast<double>(bytes) / 1e6 / ours_s;
  state.counters["nlohmann_dump_MB_s"] = static_cast<double>(bytes) / 1e6 / base_s;
  state.counters["ours_over_dump_time"] = ours_s / base_s;
}
BENCHMARK(BM_DsgJsonWrite)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace dsgx::builder

BENCHMARK_MAIN();
