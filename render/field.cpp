#include "render/field.hpp"

namespace rolldem::render {

FieldInfo field_info(Field field) {
  const std::string key(name_of(field));
  switch (field) {
  case Field::Layers:
    return {field, key, "layers by reference height z_{ref}", 1, true};
  case Field::Ux:
    return {field, key, "u_x [mm]", 1e3, false};
  case Field::Uy:
    return {field, key, "u_y [mm]", 1e3, false};
  case Field::Uz:
    return {field, key, "u_z [mm]", 1e3, false};
  case Field::U:
    return {field, key, "|u| [mm]", 1e3, false};
  case Field::Speed:
    return {field, key, "|v| [m/s]", 1, false};
  case Field::Omega:
    return {field, key, "|\xCF\x89| [rad/s]", 1, false}; // omega
  case Field::Material:
    break;
  }
  return {Field::Material, key, "material", 1, true};
}

} // namespace rolldem::render
