// HSV → RGB against the primaries, greys and hue wrap-around; golden-angle colours distinct.
#include <gtest/gtest.h>

#include <set>

#include "dsgx/core/color.h"

namespace dsgx::core {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

TEST(Color, PrimariesSecondariesAndGrey) {
  EXPECT_EQ(hsvToRgb8(0.0, 1.0, 1.0), (Rgb{255, 0, 0}));
  EXPECT_EQ(hsvToRgb8(60.0, 1.0, 1.0), (Rgb{255, 255, 0}));
  EXPECT_EQ(hsvToRgb8(120.0, 1.0, 1.0), (Rgb{0, 255, 0}));
  EXPECT_EQ(hsvToRgb8(180.0, 1.0, 1.0), (Rgb{0, 255, 255}));
  EXPECT_EQ(hsvToRgb8(240.0, 1.0, 1.0), (Rgb{0, 0, 255}));
  EXPECT_EQ(hsvToRgb8(300.0, 1.0, 1.0), (Rgb{255, 0, 255}));
  EXPECT_EQ(hsvToRgb8(77.0, 0.0, 0.5), (Rgb{128, 128, 128}));
  EXPECT_EQ(hsvToRgb8(30.0, 1.0, 1.0), (Rgb{255, 128, 0}));
}

TEST(Color, HueWrapsAround) {
  EXPECT_EQ(hsvToRgb8(360.0 + 120.0, 1.0, 1.0), hsvToRgb8(120.0, 1.0, 1.0));
  EXPECT_EQ(hsvToRgb8(-120.0, 1.0, 1.0), hsvToRgb8(240.0, 1.0, 1.0));
}

TEST(Color, GoldenAngleColoursAreDistinct) {
  std::set<Rgb> seen;
  for (std::uint64_t i = 0; i < 50; ++i) seen.insert(goldenAngleColor(i, 0.75, 0.9));
  EXPECT_EQ(seen.size(), 50u);
}

}  // namespace
}  // namespace dsgx::core
