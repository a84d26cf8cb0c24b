// Text rasterised by FreeType and blended into an Image on the CPU. UTF-8 input; '_' makes the
// next character (or a {group}) a subscript, e.g. "u_z [mm]".
#pragma once
#include "render/image.hpp"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rolldem::render {

inline const char* default_font_path() {
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

class Font {
public:
  explicit Font(const std::string& path = default_font_path()); // throws RenderError
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  struct Extent {
    int width = 0;   // advance width [px]
    int ascent = 0;  // above the baseline [px]
    int descent = 0; // below the baseline [px], >= 0
  };
  Extent measure(const std::string& text, int pixel_size);
  // Draws text with its baseline at y, starting at x; color blended by glyph coverage.
  void draw(Image& image, const std::string& text, int x, int baseline_y, int pixel_size,
            const std::array<std::uint8_t, 3>& color);

private:
  struct Glyph {
    int left = 0, top = 0, width = 0, rows = 0, advance = 0; // px; advance rounded
    std::vector<std::uint8_t> coverage;                      // rows * width
  };
  struct Piece {
    char32_t code;
    int size;
    int dy; // baseline shift, positive = down
  };
  const Glyph& glyph(char32_t code, int pixel_size);
  std::vector<Piece> layout(const std::string& text, int pixel_size) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::map<std::pair<char32_t, int>, Glyph> cache_;
};

} // namespace rolldem::render
