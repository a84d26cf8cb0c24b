#include "render/colormap.hpp"

#include <cmath>

namespace rolldem::render {

namespace {
const float kViridis[256][3] = {
#include "render/viridis_table.inc"
};

std::uint8_t to8(double c) {
  const double v = std::round(c * 255.0);
  return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
}
} // namespace

ColorTable ColorTable::continuous(Colormap map) {
  ColorTable t;
  t.name_ = std::string(name_of(map));
  t.continuous_ = true;
  t.entries_.resize(256);
  if (map == Colormap::Viridis) {
    for (int i = 0; i < 256; ++i)
      t.entries_[i] = {to8(kViridis[i][0]), to8(kViridis[i][1]), to8(kViridis[i][2])};
  } else {
    // From near-black to near-white, so that both ends stay visible on white or black.
    for (int i = 0; i < 256; ++i) {
      const std::uint8_t g = to8(0.08 + 0.84 * i / 255.0);
      t.entries_[i] = {g, g, g};
    }
  }
  return t;
}

ColorTable ColorTable::categorical_materials() {
  ColorTable t;
  t.name_ = "materials";
  t.continuous_ = false;
  // Okabe & Ito's colour-blind-safe set (2008), black replaced by a mid grey.
  t.entries_ = {{0, 114, 178},  {230, 159, 0}, {0, 158, 115},  {204, 121, 167},
                {86, 180, 233}, {213, 94, 0},  {240, 228, 66}, {128, 128, 128}};
  return t;
}

ColorTable ColorTable::categorical_layers(Colormap map) {
  const ColorTable c = continuous(map);
  ColorTable t;
  t.name_ = "layers";
  t.continuous_ = false;
  if (map == Colormap::Viridis)
    t.entries_ = {c.at(index_of(0.25, 256)), c.at(index_of(0.85, 256))};
  else
    t.entries_ = {c.at(index_of(0.2, 256)), c.at(index_of(0.8, 256))};
  return t;
}

int ColorTable::index_of(double t, int size) {
  if (!(t > 0))
    return 0; // also NaN
  if (t >= 1)
    return size - 1;
  const int i = static_cast<int>(t * size);
  return i < size ? i : size - 1;
}

Rgb8 ColorTable::color(double value, double lo, double hi) const {
  if (continuous_) {
    const double t = hi > lo ? (value - lo) / (hi - lo) : 0.5;
    return at(index_of(t, size()));
  }
  long i = std::isfinite(value) ? std::lround(std::floor(value)) : 0;
  i %= size();
  if (i < 0)
    i += size();
  return at(static_cast<int>(i));
}

} // namespace rolldem::render
