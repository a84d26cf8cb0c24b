// An 8-bit RGBA image in memory: row-major, row 0 at the top, 4 bytes per pixel.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rolldem::render {

using Rgba = std::array<std::uint8_t, 4>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba; // width * height * 4 bytes

  Image() = default;
  Image(int w, int h, Rgba fill = {0, 0, 0, 255})
      : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4) {
    for (std::size_t i = 0; i < rgba.size(); i += 4) {
      rgba[i] = fill[0];
      rgba[i + 1] = fill[1];
      rgba[i + 2] = fill[2];
      rgba[i + 3] = fill[3];
    }
  }

  std::uint8_t* px(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  const std::uint8_t* px(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  Rgba pixel(int x, int y) const {
    const std::uint8_t* p = px(x, y);
    return {p[0], p[1], p[2], p[3]};
  }
};

} // namespace rolldem::render
