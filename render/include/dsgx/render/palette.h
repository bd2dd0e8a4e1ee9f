#pragma once
// Display colours shared by every picture dsgx draws of a scene graph (app/plan_image.cc's
// top-down map, render/gl's layered 3D view), so that a room has the same colour in both.
#include <array>
#include <cstdint>

namespace dsgx::render {

// RGB in [0, 255].
using Rgb8 = std::array<std::uint8_t, 3>;

// A distinct, stable colour per room index (0, 1, 2, ... in sorted room-id order): hues spaced
// by the golden angle at saturation 0.75, value 0.85. A negative index (no room) is grey.
Rgb8 roomColor(int index);

}  // namespace dsgx::render
