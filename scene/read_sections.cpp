//! The section readers (read_sections.hpp).
#include "scene/read_sections.hpp"
#include "scene/accuracy_presets.hpp"

#include "scene/memory_check.hpp"
#include "scene/particle_sources.hpp"
#include "scene/read_groups.hpp"
#include "scene/read_parallel.hpp"
#include "scene/read_profiles.hpp"
#include "scene/size_distribution.hpp"
#include "scene/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <utility>

namespace rolldem::scene {
namespace {

using namespace reader;

// A sum of fractions in a message: 10 significant digits (0.3 + 0.3 + 0.3 is "0.9").
std::string fmt_sum(double sum) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", sum);
  return buf;
}

class SceneParser {
public:
  SceneParser(const toml::table& root, std::string source)
      : rep_(source), root_(root), source_(std::move(source)) {}

  SceneDescription parse() {
    const Fields top(rep_, root_, "",
                     {"simulation", "output", "materials", "interactions", "walls", "particles",
                      "generate", "pack", "probes", "render", "stages", "variants", "quick",
                      "parallel", "groups", "profiles"});
    scene_.source = source_;
    scene_.name = std::filesystem::path(source_).stem().string();
    simulation(top);
    output(top);
    materials(top);
    interactions(top);
    walls(top);
    particles(top);
    generate(top);
    pack(top);
    if (!scene_.generate.enabled && scene_.pack_file.empty())
      require_particles(scene_, where_); // else once they are added
    probes(top);
    render(top);
    stages(top);
    variants(top);
    read_parallel(rep_, source_, top, scene_.parallel);           // scene/read_parallel.cpp
    read_groups(rep_, top, scene_);                               // scene/read_groups.cpp
    read_profiles(rep_, top, scene_.simulation, scene_.profiles); // scene/read_profiles.cpp
    if (!top.has("output"))
      scene_.output.every = scene_.simulation.duration / 1000;
    return {std::move(scene_), std::move(where_)};
  }

private:
  // A missing section reads as an empty table, so its first required key is what gets reported.
  const toml::table& section(const Fields& top, std::string_view key) {
    if (auto v = top.maybe(key))
      return table_of(*v);
    return empty_;
  }

  void simulation(const Fields& top) {
    const Fields f(rep_, section(top, "simulation"), "simulation",
                   {"name", "duration", "dt", "dt_fraction", "gravity", "skin_fraction",
                    "max_overlap_fraction", "domain_min", "domain_max", "accuracy", "precision",
                    "periodic", "contact_law", "limit_damping"});
    Simulation& s = scene_.simulation;
    // The law first: it decides the materials' keys and what dt_fraction is a fraction of.
    if (auto v = f.maybe("contact_law"))
      s.contact_law =
          Choice{{"hertz", "hooke"}}(*v) == "hooke" ? ContactLawKind::Hooke : ContactLawKind::Hertz;
    const bool hooke = s.contact_law == ContactLawKind::Hooke;
    if (auto v = f.maybe("limit_damping")) {
      if (!hooke)
        v->fail("limit_damping is a key of contact_law = \"hooke\" (the Hertz force is never "
                "attractive)");
      s.limit_damping = Bool{}(*v);
    }
    if (auto v = f.maybe("name")) {
      scene_.name = kName(*v);
      check_path_safe(*v, scene_.name, "folder"); // the app's default output folder is out/<name>/
    }
    // [[stages]] carry their own durations; without them the run is one stage of this length.
    const auto stages = top.maybe("stages");
    const bool has_stages =
        stages && !(stages->node.is_array() && stages->node.as_array()->empty());
    duration_given_ = f.has("duration");
    if (has_stages)
      f.opt("duration", s.duration, Number{kPositive});
    else
      s.duration = f.req("duration", Number{kPositive});
    if (auto v = f.maybe("dt")) {
      if (v->node.is_string()) {
        if (const std::string word = String{}(*v); word != "auto")
          v->fail("expected \"auto\" or a number of seconds (got " + quote(word) + ")");
      } else {
        if (!v->node.is_number())
          v->fail("expected \"auto\" or a number of seconds, got " + type_name(v->node));
        s.dt = Number{kPositive}(*v);
      }
    }
    // The preset first: explicit dt_fraction and skin_fraction keys override its settings.
    if (auto v = f.maybe("accuracy")) {
      std::vector<std::string_view> names;
      for (const auto& p : kAccuracyPresets)
        names.push_back(p.name);
      s.accuracy = Choice{names}(*v);
    }
    const AccuracyPreset& preset = *accuracy_preset(s.accuracy);
    s.dt_rayleigh_fraction = preset.dt_fraction;
    s.skin_fraction = preset.skin_fraction;
    s.precision = precision_of(preset.precision);
    if (auto v = f.maybe("precision")) {
      s.precision = precision_of(Choice{{"double", "mixed", "float"}}(*v));
      s.precision_given = true;
    }
    s.dt_fraction_given = f.has("dt_fraction");
    s.skin_fraction_given = f.has("skin_fraction");
    // hooke: a fraction of the collision time t_c (default 1/50), never of the Rayleigh time.
    f.opt("dt_fraction", hooke ? s.dt_collision_fraction : s.dt_rayleigh_fraction,
          Number{kFraction});
    f.opt("gravity", s.gravity, Vec3{});
    f.opt("skin_fraction", s.skin_fraction, Number{kSkin});
    f.opt("max_overlap_fraction", s.max_overlap_fraction, Number{kFraction});
    // The watchdog's domain: both corners or neither (then it is automatic).
    const auto lo = f.maybe("domain_min"), hi = f.maybe("domain_max");
    if (lo && !hi)
      f.need("domain_max");
    if (hi && !lo)
      f.need("domain_min");
    if (lo && hi) {
      s.domain_min = Vec3{}(*lo);
      s.domain_max = Vec3{}(*hi);
      for (int k = 0; k < 3; ++k)
        if (!((*s.domain_max)[k] > (*s.domain_min)[k]))
          hi->fail("must be > simulation.domain_min in every component (component " +
                   std::to_string(k) + ": " + fmt((*s.domain_max)[k]) +
                   " <= " + fmt((*s.domain_min)[k]) + ")");
      where_.domain_max = where(hi->node);
    }
    if (auto v = f.maybe("periodic"))
      periodic(*v, lo.has_value() && hi.has_value());
  }

