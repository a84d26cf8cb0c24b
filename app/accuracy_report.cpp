#include "accuracy_report.hpp"

#include "scene/accuracy_presets.hpp"

#include <cstdio>

namespace rolldem {

std::string accuracy_line(const scene::Simulation& s) {
  const scene::AccuracyPreset* p = scene::accuracy_preset(s.accuracy);
  if (!p)
    return "rolldem: unknown accuracy preset \"" + s.accuracy + "\"";
  char buf[512];
  if (s.contact_law == scene::ContactLawKind::Hooke) { // the presets were measured with Hertz
    if (s.dt)
      std::snprintf(buf, sizeof buf, "dt = %g s", *s.dt);
    else
      std::snprintf(buf, sizeof buf,
                    "dt = %g x the lightest pair's collision time pi / sqrt(kn/m* - "
                    "(gamma_n/2)^2) (dt_fraction)",
                    s.dt_collision_fraction);
    return std::string("rolldem: contact_law \"hooke\": ") + buf +
           "; the accuracy presets' measured errors (docs/validation.md) are Hertz's and do not "
           "apply";
  }
  std::string own;
  if (s.dt) {
    std::snprintf(buf, sizeof buf, "dt = %g s", *s.dt);
    own = buf;
  } else if (s.dt_fraction_given) {
    std::snprintf(buf, sizeof buf, "dt_fraction = %g", s.dt_rayleigh_fraction);
    own = buf;
  }
  if (s.skin_fraction_given) {
    std::snprintf(buf, sizeof buf, "skin_fraction = %g", s.skin_fraction);
    own += (own.empty() ? "" : ", ") + std::string(buf);
  }
  if (s.precision_given && s.precision != precision_of(p->precision)) {
    std::snprintf(buf, sizeof buf, "precision = \"%s\"", precision_name(s.precision));
    own += (own.empty() ? "" : ", ") + std::string(buf);
  }
  std::string line = "rolldem: accuracy \"" + s.accuracy + "\": ";
  if (!own.empty())
    return line + "the file's " + own +
           " overrides the preset, so its measured errors (docs/validation.md) do not apply";
  std::snprintf(buf, sizeof buf, "dt %.2f Rayleigh times, skin %.2f r_min, %s precision; ",
                p->dt_fraction, p->skin_fraction, p->precision);
  line += buf;
  line += "errors it showed in rolldem bench error-vs-time (docs/validation.md):";
  for (size_t k = 0; k < p->measured.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s %s %.1e", k ? "," : "", p->measured[k].case_name,
                  p->measured[k].error);
    line += buf;
  }
  if (p->wall_noise_floor > 0) {
    std::snprintf(buf, sizeof buf, " (its noise floor %.1e)", p->wall_noise_floor);
    line += buf;
  }
  return line;
}

void print_accuracy(const scene::Simulation& simulation) {
  std::fprintf(stderr, "%s\n", accuracy_line(simulation).c_str());
}

} // namespace rolldem
