// The planner factory's configuration of the DSG planner: the utility's uncertain band follows
// the run's map (`front_end.map.occupancy_*_log_odds`, set as `dsgx --set` does), and a bound
// set by hand is used only with `planner.utility.band_from_map=false`.
#include <cmath>

#include <gtest/gtest.h>

#include "app_config.h"
#include "commands.h"
#include "dsgx/core/error.h"
#include "planner_factory.h"

namespace dsgx::app {
namespace {

double sigmoid(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

planner::UtilityConfig utilityOf(const std::vector<std::string>& overrides) {
  GlobalOptions options;
  options.overrides = overrides;
  return plannerConfig(loadAppConfig(options), mesh::Scene{}, 0).utility;
}

TEST(PlannerFactory, UtilityBandIsTheDefaultMapsSingleObservations) {
  const planner::UtilityConfig u = utilityOf({});
  EXPECT_NEAR(u.free_probability_max, sigmoid(-0.4), 1e-6);
  EXPECT_NEAR(u.occupied_probability_min, sigmoid(0.85), 1e-6);
}

TEST(PlannerFactory, UtilityBandFollowsTheMapsHitAndMissLogOdds) {
  const planner::UtilityConfig base = utilityOf({});
  const planner::UtilityConfig u = utilityOf({"front_end.map.occupancy_miss_log_odds=-1.0",
                                              "front_end.map.occupancy_hit_log_odds=2.0"});
  EXPECT_NEAR(u.free_probability_max, sigmoid(-1.0), 1e-6);
  EXPECT_NEAR(u.occupied_probability_min, sigmoid(2.0), 1e-6);
  EXPECT_LT(u.free_probability_max, base.free_probability_max - 0.1);
  EXPECT_GT(u.occupied_probability_min, base.occupied_probability_min + 0.1);
  // The bound moved with the map: the default map's one-miss probability is now uncertain.
  EXPECT_GT(sigmoid(-0.4), u.free_probability_max);
  // Only the miss changed: only the free bound moves.
  const planner::UtilityConfig miss = utilityOf({"front_end.map.occupancy_miss_log_odds=-0.2"});
  EXPECT_NEAR(miss.free_probability_max, sigmoid(-0.2), 1e-6);
  EXPECT_DOUBLE_EQ(miss.occupied_probability_min, base.occupied_probability_min);
}

TEST(PlannerFactory, HandSetBoundsNeedBandFromMapOff) {
  EXPECT_THROW(utilityOf({"planner.utility.free_probability_max=0.35"}), InputError);
  try {
    utilityOf({"planner.utility.occupied_probability_min=0.65"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.utility.band_from_map"), std::string::npos)
        << e.what();
  }
  const planner::UtilityConfig u =
      utilityOf({"planner.utility.band_from_map=false", "planner.utility.free_probability_max=0.35",
                 "planner.utility.occupied_probability_min=0.65",
                 "front_end.map.occupancy_miss_log_odds=-1.0"});
  EXPECT_DOUBLE_EQ(u.free_probability_max, 0.35);
  EXPECT_DOUBLE_EQ(u.occupied_probability_min, 0.65);
}

}  // namespace
}  // namespace dsgx::app
