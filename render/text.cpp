#include "render/text.hpp"

#include "render/render_error.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

namespace rolldem::render {

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face)
      FT_Done_Face(face);
    if (library)
      FT_Done_FreeType(library);
  }
};

Font::Font(const std::string& path) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library))
    throw RenderError("render: FreeType could not be initialised");
  if (FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face))
    throw RenderError("render: cannot load the font " + path +
                      " (Debian package fonts-dejavu-core)");
}

Font::~Font() = default;

namespace {
// Decodes UTF-8; invalid bytes become U+FFFD.
std::u32string decode_utf8(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t code = len == 1 ? c : (c & (0x7F >> len));
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      ok = ok && (d >> 6) == 2;
      code = (code << 6) | (d & 0x3F);
    }
    out.push_back(ok ? code : 0xFFFD);
    i += ok ? len : 1;
  }
  return out;
}
} // namespace

std::vector<Font::Piece> Font::layout(const std::string& text, int pixel_size) const {
  const std::u32string u = decode_utf8(text);
  const int sub_size = std::max(6, static_cast<int>(std::lround(0.7 * pixel_size)));
  const int sub_dy = static_cast<int>(std::lround(0.22 * pixel_size));
  std::vector<Piece> pieces;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (u[i] == U'_' && i + 1 < u.size()) {
      if (u[i + 1] == U'{') {
        std::size_t j = i + 2;
        for (; j < u.size() && u[j] != U'}'; ++j)
          pieces.push_back({u[j], sub_size, sub_dy});
        i = j;
      } else {
        pieces.push_back({u[i + 1], sub_size, sub_dy});
        ++i;
      }
      continue;
    }
    pieces.push_back({u[i], pixel_size, 0});
  }
  return pieces;
}

const Font::Glyph& Font::glyph(char32_t code, int pixel_size) {
  const auto key = std::make_pair(code, pixel_size);
  auto it = cache_.find(key);
  if (it != cache_.end())
    return it->second;
  FT_Face face = impl_->face;
  Glyph g;
  if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_size)) == 0 &&
      FT_Load_Char(face, code, FT_LOAD_RENDER) == 0) {
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bm = slot->bitmap;
    g.left = slot->bitmap_left;
    g.top = slot->bitmap_top;
    g.width = static_cast<int>(bm.width);
    g.rows = static_cast<int>(bm.rows);
    g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
    g.coverage.resize(static_cast<std::size_t>(g.width) * g.rows);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.width; ++c) {
        std::uint8_t a;
        if (bm.pixel_mode == FT_PIXEL_MODE_MONO)
          a = (bm.buffer[r * bm.pitch + c / 8] >> (7 - c % 8)) & 1 ? 255 : 0;
        else
          a = bm.buffer[r * bm.pitch + c];
        g.coverage[static_cast<std::size_t>(r) * g.width + c] = a;
      }
  }
  return cache_.emplace(key, std::move(g)).first->second;
}

Font::Extent Font::measure(const std::string& text, int pixel_size) {
  Extent e;
  for (const Piece& p : layout(text, pixel_size)) {
    const Glyph& g = glyph(p.code, p.size);
    e.width += g.advance;
    if (g.rows > 0) {
      e.ascent = std::max(e.ascent, g.top - p.dy);
      e.descent = std::max(e.descent, g.rows - g.top + p.dy);
    }
  }
  return e;
}

void Font::draw(Image& image, const std::string& text, int x, int baseline_y, int pixel_size,
                const std::array<std::uint8_t, 3>& color) {
  int pen = x;
  for (const Piece& p : layout(text, pixel_size)) {
    const Glyph& g = glyph(p.code, p.size);
    const int x0 = pen + g.left, y0 = baseline_y + p.dy - g.top;
    for (int r = 0; r < g.rows; ++r) {
      const int y = y0 + r;
      if (y < 0 || y >= image.height)
        continue;
      for (int c = 0; c < g.width; ++c) {
        const int xx = x0 + c;
        if (xx < 0 || xx >= image.width)
          continue;
        const unsigned a = g.coverage[static_cast<std::size_t>(r) * g.width + c];
        if (a == 0)
          continue;
        std::uint8_t* d = image.px(xx, y);
        for (int k = 0; k < 3; ++k)
          d[k] = static_cast<std::uint8_t>((color[k] * a + d[k] * (255 - a) + 127) / 255);
      }
    }
    pen += g.advance;
  }
}

} // namespace rolldem::render
