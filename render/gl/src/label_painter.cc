#include "label_painter.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <vector>

#include "dsgx/core/error.h"

namespace dsgx::render::gl {
namespace {

// Code points of a UTF-8 string; a malformed byte becomes U+FFFD.
std::vector<char32_t> decodeUtf8(const std::string& s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + extra >= s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : c & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto n = static_cast<unsigned char>(s[i + k]);
      if ((n >> 6) != 2) ok = false;
      cp = (cp << 6) | (n & 0x3F);
    }
    out.push_back(ok ? cp : 0xFFFD);
    i += ok ? extra + 1 : 1;
  }
  return out;
}

void blend(RgbaImage& img, int x, int y, Rgb8 c, double alpha) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || alpha <= 0.0) return;
  std::uint8_t* p = img.pixel(x, y);
  const double a = std::min(alpha, 1.0);
  for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(a * c[k] + (1.0 - a) * p[k]));
  p[3] = 255;
}

void fillRect(RgbaImage& img, int x0, int y0, int x1, int y1, Rgb8 c, double alpha) {
  for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) blend(img, x, y, c, alpha);
}

}  // namespace

struct LabelPainter::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
};

LabelPainter::LabelPainter(const std::string& font_path) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library)) throw std::runtime_error("FreeType initialisation failed");
  if (FT_New_Face(impl_->library, font_path.c_str(), 0, &impl_->face)) {
    FT_Done_FreeType(impl_->library);
    throw InputError("label font '" + font_path +
                     "' cannot be read by FreeType (config key view.label_font; Debian: fonts-dejavu-core)");
  }
}

LabelPainter::~LabelPainter() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

void LabelPainter::draw(RgbaImage& image, const Eigen::Vector2d& anchor, const std::string& text,
                        Rgb8 accent, int size_px, double lift_px) const {
  FT_Face face = impl_->face;
  if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(std::max(size_px, 1)))) return;
  struct Glyph {
    std::vector<std::uint8_t> coverage;
    int width = 0, rows = 0, left = 0, top = 0, pen_x = 0;
  };
  std::vector<Glyph> glyphs;
  int pen = 0;
  FT_UInt previous = 0;
  for (const char32_t cp : decodeUtf8(text)) {
    const FT_UInt index = FT_Get_Char_Index(face, cp);
    if (previous && index && FT_HAS_KERNING(face)) {
      FT_Vector k;
      if (!FT_Get_Kerning(face, previous, index, FT_KERNING_DEFAULT, &k)) pen += static_cast<int>(k.x >> 6);
    }
    if (FT_Load_Glyph(face, index, FT_LOAD_RENDER)) continue;
    const FT_Bitmap& bm = face->glyph->bitmap;
    Glyph g;
    g.width = static_cast<int>(bm.width);
    g.rows = static_cast<int>(bm.rows);
    g.left = face->glyph->bitmap_left;
    g.top = face->glyph->bitmap_top;
    g.pen_x = pen;
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.width; ++c) g.coverage.push_back(bm.buffer[r * bm.pitch + c]);
    glyphs.push_back(std::move(g));
    pen += static_cast<int>(face->glyph->advance.x >> 6);
    previous = index;
  }
  const int ascent = static_cast<int>(face->size->metrics.ascender >> 6);
  const int descent = static_cast<int>(-(face->size->metrics.descender >> 6));
  const int pad = std::max(2, size_px / 4), border = std::max(1, size_px / 12);
  const int box_w = pen + 2 * pad, box_h = ascent + descent + 2 * pad;
  const int x0 = static_cast<int>(std::lround(anchor.x() - 0.5 * box_w));
  const int y1 = static_cast<int>(std::lround(anchor.y() - lift_px));
  const int y0 = y1 - box_h;
  fillRect(image, x0, y0, x0 + box_w, y1, accent, 1.0);
  fillRect(image, x0 + border, y0 + border, x0 + box_w - border, y1 - border, {255, 255, 255}, 0.9);
  const int baseline = y0 + pad + ascent;
  constexpr Rgb8 kText{25, 25, 25};
  for (const Glyph& g : glyphs)
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.width; ++c)
        blend(image, x0 + pad + g.pen_x + g.left + c, baseline - g.top + r, kText,
              g.coverage[static_cast<std::size_t>(r) * g.width + c] / 255.0);
}

}  // namespace dsgx::render::gl
