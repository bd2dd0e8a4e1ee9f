// `dsgx eval`: the thesis's Table 7.1 metrics of a DSG file against a scene's ground truth
// (definitions in eval/README.md), written as JSON. Everything comes from the files: the DSG,
// the scene's `.gt.json`, and the reconstructed mesh for the explored region (--mesh, else the
// DSG's own mesh, else `mesh.ply` beside the DSG).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/io.h"
#include "dsgx/core/log.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/eval/metrics.h"
#include "dsgx/eval/ply_reader.h"
#include "dsgx/mesh/scene_io.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct EvalOptions {
  std::string scene;
  std::string dsg;
  std::string mesh;
  std::string out = "metrics.json";
  std::optional<std::uint64_t> seed;  // overrides eval.seed
  std::optional<int> pairs;           // overrides eval.path_pairs
};

// A bundled scene's ground truth, a `.gt.json`, the `<stem>.gt.json` beside a scene file, or
// (last) the ground truth derived by importing the scene file.
std::pair<mesh::GroundTruth, std::string> loadTruth(const AppConfig& cfg, const std::string& scene) {
  if (const auto b = mesh::findBundledScene(scene))
    return {mesh::readGroundTruth(b->ground_truth), b->ground_truth.string()};
  const fs::path p(scene);
  if (!fs::exists(p))
    throw InputError(fmt::format("--scene '{}': neither a bundled scene (dsgx scenes) nor a file", scene));
  if (p.string().ends_with(".gt.json")) return {mesh::readGroundTruth(p), p.string()};
  const fs::path beside = p.parent_path() / (p.stem().string() + ".gt.json");
  if (fs::exists(beside)) return {mesh::readGroundTruth(beside), beside.string()};
  return {mesh::loadScene(scene, cfg.import).ground_truth, p.string() + " (derived)"};
}

// --mesh, else the DSG's mesh, else mesh.ply beside the DSG.
std::pair<eval::ObservedMesh, std::string> loadObservedMesh(const dsg::SceneGraph& graph,
                                                            const EvalOptions& opt) {
  if (!opt.mesh.empty()) return {eval::readPlyMesh(opt.mesh), opt.mesh};
  if (auto m = eval::observedMeshFromDsg(graph)) return {std::move(*m), opt.dsg + " (mesh key)"};
  const fs::path beside = fs::path(opt.dsg).parent_path() / "mesh.ply";
  if (fs::exists(beside)) return {eval::readPlyMesh(beside), beside.string()};
  throw InputError(fmt::format("{}: the DSG has no mesh and no mesh.ply stands beside it; pass "
                               "--mesh FILE (the observed mesh decides the explored region)",
                               opt.dsg));
}

int runEval(const GlobalOptions& global, const EvalOptions& opt) {
  const AppConfig app_cfg = loadAppConfig(global);
  // The `eval` section of the effective configuration (--config, --set eval.*), when present.
  eval::EvalConfig cfg;
  if (const nlohmann::json doc = effectiveConfig(global); doc.contains("eval"))
    config::loadConfig(cfg, doc["eval"], "eval");
  if (opt.seed) cfg.seed = *opt.seed;
  if (opt.pairs) cfg.path_pairs = *opt.pairs;
  config::validateConfig(cfg, "eval");
  core::Timings timings;
  const auto [gt, gt_source] = loadTruth(app_cfg, opt.scene);
  const dsg::SceneGraph graph = dsg::readDsg(opt.dsg);
  const auto [observed_mesh, mesh_source] = loadObservedMesh(graph, opt);
  eval::ObservedFloor floor;
  {
    core::ScopedTimer t(&timings, "eval/observed_floor");
    floor = eval::observeFloor(observed_mesh, gt, cfg);
  }
  const eval::DsgMetrics metrics = eval::evaluateDsg(graph, gt, floor, cfg, &timings);
  nlohmann::json out = metrics.toJson();
  nlohmann::json observed = nlohmann::json::object();
  for (const auto& [id, f] : floor.fraction_by_room) observed[std::to_string(id)] = f;
  out["inputs"] = {{"scene", opt.scene}, {"ground_truth", gt_source}, {"dsg", opt.dsg},
                   {"mesh", mesh_source}, {"mesh_triangles", observed_mesh.faces.size()}};
  out["config"] = {{"eval", config::dumpConfig(cfg)}};
  out["observed_floor_fraction"] = observed;
  core::writeFileAtomic(opt.out, out.dump(2) + "\n");
  const auto& r = metrics.rooms;
  const auto& p = metrics.places;
  const auto& o = metrics.objects;
  std::cout << fmt::format(
      "rooms: precision {:.2f}, coverage {:.2f}, recall {:.2f} ({} DSG, {} in uncounted rooms / "
      "{} GT, {} explored)\n"
      "places: {} nodes, {} edges, {:.1f}% disconnected, {:.1f}% outside, paths found {:.1f}%\n"
      "objects: {} detected, precision {:.2f}, coverage {:.2f}, mean error {:.2f} m\n"
      "wrote {}\n",
      r.precision, r.coverage, r.recall, r.count, r.in_uncounted, r.gt_count, r.explored_gt_count,
      p.count, p.edges, 100 * p.disconnected_fraction, 100 * p.outside_fraction,
      100 * p.paths_found, o.count, o.precision, o.coverage, o.mean_error_m, opt.out);
  return 0;
}

}  // namespace

void registerEvalCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("eval", "Score a DSG against a scene's ground truth (Table 7.1 metrics)");
  auto opt = std::make_shared<EvalOptions>();
  cmd->add_option("--scene", opt->scene, "Bundled scene name, scene file or .gt.json")->required();
  cmd->add_option("--dsg", opt->dsg, "Spark-DSG JSON file (dsg.json)")->required();
  cmd->add_option("--mesh", opt->mesh, "Observed mesh PLY (default: the DSG's mesh, else mesh.ply "
                                       "beside the DSG)");
  cmd->add_option("--out", opt->out, "Metrics JSON file")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the point pairs of paths_found (default: eval.seed)");
  cmd->add_option("--pairs", opt->pairs, "Point pairs sampled for paths_found (default: eval.path_pairs)");
  cmd->callback([&ctx, opt]() { ctx.action = [&ctx, opt]() { return runEval(ctx.global, *opt); }; });
}

}  // namespace dsgx::app
