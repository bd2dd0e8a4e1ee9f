// The eq. 5.15 stopping criterion on synthetic sequences with known stops.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dsgx/spectral/stopping_criterion.h"

namespace dsgx::spectral {
namespace {

struct Step {
  double d, area;
};

// Feeds a sequence; returns the index at which the stop fired, or −1.
int stopAt(StoppingCriterion& sc, const std::vector<Step>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (sc.update(steps[i].d, steps[i].area)) return static_cast<int>(i);
  return -1;
}

TEST(StoppingCriterion, StopsAfterThreeLowDecisions) {
  // Exploration (big gains), then the map saturates and D creeps up by < 2 % per decision.
  const std::vector<Step> seq = {{10, 10},  {12, 20},    {14, 30},    {15, 35},
                                 {15.1, 35}, {15.2, 35.1}, {15.25, 35.1}, {15.3, 35.1}};
  StoppingCriterion sc;
  EXPECT_EQ(stopAt(sc, seq), 6);
  EXPECT_TRUE(sc.shouldStop());
  EXPECT_EQ(sc.stopIndex(), 6u);
  const auto& h = sc.history();
  ASSERT_EQ(h.size(), 7u);  // the caller stops feeding once it fired
  EXPECT_TRUE(std::isnan(h[0].gamma_pct));
  // By hand: step 1 ΔD = 20 %, ΔA = 100 %; step 3 ΔD = 100/14 %, ΔA = 500/30 %.
  EXPECT_NEAR(h[1].gamma_pct, 120.0, 1e-9);
  EXPECT_NEAR(h[3].gamma_pct, 100.0 / 14.0 + 500.0 / 30.0, 1e-9);
  EXPECT_NEAR(h[4].delta_d_pct, 10.0 / 15.0, 1e-9);
  EXPECT_NEAR(h[5].gamma_pct, 10.0 / 15.1 + 10.0 / 35.0, 1e-9);
  EXPECT_FALSE(h[3].below);
  EXPECT_TRUE(h[4].below && h[5].below && h[6].below);
}

TEST(StoppingCriterion, ABurstOfNewAreaResetsTheWindow) {
  const std::vector<Step> seq = {{10, 10},   {10.1, 10}, {10.2, 10}, {10.3, 12},  // reset
                                 {10.35, 12}, {10.4, 12}, {10.45, 12}};
  StoppingCriterion sc;
  EXPECT_EQ(stopAt(sc, seq), 6);
  EXPECT_FALSE(sc.history()[3].below);
}

TEST(StoppingCriterion, SignedInformationAbsoluteArea) {
  StoppingCriterion sc;
  sc.update(10.0, 100.0);
  // Information drops 5 % while the map grows 10 %: Γ = 5 % — keep exploring.
  sc.update(9.5, 110.0);
  EXPECT_NEAR(sc.history().back().gamma_pct, 5.0, 1e-9);
  EXPECT_FALSE(sc.history().back().below);
  // The map shrinks 10 % after a loop closure that gains 1 %: Γ = 11 % (absolute area term).
  sc.update(9.5 * 1.01, 99.0);
  EXPECT_NEAR(sc.history().back().gamma_pct, 11.0, 1e-9);
  // Same map, information lost: Γ < 0 counts towards stopping.
  sc.update(9.0, 99.0);
  EXPECT_LT(sc.history().back().gamma_pct, 0.0);
  EXPECT_TRUE(sc.history().back().below);
  EXPECT_EQ(sc.consecutiveBelow(), 1);
}

TEST(StoppingCriterion, WindowOneAndLatchedAndZeroArea) {
  StoppingConfig c;
  c.window = 1;
  c.gamma_min_pct = 1.0;
  StoppingCriterion sc(c);
  EXPECT_FALSE(sc.update(5.0, 0.0));
  EXPECT_FALSE(sc.update(5.0, 3.0));  // growth from 0 m²: ΔA = +∞
  EXPECT_TRUE(std::isinf(sc.history().back().delta_area_pct));
  EXPECT_TRUE(sc.update(5.01, 3.0));
  EXPECT_TRUE(sc.update(50.0, 300.0));  // latched
  EXPECT_EQ(sc.stopIndex(), 2u);
  StoppingCriterion zero(c);
  zero.update(5.0, 0.0);
  EXPECT_EQ(zero.history().size(), 1u);
  EXPECT_TRUE(zero.update(5.0, 0.0));  // nothing changes at all: Γ = 0
}

TEST(StoppingCriterion, DeterministicAndValidated) {
  const std::vector<Step> seq = {{3, 1}, {3.5, 2}, {3.6, 2.01}, {3.61, 2.02}, {3.62, 2.02},
                                 {3.63, 2.02}};
  StoppingCriterion a, b;
  EXPECT_EQ(stopAt(a, seq), stopAt(b, seq));
  for (std::size_t i = 0; i < a.history().size(); ++i) {
    if (!std::isnan(a.history()[i].gamma_pct)) {
      EXPECT_EQ(a.history()[i].gamma_pct, b.history()[i].gamma_pct);
    }
  }
  StoppingCriterion sc;
  EXPECT_THROW(sc.update(0.0, 1.0), PoseGraphError);
  EXPECT_THROW(sc.update(NAN, 1.0), PoseGraphError);
  EXPECT_THROW(sc.update(1.0, -1.0), PoseGraphError);
  StoppingConfig bad;
  bad.window = 0;
  try {
    StoppingCriterion s(bad);
    FAIL() << "no error";
  } catch (const PoseGraphError& e) {
    EXPECT_NE(std::string(e.what()).find("stopping.window"), std::string::npos) << e.what();
  }
  EXPECT_STREQ(StoppingCriterion::kStopReason, "spectral");
}

}  // namespace
}  // namespace dsgx::spectral
