#include "run_outputs.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "coverage_plot.h"
#include "dsgx/core/io.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/eval/observed_floor.h"
#include "dsgx/version.h"
#include "tum_trajectory.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

eval::ObservedMesh observedMesh(const places::SemanticMesh& m) {
  eval::ObservedMesh out;
  out.vertices.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.vertices.push_back(v.cast<double>());
  out.faces = m.triangles;
  out.classes = m.classes;  // SemanticVoxel::kNoClass == ObservedMesh::kUnlabelled
  return out;
}

dsg::DsgMesh dsgMesh(const places::SemanticMesh& m) {
  dsg::DsgMesh out;
  out.points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.points.push_back(v.cast<double>());
  for (const auto& c : m.colors) out.colors.push_back({c[0], c[1], c[2], 255});
  for (const auto c : m.classes)
    out.labels.push_back(c == eval::ObservedMesh::kUnlabelled ? dsg::kNoSemanticLabel : c);
  for (const auto& t : m.triangles) out.faces.push_back({t[0], t[1], t[2]});
  return out;
}

std::string coverageCsv(const std::vector<builder::CoverageSample>& samples) {
  std::string csv = "t_s,observed_volume_m3,objects,rooms,places\n";
  for (const auto& s : samples)
    csv += fmt::format("{:.3f},{:.4f},{},{},{}\n", s.t_s, s.observed_volume_m3, s.objects, s.rooms,
                       s.places);
  return csv;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

RunOutputs writeRunOutputs(const fs::path& dir, const mesh::Scene& scene,
                                 const builder::MappingSession& session, const AppConfig& config,
                                 const RunReport& report, core::Timings& timings) {
  core::ScopedTimer timer(&timings, "app/write_outputs");
  fs::create_directories(dir);
  const places::SemanticMesh mesh = session.frontEnd().mesh();
  dsg::SceneGraph graph = session.dsg().graph();
  if (config.output.dsg_with_mesh) graph.setMesh(dsgMesh(mesh));
  dsg::WriteOptions options;
  options.with_mesh = config.output.dsg_with_mesh;
  options.scene = {{"name", scene.name}};
  options.config = config::dumpConfig(config);
  dsg::writeDsg(graph, dir / "dsg.json", options);
  session.frontEnd().writeMeshPly(dir / "mesh.ply");

  std::string tum;
  for (const auto& s : session.trajectory()) tum += tumLine(s.t_s, s.T_world_sensor);
  core::writeFileAtomic(dir / "trajectory.tum", tum);

  const eval::ObservedFloor floor =
      eval::observeFloor(observedMesh(mesh), scene.ground_truth, config.eval);
  const eval::DsgMetrics metrics =
      eval::evaluateDsg(session.dsg().graph(), scene.ground_truth, floor, config.eval, &timings);
  core::writeFileAtomic(dir / "metrics.json", metrics.toJson().dump(2) + "\n");

  core::writeFileAtomic(dir / "coverage.csv", coverageCsv(session.coverage()));
  writeCoveragePlot(session.coverage(), scene.name + " — " + report.planner, dir / "coverage.png");

  PlanOverlay overlay = overlayFromDsg(session.dsg().graph());
  overlay.mesh_vertices = mesh.vertices;
  overlay.mesh_classes = mesh.classes;
  overlay.trajectory.clear();
  for (const auto& s : session.trajectory())
    overlay.trajectory.push_back(s.T_world_sensor.translation().head<2>());
  overlay.viewpoints = report.viewpoints;
  overlay.tour = report.tour;
  writePlanImage(scene, dir / "map.png", config.output.map_px_per_m, &overlay);

  std::vector<double> dsg_ms, fe_ms;
  for (const auto& f : session.frameTimings()) {
    dsg_ms.push_back(f.dsg_s * 1e3);
    fe_ms.push_back(f.front_end_s * 1e3);
  }
  const dsg::SceneGraph& g = session.dsg().graph();
  nlohmann::json summary = {
      {"scene", scene.name},
      {"planner", report.planner},
      {"seed", report.seed},
      {"sim_time_s", session.lastTimeS()},
      {"wall_time_s", report.wall_time_s},
      {"decision_time_s", report.decision_time_s},
      {"frames", session.frames()},
      {"stop_reason", report.stop_reason},
      {"dsgx_version", kVersion},
      {"observed_voxels", session.frontEnd().map().observedVoxelCount()},
      {"memory_bytes", session.frontEnd().memoryBytes()},
      {"mesh_vertices", mesh.vertices.size()},
      {"dsg", {{"places", g.numNodes(dsg::layout::kPlaceLayer)},
               {"objects", metrics.objects.count},
               {"rooms", g.numNodes(dsg::layout::kRoomLayer)},
               {"keyframes", session.dsg().agentGraph().numKeyframes()},
               {"loop_closures", session.dsg().agentGraph().numLoopClosures()}}},
      {"per_frame_ms", {{"front_end_median", median(fe_ms)},
                        {"dsg_median", median(dsg_ms)},
                        {"dsg_max", dsg_ms.empty() ? 0.0 : *std::max_element(dsg_ms.begin(), dsg_ms.end())}}}};
  summary.merge_patch(report.extra);
  core::writeFileAtomic(dir / "summary.json", summary.dump(2) + "\n");
  core::writeFileAtomic(dir / "timing.json", timings.toJson().dump(2) + "\n");
  return {metrics, summary};
}

std::string describeRun(const fs::path& dir, const nlohmann::json& summary,
                        const eval::DsgMetrics& m) {
  return fmt::format(
      "{} on '{}': {} frames, {:.0f} s simulated, {:.1f} s wall, stop: {}.\n"
      "DSG: {} places, {} objects, {} rooms.  Rooms precision {:.2f} coverage {:.2f}; places "
      "outside {:.3f}, paths found {:.2f}; objects precision {:.2f} coverage {:.2f}, mean error "
      "{:.3f} m.\nWrote {}/{{dsg.json, mesh.ply, trajectory.tum, metrics.json, map.png, "
      "coverage.csv, coverage.png, timing.json, summary.json}}\n",
      summary.value("planner", ""), summary.value("scene", ""), summary.value("frames", 0),
      summary.value("sim_time_s", 0.0), summary.value("wall_time_s", 0.0),
      summary.value("stop_reason", ""), m.places.count, m.objects.count, m.rooms.count,
      m.rooms.precision, m.rooms.coverage, m.places.outside_fraction, m.places.paths_found,
      m.objects.precision, m.objects.coverage, m.objects.mean_error_m, dir.string());
}

}  // namespace dsgx::app
