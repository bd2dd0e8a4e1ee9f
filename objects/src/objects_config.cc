#include "dsgx/objects/objects_config.h"

#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"

namespace dsgx::objects {

void validateObjectsConfig(const ObjectsConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  const auto key = [&](const char* name) { return prefix.empty() ? std::string(name) : prefix + "." + name; };
  // Every class a key names must be one of the label set's.
  const auto requireClass = [&](const char* name, const std::string& cls) {
    if (!mesh::findClass(cls))
      throw InputError("config key '" + key(name) + "': '" + cls +
                       "' is not a class of the label set");
  };
  for (const std::string& name : config.ignored_classes) requireClass("ignored_classes", name);
  for (const auto& [name, extent] : config.max_extent_per_class_m)
    requireClass("max_extent_per_class_m", name);
  for (const std::string& name : config.wall_completion_classes)
    requireClass("wall_completion_classes", name);
  for (const std::string& name : config.floor_completion_classes)
    requireClass("floor_completion_classes", name);
  for (const std::string& name : config.floor_completion_on_legs_classes)
    requireClass("floor_completion_on_legs_classes", name);
  for (const auto& [name, width] : config.instance_width_per_class_m)
    requireClass("instance_width_per_class_m", name);
  for (const auto& [name, n] : config.min_points_per_class) requireClass("min_points_per_class", name);
  for (const auto& [name, gap] : config.fragment_gap_per_class_m)
    requireClass("fragment_gap_per_class_m", name);
  if (config.max_extent_m <= config.cluster_tolerance_m)
    throw InputError("config key '" + key("max_extent_m") + "': " +
                     std::to_string(config.max_extent_m) +
                     " must exceed cluster_tolerance_m = " + std::to_string(config.cluster_tolerance_m));
}

}  // namespace dsgx::objects
