#include "app/profiles_output.hpp"

namespace rolldem {

namespace {
const char* const kComponents[9] = {"xx", "yy", "zz", "xy", "xz", "yz", "yx", "zx", "zy"};
} // namespace

std::vector<std::string> profile_columns(int axis) {
  const std::string a(1, "xyz"[axis]);
  std::vector<std::string> c = {"time",    "bin", a + "_lo", a + "_hi", "solid_fraction",
                                "density", "vx",  "vy",      "vz",      "temperature"};
  for (int q = 0; q < 9; ++q)
    c.push_back(std::string("contact_") + kComponents[q]);
  for (int q = 0; q < 6; ++q)
    c.push_back(std::string("kinetic_") + kComponents[q]);
  return c;
}

std::vector<double> profile_values(double time, int bin, const ProfileRow& r) {
  std::vector<double> v = {time,
                           static_cast<double>(bin),
                           r.lo,
                           r.hi,
                           r.solid_fraction,
                           r.density,
                           r.velocity[0],
                           r.velocity[1],
                           r.velocity[2],
                           r.temperature};
  v.insert(v.end(), r.contact, r.contact + 9);
  v.insert(v.end(), r.kinetic, r.kinetic + 6);
  return v;
}

} // namespace rolldem
