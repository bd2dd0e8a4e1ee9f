#include "dsgx/core/color.h"

#include <cmath>

namespace dsgx::core {

std::array<std::uint8_t, 3> hsvToRgb8(double hue_deg, double saturation, double value) {
  double hue = std::fmod(hue_deg, 360.0);
  if (hue < 0.0) hue += 360.0;
  const double h = hue / 60.0;  // sextant in [0, 6)
  const double c = value * saturation;
  const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  const double m = value - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  auto u8 = [m](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * (t + m))); };
  return {u8(r), u8(g), u8(b)};
}

std::array<std::uint8_t, 3> goldenAngleColor(std::uint64_t index, double saturation,
                                             double value) {
  return hsvToRgb8(static_cast<double>(index) * 137.508, saturation, value);
}

}  // namespace dsgx::core
