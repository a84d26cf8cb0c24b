// The per-particle quantities a frame can be coloured by, with their display names and units.
#pragma once
#include "render/render_settings.hpp"

#include <string>

namespace rolldem::render {

struct FieldInfo {
  Field field;
  std::string key;      // as in the scene file: "uz"
  std::string label;    // for the colour bar, '_' = subscript: "u_z [mm]"
  double display_scale; // SI value * display_scale = number shown on the bar (m -> mm: 1e3)
  bool categorical;     // integer-valued (layers, material): no continuous colour bar
};

FieldInfo field_info(Field field);

} // namespace rolldem::render
