#include "render/field.hpp"

#include "render/render_error.hpp"

namespace rolldem::render {

FieldInfo field_info(const std::string& key) {
  if (key == "layers")
    return {Field::Layers, key, "layers by reference height z_{ref}", 1, true};
  if (key == "ux")
    return {Field::Ux, key, "u_x [mm]", 1e3, false};
  if (key == "uy")
    return {Field::Uy, key, "u_y [mm]", 1e3, false};
  if (key == "uz")
    return {Field::Uz, key, "u_z [mm]", 1e3, false};
  if (key == "u")
    return {Field::U, key, "|u| [mm]", 1e3, false};
  if (key == "speed")
    return {Field::Speed, key, "|v| [m/s]", 1, false};
  if (key == "omega")
    return {Field::Omega, key, "|\xCF\x89| [rad/s]", 1, false}; // omega
  if (key == "material")
    return {Field::Material, key, "material", 1, true};
  throw RenderError("render: unknown field \"" + key +
                    "\" (expected layers, ux, uy, uz, u, speed, omega or material)");
}

} // namespace rolldem::render
