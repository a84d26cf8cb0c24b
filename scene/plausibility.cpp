#include "scene/plausibility.hpp"

#include "scene/toml_reader.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace rolldem::scene {
namespace {

using reader::fmt;
using reader::fmt_short;

std::string range_text(const PlausibleRange& r, const char* unit) {
  return "[" + fmt(r.lo) + ", " + fmt(r.hi) + "] " + unit;
}

//! The unit slip a density outside the range most likely is.
std::string density_hint(double v) {
  if (v < kPlausibleDensity.lo && kPlausibleDensity.contains(v * 1e3))
    return fmt(v) + " looks like g/cm^3: " + fmt_short(v * 1e3) + " kg/m^3?";
  return "is it in kg/m^3?";
}

std::string modulus_hint(double v) {
  if (v < kPlausibleYoungsModulus.lo) {
    if (v * 1e9 <= 1.2e12) // the stiffest solid (diamond) has about 1.2 TPa
      return fmt(v) + " looks like GPa: " + fmt_short(v * 1e9) + " Pa?";
    if (kPlausibleYoungsModulus.contains(v * 1e6))
      return fmt(v) + " looks like MPa: " + fmt_short(v * 1e6) + " Pa?";
  }
  return "is it in Pa?";
}

//! `shown`: the value as written (a radius, or a diameter twice the radius `r`).
std::string radius_hint(double r, double shown) {
  if (r > kPlausibleRadius.hi && kPlausibleRadius.contains(r * 1e-3))
    return fmt(shown) + " looks like mm: " + fmt_short(shown * 1e-3) + " m?";
  return "is it in m?";
}

class Checker {
public:
  Checker(const Scene& scene, std::vector<std::string>& out) : scene_(scene), out_(out) {}

  void add(Location at, const std::string& path, const std::string& what) {
    out_.push_back(place(scene_.source, at) + path + ": " + what);
  }
  void add(const toml::node& n, const std::string& path, const std::string& what) {
    add(reader::where(n), path, what);
  }

  static std::string place(const std::string& source, Location at) {
    std::string s = source;
    if (at.line > 0)
      s += ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
    return s + ": ";
  }

  void density(const toml::node& n, const std::string& path) {
    const auto v = n.value<double>();
    if (v && !kPlausibleDensity.contains(*v))
      add(n, path,
          fmt(*v) + " kg/m^3 is outside the plausible densities " +
              range_text(kPlausibleDensity, "kg/m^3") +
              " (the time step scales with its square root); " + density_hint(*v));
  }

  void modulus(const toml::node& n, const std::string& path) {
    const auto v = n.value<double>();
    if (v && !kPlausibleYoungsModulus.contains(*v))
      add(n, path,
          fmt(*v) + " Pa is outside the plausible Young's moduli " +
              range_text(kPlausibleYoungsModulus, "Pa") +
              " (the time step scales with its inverse square root); " + modulus_hint(*v));
  }

  void radius(const toml::node& n, const std::string& path) {
    const auto v = n.value<double>();
    if (v && !kPlausibleRadius.contains(*v))
      add(n, path,
          fmt(*v) + " m is outside the plausible radii " + range_text(kPlausibleRadius, "m") +
              "; " + radius_hint(*v, *v));
  }

  void diameter(const toml::node& n, const std::string& path) {
    const auto v = n.value<double>();
    if (v && !kPlausibleRadius.contains(0.5 * *v))
      add(n, path,
          "a diameter of " + fmt(*v) + " m (radius " + fmt(0.5 * *v) +
              " m) is outside the plausible radii " + range_text(kPlausibleRadius, "m") + "; " +
              radius_hint(0.5 * *v, *v));
  }

  //! diameter = [min, max], or table = [[d, fraction], ...], of [generate] or a component.
  void size_keys(const toml::table& t, const std::string& path) {
    if (const auto* d = t.get_as<toml::array>("diameter"))
      for (std::size_t k = 0; k < d->size(); ++k)
        diameter(*d->get(k), path + ".diameter[" + std::to_string(k) + "]");
    if (const auto* table = t.get_as<toml::array>("table"))
      for (std::size_t k = 0; k < table->size(); ++k)
        if (const auto* row = table->get_as<toml::array>(k); row && !row->empty())
          diameter(*row->get(0), path + ".table[" + std::to_string(k) + "][0]");
  }

private:
  const Scene& scene_;
  std::vector<std::string>& out_;
};

//! Each table of the array `key` of `root` (the section readers accepted its shape), with its path.
template <class F>
void each_table(const toml::table& root, std::string_view key, F&& f) {
  const auto* a = root.get_as<toml::array>(key);
  if (!a)
    return;
  for (std::size_t i = 0; i < a->size(); ++i)
    if (const auto* t = a->get_as<toml::table>(i))
      f(*t, std::string(key) + "[" + std::to_string(i) + "]");
}

} // namespace

std::vector<std::string> plausibility_warnings(const toml::table& root, const Scene& scene,
                                               const SourceLocations& where) {
  std::vector<std::string> out;
  Checker check(scene, out);
  each_table(root, "materials", [&](const toml::table& t, const std::string& path) {
    if (const auto* n = t.get("density"))
      check.density(*n, path + ".density");
    if (const auto* n = t.get("youngs_modulus"))
      check.modulus(*n, path + ".youngs_modulus");
  });
  each_table(root, "particles", [&](const toml::table& t, const std::string& path) {
    if (const auto* n = t.get("radius"))
      check.radius(*n, path + ".radius");
  });
  if (const auto* g = root.get_as<toml::table>("generate")) {
    check.size_keys(*g, "generate");
    each_table(*g, "components", [&](const toml::table& t, const std::string& path) {
      check.size_keys(t, "generate." + path);
    });
  }
  // [pack] particles follow those of [[particles]] and [generate]: one warning for the first
  // implausible radius (at its row in the pack file), with the count of the others.
  const std::size_t first = where.particle_positions.size() +
                            (scene.generate.enabled ? std::size_t(scene.generate.count) : 0);
  std::optional<std::size_t> bad;
  std::size_t n_bad = 0;
  for (std::size_t i = first; !scene.pack_file.empty() && i < scene.particles.size(); ++i)
    if (!kPlausibleRadius.contains(scene.particles[i].radius)) {
      if (!bad)
        bad = i - first;
      ++n_bad;
    }
  if (bad) {
    const double r = scene.particles[first + *bad].radius;
    Location at;
    if (*bad < where.pack_rows.size())
      at = {static_cast<std::uint32_t>(where.pack_rows[*bad].line),
            static_cast<std::uint32_t>(where.pack_rows[*bad].column[3])};
    out.push_back(Checker::place(scene.pack_file, at) + "pack particle " + std::to_string(*bad) +
                  " radius: " + fmt(r) + " m is outside the plausible radii " +
                  range_text(kPlausibleRadius, "m") +
                  (n_bad > 1 ? " (and " + std::to_string(n_bad - 1) + " more in this pack)" : "") +
                  "; " + radius_hint(r, r));
  }
  return out;
}

} // namespace rolldem::scene
