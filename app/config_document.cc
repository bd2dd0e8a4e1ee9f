#include "app_config.h"

#include "dsgx/core/config.h"

namespace dsgx::app {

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
  return cfg;
}

nlohmann::json effectiveConfig(const GlobalOptions& options) {
  return config::dumpConfig(loadAppConfig(options));
}

}  // namespace dsgx::app
