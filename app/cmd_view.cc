// `dsgx view`: a layered 3D picture of a scene graph (the thesis's Figures 2.7 / 7.1): the
// class-coloured mesh at the bottom, then objects, places, rooms and the building lifted above
// it (section `view`), rendered offscreen through EGL (no display, no GPU needed) to PNG.
// `--turntable N` writes N frames orbiting the graph instead of one picture.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/log.h"
#include "dsgx/core/timing.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/eval/ply_reader.h"
#include "dsgx/render/gl/scene_renderer.h"

namespace dsgx::app {
namespace fs = std::filesystem;

namespace {

struct ViewOptions {
  std::string dsg;
  std::string mesh;
  std::string layers = "all";
  std::string camera = "orbit";
  std::string size = "1920x1080";
  int turntable = 0;
  std::string out = "fig.png";
};

render::gl::ViewMesh toViewMesh(const eval::ObservedMesh& m) {
  render::gl::ViewMesh v;
  v.vertices.reserve(m.vertices.size());
  for (const auto& p : m.vertices) v.vertices.push_back(p.cast<float>());
  v.faces = m.faces;
  v.classes = m.classes;
  return v;
}

// --mesh (must exist), else the DSG's mesh key, else mesh.ply beside the DSG, else none.
std::optional<render::gl::ViewMesh> loadMesh(const dsg::SceneGraph& graph, const ViewOptions& opt,
                                             std::string& source) {
  if (!opt.mesh.empty()) {
    if (!fs::exists(opt.mesh)) throw InputError(fmt::format("--mesh '{}': no such file", opt.mesh));
    source = opt.mesh;
    return toViewMesh(eval::readPlyMesh(opt.mesh));
  }
  if (auto m = eval::observedMeshFromDsg(graph)) {
    source = opt.dsg + " (mesh key)";
    return toViewMesh(*m);
  }
  const fs::path beside = fs::path(opt.dsg).parent_path() / "mesh.ply";
  if (fs::exists(beside)) {
    source = beside.string();
    return toViewMesh(eval::readPlyMesh(beside));
  }
  source = "none";
  return std::nullopt;
}

std::pair<int, int> parseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 16384 || h > 16384)
    throw InputError(fmt::format("--size '{}': expected WIDTHxHEIGHT, each in 1..16384", s));
  return {w, h};
}

render::gl::ViewCamera makeCamera(const std::string& spec, const render::gl::ViewConfig& cfg,
                                  const render::gl::ViewScene& scene, double aspect,
                                  double azimuth_deg) {
  using namespace render::gl;
  const Eigen::AlignedBox3d bounds = scene.bounds();
  if (spec == "orbit")
    return orbitCamera(scene.framingPoints(), aspect, cfg.fov_y_deg, azimuth_deg,
                       cfg.orbit_elevation_deg, cfg.fit_margin);
  if (spec == "top") return topCamera(bounds, aspect, cfg.fit_margin);
  ViewCamera cam = parsePoseCamera(spec, cfg.fov_y_deg);
  cam.fitDepthRange(bounds);
  return cam;
}

fs::path frameName(const fs::path& out, int k) {
  return out.parent_path() / fmt::format("{}_{:03d}{}", out.stem().string(), k, out.extension().string());
}

int runView(const GlobalOptions& global, const ViewOptions& opt) {
  const AppConfig cfg = loadAppConfig(global);
  const auto layers = render::gl::LayerSet::parse(opt.layers);
  const auto [w, h] = parseSize(opt.size);
  if (opt.turntable < 0 || opt.turntable > 3600)
    throw InputError(fmt::format("--turntable {}: expected 0..3600 frames", opt.turntable));
  if (opt.turntable > 0 && opt.camera != "orbit")
    throw InputError("--turntable orbits the graph: it needs --camera orbit");
  if (opt.camera != "orbit" && opt.camera != "top") render::gl::parsePoseCamera(opt.camera, cfg.view.fov_y_deg);
  core::Timings timings;
  const dsg::SceneGraph graph = dsg::readDsg(opt.dsg);
  std::string mesh_source;
  const auto mesh = loadMesh(graph, opt, mesh_source);
  render::gl::ViewScene scene;
  {
    core::ScopedTimer t(&timings, "view/scene");
    scene = render::gl::buildViewScene(graph, mesh ? &*mesh : nullptr, cfg.view, layers);
  }
  render::gl::SceneRenderer renderer(cfg.view);
  DSGX_INFO("view: {} nodes, mesh {} ({} triangles); {}", graph.numNodes(), mesh_source,
            scene.mesh.indices.size() / 3, renderer.description());
  renderer.setScene(scene);
  const double aspect = static_cast<double>(w) / h;
  const int frames = std::max(opt.turntable, 1);
  for (int k = 0; k < frames; ++k) {
    const double azimuth = cfg.view.orbit_azimuth_deg + 360.0 * k / frames;
    const auto cam = makeCamera(opt.camera, cfg.view, scene, aspect, azimuth);
    const auto t0 = std::chrono::steady_clock::now();
    render::gl::RgbaImage img;
    {
      core::ScopedTimer t(&timings, "view/render");
      img = renderer.render(cam, w, h);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const fs::path path = opt.turntable > 0 ? frameName(opt.out, k) : fs::path(opt.out);
    render::gl::writePng(img, path);
    if (opt.turntable == 0 || k == 0 || k + 1 == frames)
      std::cout << fmt::format("wrote {} ({}x{}, rendered in {:.0f} ms)\n", path.string(), w, h, ms);
  }
  return 0;
}

}  // namespace

void registerViewCommand(CLI::App& root, AppContext& ctx) {
  auto* cmd = root.add_subcommand("view", "Layered 3D picture of a scene graph (offscreen OpenGL, PNG)");
  auto opt = std::make_shared<ViewOptions>();
  cmd->add_option("--dsg", opt->dsg, "Spark-DSG JSON file (dsg.json)")->required();
  cmd->add_option("--mesh", opt->mesh, "Mesh PLY (default: the DSG's mesh, else mesh.ply beside the DSG)");
  cmd->add_option("--layers", opt->layers, "Comma-separated: mesh,objects,places,rooms,building,agents")
      ->capture_default_str();
  cmd->add_option("--camera", opt->camera, "orbit (3/4 view from above), top, or x,y,z,yaw_deg,pitch_deg")
      ->capture_default_str();
  cmd->add_option("--size", opt->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--turntable", opt->turntable, "Write N frames OUT_000.png ... orbiting the graph");
  cmd->add_option("--out", opt->out, "PNG file")->capture_default_str();
  cmd->callback([&ctx, opt]() { ctx.action = [&ctx, opt]() { return runView(ctx.global, *opt); }; });
}

}  // namespace dsgx::app