  // periodic = ["x", "z"]: distinct axis names; the domain box is what wraps, so it must be set.
  void periodic(const Val& v, bool has_domain) {
    Simulation& s = scene_.simulation;
    if (!v.node.is_array())
      v.fail("expected an array of axis names (\"x\", \"y\", \"z\"), got " + type_name(v.node));
    const toml::array& axes = *v.node.as_array();
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const Val a = v.at(k, axes[k]);
      const std::string name = Choice{{"x", "y", "z"}}(a);
      const int d = name[0] - 'x';
      if (s.periodic[d])
        a.fail("axis " + quote(name) + " is listed twice");
      s.periodic[d] = true;
    }
    where_.periodic = where(v.node);
    s.periodic_where = source_ + ":" + std::to_string(where_.periodic.line) + ":" +
                       std::to_string(where_.periodic.column) + ": simulation.periodic";
    if (s.any_periodic() && !has_domain)
      v.fail("a periodic axis needs simulation.domain_min and domain_max: the box that wraps");
  }

  // Without [output], every = duration / 1000, set once stages() has fixed the duration.
  void output(const Fields& top) {
    if (!top.has("output"))
      return;
    const Fields f(rep_, section(top, "output"), "output",
                   {"every", "checkpoint_every", "checkpoint_wall_seconds", "vtk_every"});
    scene_.output.every = f.req("every", Number{kPositive});
    f.opt("checkpoint_every", scene_.output.checkpoint_every, Number{kNonNegative});
    f.opt("checkpoint_wall_seconds", scene_.output.checkpoint_wall_seconds, Number{kNonNegative});
    f.opt("vtk_every", scene_.output.vtk_every, Number{kNonNegative});
  }

