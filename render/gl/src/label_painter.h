#pragma once
// Text labels rasterised with FreeType straight into a finished RGBA picture: each label is a
// light box with a border in its node's colour and dark anti-aliased text, centred above its
// anchor pixel. Labels go on top of the 3D rendering so they are never hidden or blurred.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "dsgx/render/gl/scene_renderer.h"

namespace dsgx::render::gl {

class LabelPainter {
 public:
  // Throws InputError naming the font file when FreeType cannot open it.
  explicit LabelPainter(const std::string& font_path);
  ~LabelPainter();
  LabelPainter(const LabelPainter&) = delete;
  LabelPainter& operator=(const LabelPainter&) = delete;

  // `text` is UTF-8; `size_px` the nominal text height; the box's bottom edge sits `lift_px`
  // above `anchor` (pixel coordinates, y down).
  void draw(RgbaImage& image, const Eigen::Vector2d& anchor, const std::string& text, Rgb8 accent,
            int size_px, double lift_px) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsgx::render::gl
