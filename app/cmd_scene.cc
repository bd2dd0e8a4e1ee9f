// Scene commands: `dsgx scenes`, `dsgx scene info`, `dsgx scene convert`,
// `dsgx scene plan`, `dsgx scene generate office`.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/io.h"
#include "dsgx/core/log.h"
#include "dsgx/core/timing.h"
#include "dsgx/mesh/ground_truth_builder.h"
#include "dsgx/mesh/office_generator.h"
#include "dsgx/mesh/scene_io.h"
#include "plan_image.h"

namespace dsgx::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Import flags shared by the scene commands; applied over the `import` config section.
struct ImportFlags {
  std::string up;
  double unit_m = -1.0;
  std::string level;
  std::vector<std::string> model_path;
  std::string label_map;

  void add(CLI::App* cmd) {
    cmd->add_option("--up", up, "Up axis where the format does not declare it (z, y, x, -y, -z)");
    cmd->add_option("--unit", unit_m, "Metres per source unit where the format does not declare it");
    cmd->add_option("--level", level, "Sweet Home 3D level (name or index)");
    cmd->add_option("--model-path", model_path, "Folders searched for model:// URIs");
    cmd->add_option("--label-map", label_map, "Label map file (default scenes/labels.json)");
  }
  mesh::ImportConfig apply(mesh::ImportConfig c) const {
    if (!up.empty()) c.up = up;
    if (unit_m >= 0) c.unit_m = unit_m;
    if (!level.empty()) c.level = level;
    if (!model_path.empty()) c.model_path = model_path;
    if (!label_map.empty()) c.label_map = label_map;
    config::validateConfig(c, "import");
    return c;
  }
};

double countedRoomArea(const mesh::GroundTruth& gt) {
  double a = 0;
  for (const auto& r : gt.rooms)
    if (r.counted) a += r.area_m2;
  return a;
}

json vec3(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

json sceneInfoJson(const mesh::Scene& scene) {
  json per_class = json::object();
  for (const auto& [name, n] : scene.instancesPerClass()) per_class[name] = n;
  json rooms = json::array();
  for (const auto& r : scene.ground_truth.rooms)
    rooms.push_back({{"id", r.id}, {"name", r.name}, {"label", r.label}, {"area_m2", r.area_m2},
                     {"counted", r.counted}, {"not_counted_reason", r.not_counted_reason}});
  const auto b = scene.bounds();
  return {{"name", scene.name},
          {"triangles", scene.triangleCount()},
          {"vertices", scene.vertexCount()},
          {"instances", scene.instances().size()},
          {"instances_per_class", per_class},
          {"bbox_min", vec3(b.min())},
          {"bbox_max", vec3(b.max())},
          {"gt_rooms", rooms},
          {"gt_rooms_counted", scene.ground_truth.countedRooms()},
          {"gt_objects", scene.ground_truth.objects.size()},
          {"gt_adjacency", scene.ground_truth.adjacency.size()},
          {"navigable_area_m2", scene.ground_truth.footprint.areaM2()},
          {"dropped_degenerate_triangles", scene.stats.degenerate_triangles},
          {"dropped_non_triangle_primitives", scene.stats.non_triangle_primitives},
          {"unlabelled_instances", scene.stats.unlabelled_instances}};
}

void printSceneInfo(const mesh::Scene& scene) {
  const auto b = scene.bounds();
  std::cout << fmt::format("scene       {}\n", scene.name)
            << fmt::format("triangles   {}\ninstances   {}\n", scene.triangleCount(),
                           scene.instances().size())
            << fmt::format("bbox        [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}] m\n",
                           b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(),
                           b.max().z())
            << "instances per class:\n";
  for (const auto& [name, n] : scene.instancesPerClass())
    std::cout << fmt::format("  {:<20} {}\n", name, n);
  const auto& gt = scene.ground_truth;
  std::cout << fmt::format("ground-truth rooms: {} ({} counted)\n", gt.rooms.size(),
                           gt.countedRooms());
  for (const auto& r : gt.rooms)
    std::cout << fmt::format("  {:>3} {:<24} {:<12} {:7.2f} m2 {}\n", r.id, r.name, r.label,
                             r.area_m2, r.counted ? "" : "(not counted: " + r.not_counted_reason + ")");
  std::cout << fmt::format("ground-truth objects: {}, adjacencies: {}, navigable area: {:.1f} m2\n",
                           gt.objects.size(), gt.adjacency.size(), gt.footprint.areaM2());
  if (gt.start)
    std::cout << fmt::format("start pose: ({:.2f}, {:.2f}, {:.2f}) yaw {:.2f} rad\n",
                             gt.start->position.x(), gt.start->position.y(),
                             gt.start->position.z(), gt.start->yaw_rad);
}

void addScenesList(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("scenes", "List the bundled scenes");
  auto as_json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *as_json, "Print a JSON list");
  cmd->callback([&ctx, as_json]() {
    ctx.action = [as_json]() {
      json list = json::array();
      for (const auto& s : mesh::bundledScenes()) {
        const mesh::GroundTruth gt = mesh::readGroundTruth(s.ground_truth);
        double area = countedRoomArea(gt);
        if (area <= 0) area = gt.footprint.areaM2();
        std::size_t objects = 0;
        for (const auto& o : gt.objects) objects += o.instance != 0;
        list.push_back({{"name", s.name},
                        {"path", s.glb.string()},
                        {"default", s.is_default},
                        {"size_bytes", fs::exists(s.glb) ? fs::file_size(s.glb) : 0},
                        {"area_m2", area},
                        {"rooms", gt.countedRooms()},
                        {"objects", objects},
                        {"source", s.source}});
      }
      if (*as_json) {
        std::cout << list.dump(2) << "\n";
        return 0;
      }
      std::cout << fmt::format("{:<24} {:>8} {:>9} {:>6} {:>8}  {}\n", "name", "size", "area",
                               "rooms", "objects", "source");
      for (const auto& s : list)
        std::cout << fmt::format("{:<24} {:>6.2f}MB {:>7.1f}m2 {:>6} {:>8}  {}{}\n",
                                 s["name"].get<std::string>(),
                                 s["size_bytes"].get<double>() / 1e6, s["area_m2"].get<double>(),
                                 s["rooms"].get<int>(), s["objects"].get<int>(),
                                 s["source"].get<std::string>(),
                                 s["default"].get<bool>() ? "  (default)" : "");
      return 0;
    };
  });
}

