// The spectral integration Configs declare their fields in dsgx::core's visitor style without
// depending on it: core's loader, writer and validator work on them unchanged.
#include <string>

#include <gtest/gtest.h>

#include "dsgx/core/config.h"
#include "dsgx/core/error.h"
#include "dsgx/spectral/agent_graph.h"
#include "dsgx/spectral/hallucination.h"
#include "dsgx/spectral/stopping_criterion.h"

namespace dsgx::spectral {
namespace {

TEST(SpectralConfig, CoreVisitorsReadWriteAndValidate) {
  AgentGraphConfig c;
  const nlohmann::json dumped = config::dumpConfig(c);
  EXPECT_DOUBLE_EQ(dumped.at("keyframe_distance_m").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(dumped.at("odometry").at("var_yaw_rad2").get<double>(), 0.008);
  EXPECT_EQ(dumped.at("loop_closure").at("max_per_keyframe").get<int>(), 1);
  config::loadConfig(c, nlohmann::json{{"loop_closure", {{"radius_m", 1.5}}}}, "agent_graph");
  EXPECT_DOUBLE_EQ(c.loop_closure.radius_m, 1.5);
  c.loop_closure.radius_m = -2.0;
  try {
    config::validateConfig(c, "agent_graph");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agent_graph.loop_closure.radius_m"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(config::loadConfig(c, nlohmann::json{{"nope", 1}}, "agent_graph"), InputError);
  StoppingConfig s;
  EXPECT_EQ(config::dumpConfig(s).at("window").get<int>(), 3);
  HallucinationConfig h;
  EXPECT_DOUBLE_EQ(config::dumpConfig(h).at("loop_closure_probability").get<double>(), 1.0);
  EXPECT_NO_THROW(config::validateConfig(h, "hallucination"));
}

}  // namespace
}  // namespace dsgx::spectral
