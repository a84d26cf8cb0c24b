// The band under the particle view: colour bar with numeric labels, the field's name and units,
// and the simulated time. Drawn on the CPU into the Image (text by FreeType).
#pragma once
#include "render/colormap.hpp"
#include "render/image.hpp"
#include "render/text.hpp"

#include <array>
#include <string>
#include <vector>

namespace rolldem::render {

struct LegendSpec {
  enum class Kind { Continuous, Categorical, Bands };
  Kind kind = Kind::Continuous;
  std::string title; // "u_z [mm]" ('_' = subscript)
  const ColorTable* table = nullptr;
  double lo = 0, hi = 1; // Continuous: bar range in display units
  int count = 1;         // Categorical: swatches 0..count-1; Bands: number of bands
  std::string time_text; // "t = 0.1234 s"
};

// Height of the band for an image `width` px wide.
int legend_height(int width);
// Draws into rows [top, top + legend_height(width)) of image (already filled with background).
void draw_legend(Image& image, int top, const LegendSpec& spec, Font& font,
                 const std::array<double, 3>& background);

// Round tick values (1, 2, 5 x 10^k steps) inside [lo, hi], at most about max_ticks of them.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks, double* step = nullptr);
// A tick label with as many decimals as the step needs ("0.25", "20"; negative values with the
// minus sign U+2212, as UTF-8).
std::string format_tick(double value, double step);
// "t = 0.1234 s"
std::string format_time(double seconds);

} // namespace rolldem::render