void addSceneInfo(CLI::App* group, AppContext& ctx) {
  auto* cmd = group->add_subcommand("info", "Import any supported file and describe it");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto flags = std::make_shared<ImportFlags>();
  cmd->add_option("PATH", *path, "Scene file, ARCHIVE!/ENTRY, or a bundled scene name")->required();
  cmd->add_flag("--json", *as_json, "Print JSON");
  flags->add(cmd);
  cmd->callback([&ctx, path, as_json, flags]() {
    ctx.action = [&ctx, path, as_json, flags]() {
      const AppConfig cfg = loadAppConfig(ctx.global);
      const mesh::Scene scene = mesh::loadScene(*path, flags->apply(cfg.import));
      if (*as_json)
        std::cout << sceneInfoJson(scene).dump(2) << "\n";
      else
        printSceneInfo(scene);
      return 0;
    };
  });
}

void addSceneConvert(CLI::App* group, AppContext& ctx) {
  auto* cmd = group->add_subcommand(
      "convert", "Import a scene and write it as dsgx glb + ground truth (+ plan PNG)");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto flags = std::make_shared<ImportFlags>();
  cmd->add_option("PATH", *path, "Scene file or ARCHIVE!/ENTRY")->required();
  cmd->add_option("--out", *out, "Output folder")->required();
  cmd->add_option("--name", *name, "Scene name (default: the source's)");
  flags->add(cmd);
  cmd->callback([&ctx, path, out, name, flags]() {
    ctx.action = [&ctx, path, out, name, flags]() {
      const AppConfig cfg = loadAppConfig(ctx.global);
      mesh::Scene scene = mesh::loadScene(*path, flags->apply(cfg.import));
      if (!name->empty()) scene.name = *name;
      const fs::path dir(*out);
      mesh::writeSceneGlb(scene, dir / (scene.name + ".glb"));
      mesh::writeGroundTruth(scene.ground_truth, dir / (scene.name + ".gt.json"));
      writePlanImage(scene, dir / (scene.name + ".plan.png"));
      std::cout << fmt::format("wrote {}/{}.glb, .gt.json and .plan.png ({} triangles, {} rooms)\n",
                               dir.string(), scene.name, scene.triangleCount(),
                               scene.ground_truth.countedRooms());
      return 0;
    };
  });
}

