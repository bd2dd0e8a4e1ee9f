#include "dsgx/planner/utility_config.h"

#include <cmath>

#include "dsgx/core/error.h"

namespace dsgx::planner {
namespace {

// The probability a voxel holds after one observation of this log-odds from the prior 0.
double oneObservationProbability(double log_odds) {
  const float stored = 0.0f + static_cast<float>(log_odds);
  return 1.0 / (1.0 + std::exp(-static_cast<double>(stored)));
}

constexpr double kBoundaryMargin = 1e-9;

}  // namespace

double settledFreeProbabilityMax(const places::MapConfig& map) {
  return oneObservationProbability(map.occupancy_miss_log_odds) + kBoundaryMargin;
}

double settledOccupiedProbabilityMin(const places::MapConfig& map) {
  return oneObservationProbability(map.occupancy_hit_log_odds) - kBoundaryMargin;
}

void validateUtilityConfig(const UtilityConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  const auto key = [&](const char* name) { return prefix.empty() ? std::string(name) : prefix + "." + name; };
  bool any_semantic = config.semantic_default_weight > 0.0;
  for (const auto& [name, w] : config.semantic_class_weights) any_semantic = any_semantic || w > 0.0;
  if (config.w_geometric_places <= 0.0 && config.w_geometric_objects <= 0.0 && !any_semantic)
    throw InputError("config keys '" + key("w_geometric_places") + "', '" +
                     key("w_geometric_objects") + "', '" + key("semantic_default_weight") +
                     "' and '" + key("semantic_class_weights") +
                     "': every utility weight is zero, so no entity can have utility");
  if (!(config.free_probability_max < config.occupied_probability_min))
    throw InputError("config key '" + key("free_probability_max") + "': " +
                     std::to_string(config.free_probability_max) + " must be below '" +
                     key("occupied_probability_min") + "' (" +
                     std::to_string(config.occupied_probability_min) + ")");
}

void useMapBand(UtilityConfig& config, const places::MapConfig& map, const std::string& prefix) {
  if (!config.band_from_map) return;
  const UtilityConfig defaults;
  const auto key = [&](const char* name) { return prefix.empty() ? std::string(name) : prefix + "." + name; };
  if (config.free_probability_max != defaults.free_probability_max ||
      config.occupied_probability_min != defaults.occupied_probability_min)
    throw InputError("config keys '" + key("free_probability_max") + "' / '" +
                     key("occupied_probability_min") + "' are set, but '" + key("band_from_map") +
                     "' is true and takes the band from the map's log-odds: set it to false to "
                     "use them");
  config.free_probability_max = settledFreeProbabilityMax(map);
  config.occupied_probability_min = settledOccupiedProbabilityMin(map);
}

}  // namespace dsgx::planner
