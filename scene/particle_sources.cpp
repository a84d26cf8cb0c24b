//! Generated and packed particles, and the checks over all particles (particle_sources.hpp).
#include "scene/particle_sources.hpp"

#include "scene/generate_particles.hpp"
#include "scene/memory_check.hpp"
#include "scene/pack_io.hpp"
#include "scene/toml_reader.hpp"
#include "scene/validate_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <new>
#include <optional>
#include <string_view>

namespace rolldem::scene {
namespace {

using reader::fmt_short;
using reader::label;
using reader::NameIndex;
using reader::quote;
using reader::Reporter;
using reader::suggestion;

void add_generated(Scene& scene, const SourceLocations& where, const Reporter& rep) {
  const Generate& g = scene.generate;
  std::vector<Particle> cloud;
  try {
    cloud = generate_particles(g);
  } catch (const SceneError& e) {
    std::string_view what = e.what();
    if (what.rfind("generate: ", 0) == 0)
      what.remove_prefix(10);
    rep.fail(where.generate, "generate", what);
  } catch (const std::bad_alloc&) {
    rep.fail(where.generate, "generate",
             "not enough memory for count = " + std::to_string(g.count) + " particles");
  }
  scene.particles.insert(scene.particles.end(), std::make_move_iterator(cloud.begin()),
                         std::make_move_iterator(cloud.end()));
}

// `particle_names`: the names so far, in the order the section readers defined them.
void add_pack(Scene& scene, SourceLocations& where, const Reporter& rep,
              NameIndex& particle_names) {
  auto fail = [&](std::string_view what) { rep.fail(where.pack_file, "pack.file", what); };
  Pack pk;
  try {
    pk = read_pack(scene.pack_file);
  } catch (const SceneError& e) {
    fail(e.what()); // already "<pack file>:<line>: <what>"
  }
  NameIndex material_names("material");
  for (std::size_t m = 0; m < scene.materials.size(); ++m)
    material_names.insert(scene.materials[m].name, m, "materials[" + std::to_string(m) + "]");
  const std::size_t first = scene.particles.size();
  // read_pack refused values that are not finite numbers and repeated ids.
  auto in_file = [&](std::size_t k, int field) {
    return " (pack file " + pack_place(pk, k, field) + ")";
  };
  for (std::size_t k = 0; k < pk.particles.size(); ++k) {
    const Particle& p = pk.particles[k];
    const std::string who = "pack particle " + std::to_string(k);
    if (material_names.owner(p.material) == nullptr)
      fail(who + " has material " + quote(p.material) + ", which the scene does not define" +
           suggestion(p.material, material_names.names()) + in_file(k, 2));
    if (!p.name.empty()) {
      if (const std::string* other = particle_names.owner(p.name))
        fail(who + " is named " + quote(p.name) + ", like " + *other +
             "; particle names must be unique" + in_file(k, 1));
      particle_names.insert(p.name, first + k, who);
    }
  }
  where.pack_rows = pk.rows;
  scene.particles.insert(scene.particles.end(), std::make_move_iterator(pk.particles.begin()),
                         std::make_move_iterator(pk.particles.end()));
}

// Where particle i came from, for geometry messages: [[particles]], [generate] or [pack].
struct Origin {
  Location where;
  std::string path;  // key path of the message
  std::string label; // how the message names the particle
  std::string note;  // appended to the message
};

// `field`: the pack column a [pack] particle's message points at (4 = x).
Origin origin(const Scene& scene, const SourceLocations& where, std::size_t i, int field = 4) {
  const std::size_t n_file = where.particle_positions.size();
  const std::size_t n_generated =
      scene.generate.enabled ? static_cast<std::size_t>(scene.generate.count) : 0;
  if (i < n_file)
    return {where.particle_positions[i], "particles[" + std::to_string(i) + "].position",
            label("particles", i, scene.particles[i].name), ""};
  if (i < n_file + n_generated)
    return {where.generate, "generate", "generated particle " + std::to_string(i - n_file),
            " (region_min and region_max must keep the cloud clear of walls and other "
            "particles)"};
  const Particle& p = scene.particles[i];
  const std::size_t k = i - n_file - n_generated;
  std::string place = scene.pack_file;
  if (k < where.pack_rows.size())
    place += ":" + std::to_string(where.pack_rows[k].line) + ":" +
             std::to_string(where.pack_rows[k].column[field]);
  return {where.pack_file, "pack.file",
          "pack particle " + std::to_string(k) + (p.name.empty() ? "" : " " + quote(p.name)),
          " (pack file " + place + ")"};
}

} // namespace

void require_particles(const Scene& scene, const SourceLocations& where) {
  if (scene.particles.empty())
    Reporter(scene.source).fail(where.particles, "particles", "scene has no particles");
}

void add_particle_sources(Scene& scene, SourceLocations& where) {
  const Reporter rep(scene.source);
  // The [[particles]] names, as the section readers indexed them (same order of insertion, so
  // suggestions come out the same).
  NameIndex particle_names("particle");
  for (std::size_t i = 0; i < where.particle_positions.size(); ++i)
    if (!scene.particles[i].name.empty())
      particle_names.insert(scene.particles[i].name, i, "particles[" + std::to_string(i) + "]");
  if (scene.generate.enabled)
    add_generated(scene, where, rep);
  if (!scene.pack_file.empty())
    add_pack(scene, where, rep, particle_names);
  require_particles(scene, where);
  if (const std::string why = memory_shortfall(static_cast<double>(scene.particles.size()));
      !why.empty())
    rep.fail("particles", why);
  for (const auto& ref : where.probe_particles) {
    const std::string& name = scene.probes[ref.probe].particle;
    if (!particle_names.owner(name))
      rep.fail(ref.where, "probes[" + std::to_string(ref.probe) + "].particle",
               particle_names.unknown(name));
  }
}

// A periodic length below 2 x (d_max + skin) would let a pair meet two images of each other
// within the list's cutoff (kernels/periodic_box.hpp): refused with the largest skin any stage
// uses.
static void check_periodic_lengths(const Scene& scene, const SourceLocations& where,
                                   const Reporter& rep) {
  const auto& sim = scene.simulation;
  if (!sim.any_periodic() || scene.particles.empty())
    return;
  double r_min = scene.particles[0].radius, r_max = r_min;
  for (const Particle& p : scene.particles) {
    r_min = std::min(r_min, p.radius);
    r_max = std::max(r_max, p.radius);
  }
  double skin_fraction = sim.skin_fraction;
  for (const Stage& st : scene.stages)
    if (st.skin_fraction)
      skin_fraction = std::max(skin_fraction, *st.skin_fraction);
  const double need = 2 * (2 * r_max + skin_fraction * r_min);
  for (int d = 0; d < 3; ++d) {
    const double length = (*sim.domain_max)[d] - (*sim.domain_min)[d];
    if (sim.periodic[d] && length < need)
      rep.fail(where.periodic, "simulation.periodic",
               std::string("the domain is ") + fmt_short(length) + " m along the periodic axis " +
                   "xyz"[d] + ", thinner than 2 x (d_max + skin) = " + fmt_short(need) +
                   " m (d_max " + fmt_short(2 * r_max) + " m, skin " +
                   fmt_short(skin_fraction * r_min) +
                   " m): a pair would meet two images of each other; widen the domain");
  }
}

// The first overlapping pair, across the periodic faces too: spheres within a diameter of a
// periodic face get images beyond the opposite one (indices mapped back to the particles).
static std::optional<detail::PairOverlap> pair_overlap(const Scene& scene) {
  const auto& ps = scene.particles;
  const auto& sim = scene.simulation;
  if (!sim.any_periodic())
    return detail::find_pair_overlap(ps);
  double r_max = 0;
  for (const Particle& p : ps)
    r_max = std::max(r_max, p.radius);
  std::vector<Particle> all = ps;
  std::vector<std::size_t> source(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i)
    source[i] = i;
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (int code = 0; code < 27; ++code) {
      const int shift[3] = {code % 3 - 1, code / 3 % 3 - 1, code / 9 - 1};
      bool useful = code != 13; // 13: no shift
      Particle image = ps[i];
      for (int d = 0; d < 3 && useful; ++d) {
        if (shift[d] == 0)
          continue;
        const double lo = (*sim.domain_min)[d], hi = (*sim.domain_max)[d];
        const double x = ps[i].position[d];
        // An image one length up is near the upper face only if x is near the lower one.
        useful = sim.periodic[d] && (shift[d] > 0 ? x - lo : hi - x) < 2 * r_max;
        image.position[d] = x + shift[d] * (hi - lo);
      }
      if (useful) {
        all.push_back(image);
        source.push_back(i);
      }
    }
  if (all.size() == ps.size())
    return detail::find_pair_overlap(ps);
  auto o = detail::find_pair_overlap(all);
  if (!o)
    return o;
  const std::size_t a = source[o->first], b = source[o->second];
  o->first = std::min(a, b);
  o->second = std::max(a, b);
  return o;
}

void check_geometry(const Scene& scene, const SourceLocations& where) {
  const Reporter rep(scene.source);
  const auto& ps = scene.particles;
  if (const auto& lo = scene.simulation.domain_min) {
    const auto& hi = *scene.simulation.domain_max;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto& x = ps[i].position;
      int outside = -1; // the first coordinate outside
      for (int k = 2; k >= 0; --k)
        if (!(x[k] >= (*lo)[k] && x[k] <= hi[k]))
          outside = k;
      if (outside < 0)
        continue;
      const Origin o = origin(scene, where, i, 4 + outside);
      rep.fail(o.where, o.path,
               o.label + ": centre (" + fmt_short(x[0]) + ", " + fmt_short(x[1]) + ", " +
                   fmt_short(x[2]) +
                   ") m lies outside the domain simulation.domain_min .. domain_max (line " +
                   std::to_string(where.domain_max.line) + ")" + o.note);
    }
  }
  check_periodic_lengths(scene, where, rep);
  if (const auto w = detail::find_wall_overlap(scene)) {
    const Particle& p = ps[w->particle];
    const Origin o = origin(scene, where, w->particle);
    rep.fail(o.where, o.path,
             o.label + " overlaps wall " + label("walls", w->wall, scene.walls[w->wall].name) +
                 ": centre is " + fmt_short(w->distance) +
                 " m from the plane, less than 0.99 * radius " + fmt_short(p.radius) + " m" +
                 o.note);
  }
  if (const auto o = pair_overlap(scene)) {
    const Particle &a = ps[o->first], &b = ps[o->second];
    const Origin later = origin(scene, where, o->second);
    rep.fail(later.where, later.path,
             later.label + " overlaps " + origin(scene, where, o->first).label + " by " +
                 fmt_short(o->overlap) + " m, more than 1% of the smaller radius " +
                 fmt_short(std::min(a.radius, b.radius)) + " m" + later.note);
  }
}

} // namespace rolldem::scene
