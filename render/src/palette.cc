#include "dsgx/render/palette.h"

#include <cmath>

namespace dsgx::render {

Rgb8 roomColor(int index) {
  if (index < 0) return {150, 150, 150};
  const double h = std::fmod(index * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  const double s = 0.75, v = 0.85;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = 1, g = x; break;
    case 1: r = x, g = 1; break;
    case 2: g = 1, b = x; break;
    case 3: g = x, b = 1; break;
    case 4: r = x, b = 1; break;
    default: r = 1, b = x; break;
  }
  auto c = [&](double u) { return static_cast<std::uint8_t>(255.0 * v * (1.0 - s + s * u)); };
  return {c(r), c(g), c(b)};
}

}  // namespace dsgx::render
