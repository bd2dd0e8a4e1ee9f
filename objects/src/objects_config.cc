#include "dsgx/objects/objects_config.h"

#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"

namespace dsgx::objects {

void validateObjectsConfig(const ObjectsConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  const auto key = [&](const char* name) { return prefix.empty() ? std::string(name) : prefix + "." + name; };
  for (const std::string& name : config.ignored_classes)
    if (!mesh::findClass(name))
      throw InputError("config key '" + key("ignored_classes") + "': '" + name +
                       "' is not a class of the label set");
  for (const auto& [name, extent] : config.max_extent_per_class_m)
    if (!mesh::findClass(name))
      throw InputError("config key '" + key("max_extent_per_class_m") + "': '" + name +
                       "' is not a class of the label set");
  for (const std::string& name : config.wall_completion_classes)
    if (!mesh::findClass(name))
      throw InputError("config key '" + key("wall_completion_classes") + "': '" + name +
                       "' is not a class of the label set");
  for (const auto& [name, width] : config.instance_width_per_class_m)
    if (!mesh::findClass(name))
      throw InputError("config key '" + key("instance_width_per_class_m") + "': '" + name +
                       "' is not a class of the label set");
  if (config.max_extent_m <= config.cluster_tolerance_m)
    throw InputError("config key '" + key("max_extent_m") + "': " +
                     std::to_string(config.max_extent_m) +
                     " must exceed cluster_tolerance_m = " + std::to_string(config.cluster_tolerance_m));
}

}  // namespace dsgx::objects
