#include "run_support.h"

#include <csignal>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "dsgx/core/error.h"
#include "dsgx/mesh/scene_io.h"
#include "planner_factory.h"

namespace dsgx::app {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onSignal(int) { g_interrupted = 1; }

}  // namespace

void checkOutputFolder(const std::string& dir, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir, ec).lexically_normal();
  for (fs::path p = target; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        throw InputError(p == target ? fmt::format("{} {}: exists and is not a folder", option, dir)
                                     : fmt::format("{} {}: {} is not a folder", option, dir, p.string()));
      return;
    }
    if (p == p.parent_path()) return;
  }
}

std::string defaultSceneName() {
  for (const auto& s : mesh::bundledScenes())
    if (s.is_default) return s.name;
  throw InputError((mesh::bundledScenesDir() / "index.json").string() +
                   ": no scene is marked as the default");
}

builder::SessionConfig sessionConfig(const AppConfig& config, const mesh::Scene& scene) {
  builder::SessionConfig s;
  s.front_end = config.front_end;
  s.dsg = config.dsg;
  s.dsg.footprint.camera_height_m = config.agent.camera_height_m;
  // The frontier nodes lie in the band the DSG planner checks for clearance (the robot's body).
  s.dsg.frontiers = planner::frontierLayerFor(clearanceConfig(config, scene), s.dsg.frontiers);
  s.coverage_period_s = config.output.coverage_period_s;
  return s;
}

InterruptGuard::InterruptGuard() {
  g_interrupted = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool InterruptGuard::interrupted() const { return g_interrupted != 0; }

}  // namespace dsgx::app
