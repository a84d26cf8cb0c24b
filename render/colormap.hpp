// Colour tables. A continuous map is a 256-entry table looked up by nearest entry; a categorical
// palette is a short list of distinct colours indexed modulo its size. The GPU shader uses the
// same tables and the same index rule, so colour(value) here is what a sphere's centre shows.
#pragma once
#include "render/render_settings.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rolldem::render {

using Rgb8 = std::array<std::uint8_t, 3>;

class ColorTable {
public:
  // Gray (dark = small, light = large) or viridis.
  static ColorTable continuous(Colormap map);
  // Distinct colours for indices (material numbers): a colour-blind-safe set of 8.
  static ColorTable categorical_materials();
  // Two alternating colours for the "layers" stripes, taken from the named continuous map.
  static ColorTable categorical_layers(Colormap map);

  bool is_continuous() const { return continuous_; }
  int size() const { return static_cast<int>(entries_.size()); }
  const std::vector<Rgb8>& entries() const { return entries_; }
  const std::string& name() const { return name_; }

  // Table index for a continuous map at t in [0, 1] (clamped; NaN -> 0).
  static int index_of(double t, int size);
  // Continuous: value normalised by [lo, hi]. Categorical: entry (int(value) mod size).
  Rgb8 color(double value, double lo, double hi) const;
  Rgb8 at(int index) const { return entries_[static_cast<std::size_t>(index)]; }

private:
  std::string name_;
  bool continuous_ = true;
  std::vector<Rgb8> entries_;
};

} // namespace rolldem::render
