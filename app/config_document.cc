#include "app_config.h"

#include <string>

#include <fmt/format.h>

#include "dsgx/core/config.h"

namespace dsgx::app {
namespace {

// A key the app derives from another section (app/planner_factory.cc) would be ignored: it is
// refused when a --set or --config gave it a value other than its default.
template <typename T>
void rejectSet(const T& value, const T& default_value, const std::string& key,
               const std::string& source) {
  if (value != default_value)
    throw InputError(fmt::format("config key '{}': cannot be set, it is derived from {}", key, source));
}

void rejectDerivedKeys(const AppConfig& cfg) {
  const planner::DsgPlannerConfig d;
  const auto& v = cfg.planner.viewpoints;
  rejectSet(v.horizontal_fov_deg, d.viewpoints.horizontal_fov_deg,
            "planner.viewpoints.horizontal_fov_deg", "sensor.camera.horizontal_fov_deg");
  rejectSet(v.vertical_fov_deg, d.viewpoints.vertical_fov_deg, "planner.viewpoints.vertical_fov_deg",
            "sensor.camera (horizontal_fov_deg, width_px, height_px)");
  rejectSet(v.camera_height_m, d.viewpoints.camera_height_m, "planner.viewpoints.camera_height_m",
            "agent.camera_height_m");
  rejectSet(v.camera_pitch_rad, d.viewpoints.camera_pitch_rad, "planner.viewpoints.camera_pitch_rad",
            "agent.camera_pitch_rad");
  rejectSet(v.min_range_m, d.viewpoints.min_range_m, "planner.viewpoints.min_range_m",
            "sensor.camera.min_range_m");
  rejectSet(v.max_range_m, d.viewpoints.max_range_m, "planner.viewpoints.max_range_m",
            "sensor.camera.max_range_m");
  const std::string robot = "the scene's ground-truth robot (the `robot` of its .gt.json; for a "
                            "scene without one, import.robot_radius_m / robot_height_m)";
  rejectSet(cfg.planner.clearance.robot_radius_m, d.clearance.robot_radius_m,
            "planner.clearance.robot_radius_m", robot);
  rejectSet(cfg.planner.clearance.max_height_m, d.clearance.max_height_m,
            "planner.clearance.max_height_m", robot);
  rejectSet(cfg.planner.place_graph.robot_radius_m, d.place_graph.robot_radius_m,
            "planner.place_graph.robot_radius_m", robot);
}

}  // namespace

AppConfig loadAppConfig(const GlobalOptions& options) {
  nlohmann::json doc = config::dumpConfig(AppConfig{});
  if (!options.config_file.empty()) {
    const nlohmann::json file = config::readConfigFile(options.config_file);
    if (!file.is_object())
      throw InputError(options.config_file + ": expected a mapping of sections at the top level");
    doc.merge_patch(file);
  }
  for (const auto& assignment : options.overrides) config::applyOverride(doc, assignment);
  AppConfig cfg;
  config::loadConfig(cfg, doc);
  rejectDerivedKeys(cfg);
  return cfg;
}

nlohmann::json effectiveConfig(const GlobalOptions& options) {
  return config::dumpConfig(loadAppConfig(options));
}

}  // namespace dsgx::app
