#pragma once
// Offscreen OpenGL rendering of a ViewScene, with no display: an EGL context (Mesa's
// surfaceless platform, else a pbuffer on the default display), a multisampled framebuffer
// resolved to RGBA, then labels rasterised with FreeType on top. Works with Mesa's software
// rasteriser (llvmpipe) on machines without a GPU; uses a GPU when the driver offers one.
// EGL, GL and FreeType types stay in src/.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dsgx/render/gl/view_camera.h"
#include "dsgx/render/gl/view_config.h"
#include "dsgx/render/gl/view_scene.h"

namespace dsgx::render::gl {

// 8-bit RGBA, rows top to bottom.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
};

// The background every picture starts from (RGB).
inline constexpr Rgb8 kBackground{255, 255, 255};

class SceneRenderer {
 public:
  // Creates the EGL context and compiles the shaders; throws std::runtime_error saying why
  // when no context can be made, InputError when the label font cannot be read.
  explicit SceneRenderer(const ViewConfig& config);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Uploads the geometry once; several cameras may then render it (a turntable).
  void setScene(const ViewScene& scene);
  // Renders the current scene; width and height in [1, 16384].
  RgbaImage render(const ViewCamera& camera, int width, int height);

  // "EGL platform: GL_RENDERER (GL_VERSION), N x MSAA", for logs.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNG through OpenCV, written atomically (temp file + rename).
void writePng(const RgbaImage& image, const std::filesystem::path& path);

}  // namespace dsgx::render::gl
