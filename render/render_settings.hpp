//! What a frame shows and how: the renderer's settings as plain, already-valid values. The scene
//! file's [render] keys (docs/scene-file.md) and `rolldem render`'s options are checked once, where
//! they are read, with the name tables below; the renderer takes the enums and never re-checks a
//! string. A pure header: nothing of scene/, kernels/ or OpenGL.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace rolldem::render {

//! The per-particle quantity a frame is coloured by (render/field.hpp has labels and units).
enum class Field {
  Layers, //!< horizontal band of the reference height x_ref.z (integer 0 .. layers-1)
  Ux,     //!< displacement x - x_ref, components [m]
  Uy,
  Uz,
  U,        //!< |x - x_ref| [m]
  Speed,    //!< |v| [m/s]
  Omega,    //!< |omega| [rad/s]
  Material, //!< material index
};

enum class Colormap { Gray, Viridis };

enum class Projection { Orthographic, Perspective };

//! A key of the scene file and the value it names.
template <class E>
struct Named {
  std::string_view name;
  E value;
};

//! The name tables, in the order messages list the choices.
inline constexpr std::array<Named<Field>, 8> kFieldNames{{{"ux", Field::Ux},
                                                          {"uy", Field::Uy},
                                                          {"uz", Field::Uz},
                                                          {"u", Field::U},
                                                          {"speed", Field::Speed},
                                                          {"omega", Field::Omega},
                                                          {"material", Field::Material},
                                                          {"layers", Field::Layers}}};
inline constexpr std::array<Named<Colormap>, 2> kColormapNames{
    {{"gray", Colormap::Gray}, {"viridis", Colormap::Viridis}}};
inline constexpr std::array<Named<Projection>, 2> kProjectionNames{
    {{"orthographic", Projection::Orthographic}, {"perspective", Projection::Perspective}}};

namespace detail {
template <class E, std::size_t N>
constexpr std::string_view name_in(const std::array<Named<E>, N>& table, E value) {
  for (const auto& n : table)
    if (n.value == value)
      return n.name;
  return {};
}
template <class E, std::size_t N>
constexpr std::optional<E> value_in(const std::array<Named<E>, N>& table, std::string_view name) {
  for (const auto& n : table)
    if (n.name == name)
      return n.value;
  return std::nullopt;
}
} // namespace detail

//! Enum -> its name in the scene file ("uz", "viridis", "orthographic").
constexpr std::string_view name_of(Field f) {
  return detail::name_in(kFieldNames, f);
}
constexpr std::string_view name_of(Colormap c) {
  return detail::name_in(kColormapNames, c);
}
constexpr std::string_view name_of(Projection p) {
  return detail::name_in(kProjectionNames, p);
}

//! Name -> enum; empty for a name not in the table.
constexpr std::optional<Field> field_from_name(std::string_view name) {
  return detail::value_in(kFieldNames, name);
}
constexpr std::optional<Colormap> colormap_from_name(std::string_view name) {
  return detail::value_in(kColormapNames, name);
}
constexpr std::optional<Projection> projection_from_name(std::string_view name) {
  return detail::value_in(kProjectionNames, name);
}

//! A plane wall as a frame draws it (clipped to the fitted box).
struct WallPlane {
  std::array<double, 3> point{0, 0, 0};
  std::array<double, 3> normal{0, 0, 1};
};

//! Everything a Renderer draws with; the defaults are those of the scene file's [render].
struct RenderSettings {
  Field field = Field::Uz;
  Colormap colormap = Colormap::Viridis;
  std::optional<std::array<double, 2>> range; //!< colour range [SI]; empty = per frame
  int width = 1600;                           //!< px
  int height = 0;                             //!< px; 0 = from the fitted view's aspect ratio
  int layers = 8;                             //!< bands of Field::Layers
  Projection projection = Projection::Orthographic;
  std::array<double, 3> view_direction{0, 1, 0}; //!< the camera looks along this (side view)
  std::array<double, 3> up{0, 0, 1};
  std::optional<std::array<double, 3>> target; //!< look-at point; empty = centre of the box
  double fov_deg = 30;                         //!< perspective only
  double margin = 0.05;                        //!< fraction of the box added on each side
  std::array<double, 3> background{1, 1, 1};   //!< RGB in [0, 1]
  bool draw_walls = true;
};

} // namespace rolldem::render
