#pragma once
// Colours for pictures and graph attributes.
#include <array>
#include <cstdint>

namespace dsgx::core {

// HSV → 8-bit RGB: hue in degrees (any value, taken mod 360), saturation and value in [0, 1].
std::array<std::uint8_t, 3> hsvToRgb8(double hue_deg, double saturation, double value);

// The i-th colour of a sequence of distinct, stable colours: hues a golden angle (137.508°)
// apart, so neighbouring indices never look alike however many there are.
std::array<std::uint8_t, 3> goldenAngleColor(std::uint64_t index, double saturation,
                                             double value);

}  // namespace dsgx::core