void addScenePlan(CLI::App* group, AppContext& ctx) {
  auto* cmd = group->add_subcommand("plan", "Draw a top-down plan of a scene's ground truth");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto ppm = std::make_shared<double>(40.0);
  auto flags = std::make_shared<ImportFlags>();
  cmd->add_option("PATH", *path, "Scene file, ARCHIVE!/ENTRY, or a bundled scene name")->required();
  cmd->add_option("--out", *out, "Output PNG")->required();
  cmd->add_option("--pixels-per-m", *ppm, "Scale")->check(CLI::Range(1.0, 400.0));
  flags->add(cmd);
  cmd->callback([&ctx, path, out, ppm, flags]() {
    ctx.action = [&ctx, path, out, ppm, flags]() {
      const AppConfig cfg = loadAppConfig(ctx.global);
      const mesh::Scene scene = mesh::loadScene(*path, flags->apply(cfg.import));
      writePlanImage(scene, *out, *ppm);
      std::cout << "wrote " << *out << "\n";
      return 0;
    };
  });
}

void addSceneGenerate(CLI::App* group, AppContext& ctx) {
  auto* gen = group->add_subcommand("generate", "Generate a procedural scene with ground truth");
  gen->require_subcommand(1);
  auto* office = gen->add_subcommand("office", "An office floor: corridors, offices, meeting "
                                               "rooms, kitchenette, bathrooms, furniture");
  // Unset unless given: every given value, negative or NaN included, goes to the generator's
  // validation (generator.area_m2's range names the key).
  auto area = std::make_shared<std::optional<double>>();
  auto seed = std::make_shared<std::optional<long long>>();  // CLI11 would wrap -1 for unsigned
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  office->add_option("--area-m2", *area, "Floor area in m2");
  office->add_option("--seed", *seed, "Random seed");
  office->add_option("--out", *out, "Output folder")->required();
  office->add_option("--name", *name, "Scene name (default office_<area>_s<seed>)");
  office->callback([&ctx, area, seed, out, name]() {
    ctx.action = [&ctx, area, seed, out, name]() {
      const AppConfig app_cfg = loadAppConfig(ctx.global);
      mesh::OfficeConfig cfg = app_cfg.generator;
      if (*area) cfg.area_m2 = **area;
      if (*seed) {
        if (**seed < 0) throw InputError(fmt::format("--seed: {} is not a non-negative integer", **seed));
        cfg.seed = static_cast<std::uint64_t>(**seed);
      }
      core::Timings timings;
      core::ScopedTimer timer(&timings, "mesh/generate");
      mesh::Scene scene = mesh::generateOffice(cfg);
      timer.stop();
      if (!name->empty()) scene.name = *name;
      const fs::path dir(*out);
      mesh::writeSceneGlb(scene, dir / (scene.name + ".glb"));
      mesh::writeGroundTruth(scene.ground_truth, dir / (scene.name + ".gt.json"));
      writePlanImage(scene, dir / (scene.name + ".plan.png"));
      double area_sum = countedRoomArea(scene.ground_truth);
      std::cout << fmt::format(
          "wrote {}/{}.glb, .gt.json, .plan.png: {:.0f} m2 in {} rooms, {} objects, {} "
          "triangles ({:.2f} s)\n",
          dir.string(), scene.name, area_sum, scene.ground_truth.countedRooms(),
          scene.ground_truth.objects.size(), scene.triangleCount(),
          timings.snapshot()["mesh/generate"].total_s);
      return 0;
    };
  });
}

}  // namespace

void registerSceneCommands(CLI::App& root, AppContext& ctx) {
  addScenesList(root, ctx);
  auto* scene = root.add_subcommand("scene", "Import, inspect, convert and generate scenes");
  scene->require_subcommand(1);
  addSceneInfo(scene, ctx);
  addSceneConvert(scene, ctx);
  addScenePlan(scene, ctx);
  addSceneGenerate(scene, ctx);
}

}  // namespace dsgx::app
