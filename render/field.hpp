// The per-particle quantities a frame can be coloured by, with their display names and units.
#pragma once
#include <string>

namespace rolldem::render {

enum class Field {
  Layers, // horizontal band of the reference height x_ref.z (integer 0 .. layers-1)
  Ux,     // displacement x - x_ref, components [m]
  Uy,
  Uz,
  U,        // |x - x_ref| [m]
  Speed,    // |v| [m/s]
  Omega,    // |omega| [rad/s]
  Material, // material index
};

struct FieldInfo {
  Field field;
  std::string key;      // as in the scene file: "uz"
  std::string label;    // for the colour bar, '_' = subscript: "u_z [mm]"
  double display_scale; // SI value * display_scale = number shown on the bar (m -> mm: 1e3)
  bool categorical;     // integer-valued (layers, material): no continuous colour bar
};

// Throws RenderError for an unknown key (lists the known ones).
FieldInfo field_info(const std::string& key);

} // namespace rolldem::render