  void materials(const Fields& top) {
    const auto entries = table_array(top, "materials");
    if (entries.empty()) {
      if (auto v = top.maybe("materials"))
        v->fail("at least one [[materials]] entry is required");
      rep_.fail("materials", "at least one [[materials]] entry is required");
    }
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path,
                     {"name", "density", "youngs_modulus", "poisson_ratio", "restitution",
                      "friction_angle_deg", "rolling_angle_deg", "rolling_model",
                      "rolling_damping_ratio", "kn", "kt", "gamma_n", "gamma_t"});
      Material m;
      const Val name = f.need("name");
      m.name = kName(name);
      material_names_.add(name, m.name, scene_.materials.size(), path);
      m.density = f.req("density", Number{kPositive});
      if (scene_.simulation.contact_law == ContactLawKind::Hooke) {
        refuse_other_law(f, {"youngs_modulus", "poisson_ratio", "restitution"}, "hertz",
                         "kn, kt, gamma_n, gamma_t");
        m.kn = f.req("kn", Number{kPositive});
        m.kt = 2.0 / 7.0 * m.kn; // LAMMPS's kt = NULL
        f.opt("kt", m.kt, Number{kPositive});
        f.opt("gamma_n", m.gamma_n, Number{kNonNegative});
        m.gamma_t = 0.5 * m.gamma_n; // LAMMPS's gamma_t = NULL
        f.opt("gamma_t", m.gamma_t, Number{kNonNegative});
      } else {
        refuse_other_law(f, {"kn", "kt", "gamma_n", "gamma_t"}, "hooke",
                         "youngs_modulus, poisson_ratio, restitution");
        m.youngs_modulus = f.req("youngs_modulus", Number{kPositive});
        m.poisson_ratio = f.req("poisson_ratio", Number{kPoisson});
        m.restitution = f.req("restitution", Number{kFraction});
      }
      m.friction_angle_deg = f.req("friction_angle_deg", Number{kAngle});
      f.opt("rolling_angle_deg", m.rolling_angle_deg, Number{kAngle});
      f.opt("rolling_model", m.rolling_model, RollingModelReader{});
      f.opt("rolling_damping_ratio", m.rolling_damping_ratio, Number{kNonNegative});
      scene_.materials.push_back(std::move(m));
    }
  }

  void interactions(const Fields& top) {
    std::map<std::pair<std::size_t, std::size_t>, std::string> seen; // pair -> first entry's path
    for (const auto& [table, path] : table_array(top, "interactions")) {
      const Fields f(rep_, *table, path,
                     {"materials", "friction_angle_deg", "rolling_angle_deg", "restitution",
                      "rolling_model", "kn", "kt", "gamma_n", "gamma_t"});
      Interaction in;
      const Val mats = f.need("materials");
      const toml::array& a = array_of(mats, 2, "material names");
      std::size_t idx[2];
      for (std::size_t k = 0; k < 2; ++k) {
        const Val e = mats.at(k, *a.get(k));
        in.materials[k] = kName(e);
        idx[k] = material_names_.resolve(e, in.materials[k]);
      }
      const auto key = std::minmax(idx[0], idx[1]);
      const auto [it, inserted] = seen.emplace(key, path);
      if (!inserted)
        mats.fail("pair (" + quote(in.materials[0]) + ", " + quote(in.materials[1]) +
                  ") is already given in " + it->second);
      f.opt("friction_angle_deg", in.friction_angle_deg, Number{kAngle});
      f.opt("rolling_angle_deg", in.rolling_angle_deg, Number{kAngle});
      if (scene_.simulation.contact_law == ContactLawKind::Hooke) {
        refuse_other_law(f, {"restitution"}, "hertz", "kn, kt, gamma_n, gamma_t");
        f.opt("kn", in.kn, Number{kPositive});
        f.opt("kt", in.kt, Number{kPositive});
        f.opt("gamma_n", in.gamma_n, Number{kNonNegative});
        f.opt("gamma_t", in.gamma_t, Number{kNonNegative});
      } else {
        refuse_other_law(f, {"kn", "kt", "gamma_n", "gamma_t"}, "hooke", "restitution");
        f.opt("restitution", in.restitution, Number{kFraction});
      }
      f.opt("rolling_model", in.rolling_model, RollingModelReader{});
      scene_.interactions.push_back(std::move(in));
    }
  }

  // A key of the other contact law, at its line: which law it belongs to and what this one takes.
  void refuse_other_law(const Fields& f, std::initializer_list<std::string_view> keys,
                        const char* law, const char* instead) const {
    const bool hooke = scene_.simulation.contact_law == ContactLawKind::Hooke;
    for (auto key : keys)
      if (auto v = f.maybe(key))
        v->fail(std::string(key) + " is a key of contact_law = \"" + law +
                "\"; this scene's law is \"" + (hooke ? "hooke" : "hertz") +
                "\" ([simulation] contact_law), which takes " + instead);
  }

  void walls(const Fields& top) {
    NameIndex& names = wall_names_;
    for (const auto& [table, path] : table_array(top, "walls")) {
      const Fields f(rep_, *table, path,
                     {"name", "type", "point", "normal", "material", "velocity"});
      Wall w;
      const Val name = f.need("name");
      w.name = kName(name);
      check_column_prefix(name, w.name);
      names.add(name, w.name, scene_.walls.size(), path);
      w.type = f.req("type", Choice{{"plane"}});
      w.point = f.req("point", Vec3{});
      w.normal = normalized(f.req("normal", Vec3{kAny, true}));
      for (int d = 0; d < 3; ++d)
        if (scene_.simulation.periodic[d] && w.normal[d] != 0)
          f.need("normal").fail(
              std::string("a plane wall crosses the periodic axis ") + "xyz"[d] +
              " (its normal has a component along " + "xyz"[d] +
              "): along a periodic axis only walls parallel to it, with a normal orthogonal to "
              "it, are allowed");
      const Val mat = f.need("material");
      w.material = kName(mat);
      material_names_.resolve(mat, w.material);
      f.opt("velocity", w.velocity, Vec3{});
      scene_.walls.push_back(std::move(w));
    }
  }

  void particles(const Fields& top) {
    const auto entries = table_array(top, "particles");
    scene_.particles.reserve(entries.size());
    where_.particle_positions.reserve(entries.size());
    if (auto v = top.maybe("particles"))
      where_.particles = where(v->node);
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path,
                     {"name", "radius", "position", "velocity", "angular_velocity", "material"});
      Particle p;
      if (auto name = f.maybe("name")) {
        p.name = kName(*name);
        particle_names_.add(*name, p.name, scene_.particles.size(), path);
      }
      p.radius = f.req("radius", Number{kPositive});
      const Val pos = f.need("position");
      p.position = Vec3{}(pos);
      where_.particle_positions.push_back(where(pos.node));
      f.opt("velocity", p.velocity, Vec3{});
      f.opt("angular_velocity", p.angular_velocity, Vec3{});
      const Val mat = f.need("material");
      p.material = kName(mat);
      material_names_.resolve(mat, p.material);
      scene_.particles.push_back(std::move(p));
    }
  }

  // A component's size keys (material, distribution, basis, diameter, mean, sd, table), from a
  // [[generate.components]] entry or from [generate] itself (the form without components).
  SizeComponent size_component(const Fields& f, Location& size_at, std::string& size_path) {
    SizeComponent c;
    const Val mat = f.need("material");
    c.material = kName(mat);
    c.density = scene_.materials[material_names_.resolve(mat, c.material)].density;
    const auto dist = f.maybe("distribution");
    if (dist) {
      const std::string name = Choice{{"uniform", "normal", "lognormal", "table"}}(*dist);
      c.distribution = name == "normal"      ? SizeDistribution::Normal
                       : name == "lognormal" ? SizeDistribution::Lognormal
                       : name == "table"     ? SizeDistribution::Table
                                             : SizeDistribution::Uniform;
    }
    if (auto v = f.maybe("basis"))
      c.basis = Choice{{"number", "mass"}}(*v) == "mass" ? SizeBasis::Mass : SizeBasis::Number;
    const std::string kind = "distribution = " + quote(distribution_name(c.distribution)) +
                             (dist ? "" : " (the default)");
    const bool continuous =
        c.distribution == SizeDistribution::Normal || c.distribution == SizeDistribution::Lognormal;
    for (const char* key : {"mean", "sd"})
      if (auto v = f.maybe(key); v && !continuous)
        v->fail(std::string("only for distribution = \"normal\" or \"lognormal\", not ") + kind);
    if (c.distribution == SizeDistribution::Table) {
      if (auto v = f.maybe("diameter"))
        v->fail("not used by distribution = \"table\": its diameters are the table's");
      const Val t = f.need("table");
      size_at = where(t.node);
      size_path = t.path;
      c.table = size_table(t);
      c.diameter_min = c.table.front()[0];
      c.diameter_max = c.table.back()[0];
      return c;
    }
    if (auto v = f.maybe("table"))
      v->fail("only for distribution = \"table\", not " + kind);
    const Val d = f.need("diameter");
    size_at = where(d.node);
    size_path = d.path;
    const toml::array& a = array_of(d, 2, "numbers");
    c.diameter_min = Number{kPositive}(d.at(0, *a.get(0)));
    c.diameter_max = Number{kPositive}(d.at(1, *a.get(1)));
    if (!(c.diameter_min <= c.diameter_max))
      d.fail("min must be <= max (got [" + fmt(c.diameter_min) + ", " + fmt(c.diameter_max) + "])");
    if (!continuous)
      return c;
    if (!(c.diameter_min < c.diameter_max))
      d.fail("the cut-offs of distribution = " + quote(distribution_name(c.distribution)) +
             " must have min < max (got [" + fmt(c.diameter_min) + ", " + fmt(c.diameter_max) +
             "])");
    const Val mean = f.need("mean");
    c.mean = Number{kPositive}(mean);
    c.sd = f.req("sd", Number{kPositive});
    if (!(c.mean >= c.diameter_min && c.mean <= c.diameter_max))
      mean.fail("must lie within the cut-offs " + d.path + " = [" + fmt(c.diameter_min) + ", " +
                fmt(c.diameter_max) + "] (got " + fmt(c.mean) + ")");
    const ComponentMoments m = component_moments(c);
    if (!(m.acceptance >= kMinAcceptance)) {
      std::string what =
          "the cut-offs keep only " + fmt_short(100 * m.kept) + "% of the distribution";
      if (c.basis == SizeBasis::Mass)
        what += ", and by mass " + fmt_short(100 * m.acceptance) +
                "% of the draws (each kept with probability (d_min/d)^3)";
      d.fail(what + ", less than " + fmt_short(100 * kMinAcceptance) +
             "%: widen them around mean, or check mean and sd (m)");
    }
    return c;
  }

  // table = [[d, fraction], ...]: diameters > 0 and distinct, fractions > 0 summing to 1;
  // returned sorted by diameter.
  std::vector<std::array<double, 2>> size_table(const Val& t) {
    const auto* a = t.node.as_array();
    if (!a)
      t.fail("expected an array of [diameter, fraction] pairs, got " + type_name(t.node));
    if (a->empty())
      t.fail("must list at least one [diameter, fraction] pair");
    std::vector<std::array<double, 2>> out;
    std::map<double, std::size_t> seen; // diameter -> entry
    double sum = 0;
    for (std::size_t k = 0; k < a->size(); ++k) {
      const Val e = t.at(k, *a->get(k));
      const toml::array& pair = array_of(e, 2, "numbers ([diameter, fraction])");
      const Val dv = e.at(0, *pair.get(0)), fv = e.at(1, *pair.get(1));
      const double d = Number{kPositive}(dv), frac = Number{kPositive}(fv);
      const auto [it, inserted] = seen.emplace(d, k);
      if (!inserted)
        dv.fail("diameter " + fmt(d) + " is already given in " + t.path + "[" +
                std::to_string(it->second) + "]");
      out.push_back({d, frac});
      sum += frac;
    }
    if (!(std::abs(sum - 1) <= kFractionSumTolerance))
      t.fail("the fractions sum to " + fmt_sum(sum) + ", not 1");
    for (auto& e : out)
      e[1] /= sum;
    std::sort(out.begin(), out.end());
    return out;
  }

  void generate(const Fields& top) {
    if (!top.has("generate"))
      return;
    const toml::table& table = section(top, "generate");
    const Fields f(rep_, table, "generate",
                   {"material", "count", "seed", "diameter", "region_min", "region_max",
                    "distribution", "basis", "mean", "sd", "table", "fractions", "components"});
    Generate& g = scene_.generate;
    g.enabled = true;
    g.first_particle = scene_.particles.size(); // [[particles]] are read first
    // The size keys: of the one component, or of each [[generate.components]] entry.
    const auto components = f.maybe("components");
    std::vector<Location> size_at;
    std::vector<std::string> size_path;
    if (!components) {
      if (auto v = f.maybe("fractions"))
        v->fail("only with [[generate.components]] (how their fractions count)");
      size_at.emplace_back();
      size_path.emplace_back();
      g.components.push_back(size_component(f, size_at.back(), size_path.back()));
      g.components.front().name = g.material = g.components.front().material;
    } else {
      for (const char* key :
           {"material", "distribution", "basis", "diameter", "mean", "sd", "table"})
        if (auto v = f.maybe(key))
          v->fail("with [[generate.components]], each component gives its own " + std::string(key));
      if (auto v = f.maybe("fractions"))
        g.fractions =
            Choice{{"number", "mass"}}(*v) == "mass" ? SizeBasis::Mass : SizeBasis::Number;
      const auto entries = table_array(f, "components");
      if (entries.empty())
        components->fail("must list at least one component");
      std::map<std::string, std::string> names; // name -> the entry's path
      double sum = 0;
      for (const auto& [entry, path] : entries) {
        const Fields cf(rep_, *entry, path,
                        {"name", "material", "fraction", "distribution", "basis", "diameter",
                         "mean", "sd", "table"});
        size_at.emplace_back();
        size_path.emplace_back();
        SizeComponent c = size_component(cf, size_at.back(), size_path.back());
        const auto name = cf.maybe("name");
        c.name = name ? kName(*name) : c.material;
        if (const auto [it, inserted] = names.emplace(c.name, path); !inserted) {
          const Val at = name ? *name : cf.need("material");
          at.fail("component name " + quote(c.name) + " is already used by " + it->second +
                  (name ? "" : " (a component is named after its material unless it has a name)"));
        }
        if (entries.size() > 1)
          c.fraction = cf.req("fraction", Number{kFraction});
        else
          cf.opt("fraction", c.fraction, Number{kFraction});
        sum += c.fraction;
        g.components.push_back(std::move(c));
      }
      if (!(std::abs(sum - 1) <= kFractionSumTolerance))
        components->fail("the components' fractions (by " + std::string(basis_name(g.fractions)) +
                         ") sum to " + fmt_sum(sum) + ", not 1");
      for (SizeComponent& c : g.components)
        c.fraction /= sum;
    }
    // The deposit's extreme diameters: the cells' edge, and the width the neighbour list takes.
    std::size_t smallest = 0, largest = 0;
    for (std::size_t k = 0; k < g.components.size(); ++k) {
      if (g.components[k].diameter_min < g.components[smallest].diameter_min)
        smallest = k;
      if (g.components[k].diameter_max > g.components[largest].diameter_max)
        largest = k;
    }
    g.diameter_min = g.components[smallest].diameter_min;
    g.diameter_max = g.components[largest].diameter_max;
    if (g.diameter_max > kMaxDiameterRatio * g.diameter_min) {
      std::string span = fmt_short(g.diameter_min) + " m";
      if (g.components.size() > 1)
        span += " (" + size_path[smallest] + ") to " + fmt_short(g.diameter_max) + " m (" +
                size_path[largest] + ")";
      else
        span += " to " + fmt_short(g.diameter_max) + " m";
      rep_.fail(size_at[smallest], size_path[smallest],
                "the deposit's diameters span " + span +
                    ", d_max/d_min = " + fmt_short(g.diameter_max / g.diameter_min) +
                    ", more than " + fmt_short(kMaxDiameterRatio) +
                    ": the neighbour list's cells are 2 r_max + skin wide for every sphere, so "
                    "each would hold about (d_max/d_min)^3 of the smallest spheres and every "
                    "list build would test as many pairs per sphere (docs/scene-file.md, "
                    "[generate])");
    }
    const Val count = f.need("count");
    g.count = Integer{1, std::numeric_limits<int>::max()}(count);
    if (const std::string why = memory_shortfall(g.count); !why.empty())
      count.fail(why);
    if (auto v = f.maybe("seed"))
      g.seed = static_cast<unsigned long long>(Integer64{0}(*v));
    g.region_min = f.req("region_min", Vec3{});
    const Val rmax = f.need("region_max");
    g.region_max = Vec3{}(rmax);
    for (int k = 0; k < 3; ++k)
      if (!(g.region_max[k] > g.region_min[k]))
        rmax.fail("must be > region_min in every component (component " + std::to_string(k) + ": " +
                  fmt(g.region_max[k]) + " <= " + fmt(g.region_min[k]) + ")");
    // generate_particles counts the cells in integers: keep that count representable.
    double cells = 1;
    for (int k = 0; k < 3; ++k)
      cells *= std::floor((g.region_max[k] - g.region_min[k]) / (1.02 * g.diameter_max));
    if (!(cells <= 0x1p62))
      rep_.fail(&table.source(), "generate",
                "the region holds more than 2^62 cells of edge 1.02 * diameter_max; make it "
                "smaller (it is filled from region_min, x fastest, then y, then z)");
    where_.generate = where(table.source());
  }

  void pack(const Fields& top) {
    if (!top.has("pack"))
      return;
    const Fields f(rep_, section(top, "pack"), "pack", {"file"});
    const Val file = f.need("file");
    const std::string given = kName(file);
    scene_.pack_file = (std::filesystem::path(source_).parent_path() / given).string();
    where_.pack_file = where(file.node);
  }

  // [[stages.materials]] / [[variants.materials]]: partial material settings.
  std::vector<MaterialOverride> overrides(const Fields& parent) {
    std::vector<MaterialOverride> out;
    NameIndex seen("material");
    for (const auto& [table, path] : table_array(parent, "materials")) {
      const Fields f(
          rep_, *table, path,
          {"name", "friction_angle_deg", "rolling_angle_deg", "restitution", "rolling_model"});
      MaterialOverride o;
      const Val name = f.need("name");
      o.name = kName(name);
      material_names_.resolve(name, o.name);
      seen.add(name, o.name, out.size(), path);
      f.opt("friction_angle_deg", o.friction_angle_deg, Number{kAngle});
      f.opt("rolling_angle_deg", o.rolling_angle_deg, Number{kAngle});
      if (scene_.simulation.contact_law == ContactLawKind::Hooke)
        refuse_other_law(f, {"restitution"}, "hertz",
                         "friction_angle_deg, rolling_angle_deg, "
                         "rolling_model here");
      f.opt("restitution", o.restitution, Number{kFraction});
      f.opt("rolling_model", o.rolling_model, RollingModelReader{});
      if (!o.friction_angle_deg && !o.rolling_angle_deg && !o.restitution && !o.rolling_model)
        rep_.fail(&table->source(), path,
                  "changes nothing: give at least one of friction_angle_deg, rolling_angle_deg, "
                  "restitution, rolling_model");
      out.push_back(std::move(o));
    }
    return out;
  }

  void stages(const Fields& top) {
    NameIndex names("stage");
    std::map<std::string, std::string> packs; // save_pack -> the stage's path
    for (const auto& [table, path] : table_array(top, "stages")) {
      const Fields f(rep_, *table, path,
                     {"name", "until", "duration", "settle_ratio", "frictionless", "modulus_scale",
                      "damping_rate", "skin_fraction", "remove_above", "save_pack",
                      "reset_reference", "move_wall", "wall_velocity", "ramp_time", "distance",
                      "materials"});
      Stage st;
      const Val name = f.need("name");
      st.name = kName(name);
      check_path_safe(name, st.name, "folder");
      names.add(name, st.name, scene_.stages.size(), path);
      const auto until = f.maybe("until");
      if (until) {
        const std::string u = Choice{{"time", "settled", "wall_displacement"}}(*until);
        st.until = u == "settled"             ? Stage::Until::Settled
                   : u == "wall_displacement" ? Stage::Until::WallDisplacement
                                              : Stage::Until::Time;
      }
      st.duration = f.req("duration", Number{kPositive});
      if (auto v = f.maybe("settle_ratio")) {
        if (st.until != Stage::Until::Settled)
          v->fail("only allowed with until = \"settled\"");
        st.settle_ratio = Number{kPositive}(*v);
      }
      f.opt("frictionless", st.frictionless, Bool{});
      f.opt("modulus_scale", st.modulus_scale, Number{kFraction});
      f.opt("damping_rate", st.damping_rate, Number{kNonNegative});
      if (auto v = f.maybe("skin_fraction"))
        st.skin_fraction = Number{kSkin}(*v);
      f.opt("remove_above", st.remove_above, Number{});
      if (auto v = f.maybe("save_pack")) {
        st.save_pack = kName(*v);
        check_path_safe(*v, st.save_pack, "file");
        const auto [it, inserted] = packs.emplace(st.save_pack, path);
        if (!inserted)
          v->fail("file " + quote(st.save_pack) + " is already saved by " + it->second);
      }
      f.opt("reset_reference", st.reset_reference, Bool{});
      if (auto v = f.maybe("move_wall")) {
        st.move_wall = kName(*v);
        wall_names_.resolve(*v, st.move_wall);
        st.wall_velocity = f.req("wall_velocity", Vec3{kAny, true});
        f.opt("ramp_time", st.ramp_time, Number{kNonNegative});
      } else {
        for (const char* key : {"wall_velocity", "ramp_time"})
          if (auto w = f.maybe(key))
            w->fail("only allowed with move_wall");
      }
      if (st.until == Stage::Until::WallDisplacement) {
        if (st.move_wall.empty())
          until->fail("until = \"wall_displacement\" needs move_wall (the wall whose travel ends "
                      "the stage)");
        st.distance = f.req("distance", Number{kPositive});
      } else if (auto v = f.maybe("distance")) {
        v->fail("only allowed with until = \"wall_displacement\"");
      }
      st.materials = overrides(f);
      scene_.stages.push_back(std::move(st));
    }
    if (!duration_given_ && !scene_.stages.empty()) {
      double total = 0;
      for (const Stage& st : scene_.stages)
        total += st.duration;
      scene_.simulation.duration = total;
    }
  }

  void variants(const Fields& top) {
    const auto entries = table_array(top, "variants");
    if (entries.empty())
      return;
    const toml::source_region* first = &entries.front().first->source();
    int last = -1; // the last stage that saves a pack: variants branch after it
    for (std::size_t i = 0; i < scene_.stages.size(); ++i)
      if (!scene_.stages[i].save_pack.empty())
        last = static_cast<int>(i);
    if (last < 0)
      rep_.fail(first, "variants",
                "variants start from a pack saved by a stage, but no [[stages]] entry has "
                "save_pack");
    if (static_cast<std::size_t>(last) + 1 == scene_.stages.size())
      rep_.fail(first, "variants",
                "each variant runs the stages after " +
                    label("stages", static_cast<std::size_t>(last), scene_.stages[last].name) +
                    " (the last with save_pack), but there are none");
    NameIndex names("variant");
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path, {"name", "materials"});
      Variant v;
      const Val name = f.need("name");
      v.name = kName(name);
      check_path_safe(name, v.name, "folder"); // results go to <out>/<variant name>/
      names.add(name, v.name, scene_.variants.size(), path);
      for (std::size_t i = 0; i < scene_.stages.size(); ++i)
        if (scene_.stages[i].save_pack == v.name)
          name.fail("name " + quote(v.name) + " is also the save_pack file of " +
                    label("stages", i, scene_.stages[i].name) +
                    " (both live in the output folder)");
      v.materials = overrides(f);
      scene_.variants.push_back(std::move(v));
    }
  }

  void probes(const Fields& top) {
    const Choice field_name{{"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"}};
    NameIndex names("probe");
    for (const auto& [table, path] : table_array(top, "probes")) {
      const Fields f(rep_, *table, path, {"name", "particle", "fields"});
      Probe pr;
      const Val name = f.need("name");
      pr.name = kName(name);
      check_column_prefix(name, pr.name);
      names.add(name, pr.name, scene_.probes.size(), path);
      // Wall loads are written as "<wall>.fx" etc., so a probe of the same name could clash.
      for (const Wall& w : scene_.walls)
        if (w.name == pr.name)
          name.fail("name " + quote(pr.name) + " is also a wall's; series.csv columns would clash");
      const Val particle = f.need("particle");
      pr.particle = kName(particle);
      // Pack particles can be probed too: their names are known once the pack is loaded.
      if (scene_.pack_file.empty() || particle_names_.owner(pr.particle))
        particle_names_.resolve(particle, pr.particle);
      else
        where_.probe_particles.push_back({scene_.probes.size(), where(particle.node)});
      const Val fields = f.need("fields");
      const auto* a = fields.node.as_array();
      if (!a)
        fields.fail("expected an array of field names, got " + type_name(fields.node));
      if (a->empty())
        fields.fail("must list at least one field");
      for (std::size_t k = 0; k < a->size(); ++k) {
        const Val e = fields.at(k, *a->get(k));
        std::string field = field_name(e);
        if (std::find(pr.fields.begin(), pr.fields.end(), field) != pr.fields.end())
          e.fail("duplicate field " + quote(field));
        pr.fields.push_back(std::move(field));
      }
      scene_.probes.push_back(std::move(pr));
    }
  }

  void render(const Fields& top) {
    if (!top.has("render"))
      return;
    const Fields f(rep_, section(top, "render"), "render",
                   {"every", "field", "colormap", "range", "width", "height", "layers",
                    "projection", "view_direction", "up", "target", "fov_deg", "margin",
                    "background", "draw_walls", "stills"});
    scene_.render.enabled = true;
    scene_.render.every = f.req("every", Number{kPositive});
    render::RenderSettings& r = scene_.render.settings;
    f.opt("field", r.field, NamedChoice<render::Field>{render::kFieldNames});
    f.opt("colormap", r.colormap, NamedChoice<render::Colormap>{render::kColormapNames});
    if (auto v = f.maybe("range")) {
      if (v->node.is_string()) {
        if (const std::string word = String{}(*v); word != "auto")
          v->fail("expected \"auto\" or [lo, hi] (got " + quote(word) + ")");
      } else {
        if (!v->node.is_array())
          v->fail("expected \"auto\" or [lo, hi], got " + type_name(v->node));
        const toml::array& a = array_of(*v, 2, "numbers");
        const std::array<double, 2> lh{Number{}(v->at(0, *a.get(0))),
                                       Number{}(v->at(1, *a.get(1)))};
        if (!(lh[0] < lh[1]))
          v->fail("lo must be < hi (got [" + fmt(lh[0]) + ", " + fmt(lh[1]) + "])");
        r.range = lh;
      }
    }
    f.opt("width", r.width, Integer{16, 8192});
    if (auto v = f.maybe("height")) {
      r.height = Integer{0, 8192}(*v);
      if (r.height != 0 && r.height < 16)
        v->fail("must be 0 (auto) or in 16..8192 (got " + std::to_string(r.height) + ")");
    }
    f.opt("layers", r.layers, Integer{1, std::numeric_limits<int>::max()});
    f.opt("projection", r.projection, NamedChoice<render::Projection>{render::kProjectionNames});
    f.opt("view_direction", r.view_direction, Vec3{kAny, true});
    f.opt("up", r.up, Vec3{kAny, true});
    if (parallel(r.view_direction, r.up)) {
      if (auto v = f.maybe("up"))
        v->fail("must not be parallel to render.view_direction");
      f.need("view_direction").fail("must not be parallel to render.up");
    }
    f.opt("target", r.target, Vec3{});
    f.opt("fov_deg", r.fov_deg, Number{kFov});
    f.opt("margin", r.margin, Number{kNonNegative});
    f.opt("background", r.background, Vec3{kUnit});
    f.opt("draw_walls", r.draw_walls, Bool{});
    stills(top, f);
  }

  // [[render.stills]], after the rest of [render] (the default colormap is its colormap).
  void stills(const Fields& top, const Fields& render_fields) {
    const auto variants = top.maybe("variants");
    const bool has_variants =
        variants && !(variants->node.is_array() && variants->node.as_array()->empty());
    std::map<std::string, std::string> files; // file -> the entry's path
    for (const auto& [table, path] : table_array(render_fields, "stills")) {
      const Fields f(rep_, *table, path, {"file", "field", "colormap"});
      Still st;
      const Val file = f.need("file");
      st.file = kName(file);
      check_path_safe(file, st.file, "file");
      const std::string_view suffix = ".png";
      if (st.file.size() <= suffix.size() ||
          st.file.compare(st.file.size() - suffix.size(), suffix.size(), suffix) != 0)
        file.fail("must be a PNG file name ending in \".png\" (got " + quote(st.file) + ")");
      std::string rest = st.file; // without the placeholders
      const std::string placeholder = "{variant}";
      for (std::size_t at; (at = rest.find(placeholder)) != std::string::npos;)
        rest.erase(at, placeholder.size());
      if (rest.find_first_of("{}") != std::string::npos)
        file.fail("the only placeholder is \"{variant}\" (got " + quote(st.file) + ")");
      const bool per_variant = rest.size() != st.file.size();
      if (has_variants && !per_variant)
        file.fail("must contain \"{variant}\": the still is written once per [[variants]] entry "
                  "(got " +
                  quote(st.file) + ")");
      if (!has_variants && per_variant)
        file.fail("\"{variant}\" needs [[variants]]; without them the still is written once, at "
                  "the end of the run");
      const auto [it, inserted] = files.emplace(st.file, path);
      if (!inserted)
        file.fail("file " + quote(st.file) + " is already written by " + it->second);
      st.field = f.req("field", NamedChoice<render::Field>{render::kFieldNames});
      st.colormap = scene_.render.settings.colormap;
      f.opt("colormap", st.colormap, NamedChoice<render::Colormap>{render::kColormapNames});
      scene_.render.stills.push_back(std::move(st));
    }
  }

  Reporter rep_;
  const toml::table& root_;
  std::string source_;
  Scene scene_;
  toml::table empty_;
  NameIndex material_names_{"material"};
  NameIndex particle_names_{"particle"};
  NameIndex wall_names_{"wall"};
  bool duration_given_ = false;
  SourceLocations where_;
};

} // namespace

SceneDescription read_sections(const toml::table& root, const std::string& source) {
  return SceneParser(root, source).parse();
}

} // namespace rolldem::scene
