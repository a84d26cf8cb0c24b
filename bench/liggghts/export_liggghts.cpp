// export_liggghts: writes a rolldem scene's push stage, started from a pack file, as LIGGGHTS 3.8
// input, so both codes run the same particles, materials, walls and dt (bench/compare_liggghts.sh).
//
//   export_liggghts SCENE PACK --variant psi30 --out DIR [--quick] [--jitter A --seed K] [--ramp]
//
// --quick applies the scene's [quick] overlay; --jitter/--seed move every centre as member K of
// `rolldem run --ensemble` does (scene/pack_jitter.hpp), so both codes push the same packs;
// --ramp follows the stage's velocity ramp (V (1 - cos(pi t / T)) / 2) instead of starting at V.
//
// DIR/pack.data   LIGGGHTS data file (atom_style granular): id type diameter density x y z,
//                 plus the pack's velocities and angular velocities
// DIR/setup.in    units, box, read_data, materials (fix property/global from the same contact
//                 table rolldem builds for the push), pair_style gran, gravity, walls
// DIR/<wall>.stl  the moving wall as a planar two-triangle mesh (LIGGGHTS moves meshes only);
//                 the fixed axis-aligned planes become primitive walls
// DIR/params.in   index variables the run template reads: dt, skin, wall velocity, wall x
//
// Material types are the scene's material indices + 1; a wall's material is its type.
#include "kernels/contact_table.hpp"
#include "kernels/time_step.hpp"
#include "scene/pack_io.hpp"
#include "scene/pack_jitter.hpp"
#include "scene/scene.hpp"
#include "setup/stage_physics.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

using rolldem::scene::Scene;
using rolldem::scene::Stage;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !(f << text) || !f.flush())
    throw std::runtime_error("cannot write " + path.string());
}

// The pair's coefficient of restitution by rolldem's mixing rule (kernels/contact_table.cpp:
// arithmetic mean, an [[interactions]] entry overrides); the contact table stores only the
// damping it implies.
double pair_restitution(const Scene& s, int a, int b) {
  double e = 0.5 * (s.materials[a].restitution + s.materials[b].restitution);
  for (const auto& ov : s.interactions) {
    const int ia = s.material_index(ov.materials[0]), ib = s.material_index(ov.materials[1]);
    if (((ia == a && ib == b) || (ia == b && ib == a)) && ov.restitution)
      e = *ov.restitution;
  }
  return e;
}

// Index (0, 1, 2) of the axis a unit normal lies along, or -1.
int axis_of(const rolldem::scene::Vec3d& n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(n[k]) - 1) < 1e-12 && std::abs(n[(k + 1) % 3]) < 1e-12 &&
        std::abs(n[(k + 2) % 3]) < 1e-12)
      return k;
  return -1;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"export a rolldem push stage and pack to LIGGGHTS input"};
  std::string scene_path, pack_path, variant = "psi30", out_dir;
  bool quick = false, ramp = false;
  double jitter = 0;
  unsigned seed = 0;
  app.add_option("scene", scene_path)->required()->check(CLI::ExistingFile);
  app.add_option("pack", pack_path)->required()->check(CLI::ExistingFile);
  app.add_option("--variant", variant);
  app.add_option("--out", out_dir)->required();
  app.add_flag("--quick", quick, "Apply the scene's [quick] overlay");
  app.add_option("--jitter", jitter, "Move every centre by a uniform amount in [-A, A] m")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "The jitter's seed (member K of rolldem run --ensemble)");
  app.add_flag("--ramp", ramp, "Follow the stage's velocity ramp (default: V from the start)");
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace rolldem;
    const Scene base = scene::parse_scene_file(scene_path, quick);
    const Stage* push = nullptr;
    for (const auto& st : base.stages)
      if (!st.move_wall.empty())
        push = &st;
    if (!push)
      throw std::runtime_error("the scene has no stage that moves a wall");
    std::vector<scene::MaterialOverride> overrides;
    bool found = false;
    for (const auto& v : base.variants)
      if (v.name == variant) {
        overrides = v.materials;
        found = true;
      }
    if (!found && !base.variants.empty())
      throw std::runtime_error("no variant " + variant);
    Scene sc = with_overrides(base, overrides);
    sc.particles = scene::read_pack(pack_path).particles;
    if (jitter > 0)
      sc.particles =
          scene::jittered(sc.particles, jitter, seed, sc.simulation.max_overlap_fraction);
    const ContactTable table = stage_contact_table(sc, *push);
    const Scene mat_scene = with_overrides(sc, push->materials); // restitution overrides too
    const int nm = table.n_materials;

    // LIGGGHTS has one rolling model per pair style: every pair with resistance must share it.
    bool rolling = false;
    RollingModel model = RollingModel::Cdt;
    for (const auto& p : table.pairs) {
      if (p.mu_r <= 0)
        continue;
      if (p.rolling != RollingModel::Cdt && p.rolling != RollingModel::Epsd)
        throw std::runtime_error("only CDT and EPSD rolling resistance have LIGGGHTS counterparts");
      if (rolling && p.rolling != model)
        throw std::runtime_error("pairs with different rolling models cannot be exported");
      model = p.rolling;
      rolling = true;
    }
    const char* rolling_name = model == RollingModel::Epsd ? "epsd" : "cdt";

    // Box: the pack's extent (spheres included) plus 3 r_max on each side and a quarter of
    // its height on top (boundary f: nothing may leave it during the push).
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, r_max = 0,
           r_min = 1e300;
    for (const auto& p : sc.particles) {
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p.position[d] - p.radius);
        hi[d] = std::max(hi[d], p.position[d] + p.radius);
      }
      r_max = std::max(r_max, p.radius);
      r_min = std::min(r_min, p.radius);
    }
    for (const auto& w : sc.walls)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], w.point[d]);
        hi[d] = std::max(hi[d], w.point[d]);
      }
    const double height = hi[2] - lo[2];
    for (int d = 0; d < 3; ++d) {
      lo[d] -= 3 * r_max;
      hi[d] += 3 * r_max;
    }
    hi[2] += 0.25 * height;

    std::filesystem::create_directories(out_dir);
    const std::filesystem::path dir(out_dir);

    // Data file.
    std::ostringstream data;
    data << "LIGGGHTS data file from " << pack_path << " (scene " << sc.name << ")\n\n"
         << sc.particles.size() << " atoms\n"
         << nm << " atom types\n\n"
         << num(lo[0]) << " " << num(hi[0]) << " xlo xhi\n"
         << num(lo[1]) << " " << num(hi[1]) << " ylo yhi\n"
         << num(lo[2]) << " " << num(hi[2]) << " zlo zhi\n\nAtoms\n\n";
    for (size_t i = 0; i < sc.particles.size(); ++i) {
      const auto& p = sc.particles[i];
      const int m = sc.material_index(p.material);
      data << i + 1 << " " << m + 1 << " " << num(2 * p.radius) << " "
           << num(sc.materials[m].density);
      for (double x : p.position)
        data << " " << num(x);
      data << "\n";
    }
    data << "\nVelocities\n\n";
    for (size_t i = 0; i < sc.particles.size(); ++i) {
      const auto& p = sc.particles[i];
      data << i + 1;
      for (double v : p.velocity)
        data << " " << num(v);
      for (double w : p.angular_velocity)
        data << " " << num(w);
      data << "\n";
    }
    write_file(dir / "pack.data", data.str());

    // Materials and pair style.
    // LIGGGHTS's cdt is a sign-function torque without rolldem's stick spring; its epsd is
    // rolldem's EPSD (k_r = 2.25 k_n mu_r^2 R*^2, dashpot eta_r 2 sqrt(I k_r)) except that it
    // drops the dashpot at full mobilisation where rolldem caps the total (docs/bench.md).
    const std::string models = std::string("model hertz tangential history") +
                               (rolling ? std::string(" rolling_friction ") + rolling_name : "");
    std::ostringstream in;
    in << "# Written by export_liggghts: scene " << scene_path << ", pack " << pack_path
       << ", variant " << variant << ", stage " << push->name << "\n"
       << "units si\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
       << "communicate single vel yes\nread_data ${dir}/pack.data\n\n";
    // LIGGGHTS refuses E > 1e9 Pa in SI units unless told the particles are meant to be hard.
    double e_max = 0;
    for (const auto& m : mat_scene.materials)
      e_max = std::max(e_max, m.youngs_modulus * push->modulus_scale);
    if (e_max > 1e9)
      in << "hard_particles yes\n";
    auto per_type = [&](const char* name, auto value) {
      in << "fix m_" << name << " all property/global " << name << " peratomtype";
      for (int a = 0; a < nm; ++a)
        in << " " << num(value(a));
      in << "\n";
    };
    auto per_pair = [&](const char* name, auto value) {
      in << "fix m_" << name << " all property/global " << name << " peratomtypepair " << nm;
      for (int a = 0; a < nm; ++a)
        for (int b = 0; b < nm; ++b)
          in << " " << num(value(a, b));
      in << "\n";
    };
    per_type("youngsModulus",
             [&](int a) { return mat_scene.materials[a].youngs_modulus * push->modulus_scale; });
    per_type("poissonsRatio", [&](int a) { return mat_scene.materials[a].poisson_ratio; });
    per_pair("coefficientRestitution",
             [&](int a, int b) { return pair_restitution(mat_scene, a, b); });
    per_pair("coefficientFriction", [&](int a, int b) { return table.at(a, b).mu; });
    if (rolling)
      per_pair("coefficientRollingFriction", [&](int a, int b) { return table.at(a, b).mu_r; });
    if (rolling && model == RollingModel::Epsd)
      per_pair("coefficientRollingViscousDamping",
               [&](int a, int b) { return table.at(a, b).rolling_damping; });
    // limitForce on: no attractive normal force from the dashpot, as in rolldem.
    in << "\npair_style gran " << models << " limitForce on\npair_coeff * *\n\n";
    const auto& g = sc.simulation.gravity;
    const double g_mag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (g_mag > 0)
      in << "fix gravity all gravity " << num(g_mag) << " vector " << num(g[0] / g_mag) << " "
         << num(g[1] / g_mag) << " " << num(g[2] / g_mag) << "\n";

    const double dt = stage_dt(sc, *push); // rolldem's step for this stage (params.in too)

    // Walls.
    const char* axis_name[3] = {"x", "y", "z"};
    std::string moving_name;
    double moving_x = 0;
    for (const auto& w : sc.walls) {
      if (w.type != "plane")
        throw std::runtime_error("wall " + w.name + ": only planes are exported");
      const int k = axis_of(w.normal);
      if (k < 0)
        throw std::runtime_error("wall " + w.name + ": only axis-aligned planes are exported");
      const int type = sc.material_index(w.material) + 1;
      if (w.name != push->move_wall) {
        in << "fix wall_" << w.name << " all wall/gran " << models << " primitive type " << type
           << " " << axis_name[k] << "plane " << num(w.point[k]) << " limitForce on\n";
        continue;
      }
      // The moving wall: a rectangle spanning the box in the two other axes (just inside it).
      const int u = (k + 1) % 3, v = (k + 2) % 3;
      const double eps = 1e-6;
      auto corner = [&](double a, double b) {
        double c[3];
        c[k] = w.point[k];
        c[u] = a;
        c[v] = b;
        return num(c[0]) + " " + num(c[1]) + " " + num(c[2]);
      };
      const double u0 = lo[u] + eps, u1 = hi[u] - eps, v0 = lo[v] + eps, v1 = hi[v] - eps;
      std::ostringstream stl;
      stl << "solid " << w.name << "\n";
      const std::string tris[2][3] = {{corner(u0, v0), corner(u1, v0), corner(u1, v1)},
                                      {corner(u0, v0), corner(u1, v1), corner(u0, v1)}};
      for (const auto& t : tris) {
        stl << "facet normal " << num(w.normal[0]) << " " << num(w.normal[1]) << " "
            << num(w.normal[2]) << "\nouter loop\n";
        for (const auto& c : t)
          stl << "vertex " << c << "\n";
        stl << "endloop\nendfacet\n";
      }
      stl << "endsolid " << w.name << "\n";
      write_file(dir / (w.name + ".stl"), stl.str());
      in << "fix mesh_" << w.name << " all mesh/surface/planar file ${dir}/" << w.name
         << ".stl type " << type << "\n";
      const auto& vel = push->wall_velocity;
      const double t_ramp = ramp ? push->ramp_time : 0;
      // LIGGGHTS 3.8's formulas have no binary min/max: min(t, T) written with comparisons.
      const std::string now = "(step*" + num(dt) + ")";
      const std::string t = "(" + now + "*(" + now + "<" + num(t_ramp) + ")+" + num(t_ramp) + "*(" +
                            now + ">=" + num(t_ramp) + "))";
      const std::string pi = num(3.14159265358979323846);
      if (t_ramp > 0) { // V (1 - cos(pi t / T)) / 2 up to T, then V; the position its integral
        const char* c[3] = {"x", "y", "z"};
        for (int d = 0; d < 3; ++d)
          in << "variable wall_v" << c[d] << "_now equal " << num(vel[d]) << "*0.5*(1-cos(" << pi
             << "*" << t << "/" << num(t_ramp) << "))\n";
        in << "fix move_" << w.name << " all move/mesh mesh mesh_" << w.name
           << " linear/variable v_wall_vx_now v_wall_vy_now v_wall_vz_now\n";
        in << "variable wall_x equal " << num(w.point[k]) << "+" << num(vel[k]) << "*(0.5*" << t
           << "-" << num(t_ramp / (2 * 3.14159265358979323846)) << "*sin(" << pi << "*" << t << "/"
           << num(t_ramp) << ")+(" << now << "-" << num(t_ramp) << ")*(" << now << ">"
           << num(t_ramp) << "))\n";
      } else {
        in << "fix move_" << w.name << " all move/mesh mesh mesh_" << w.name << " linear "
           << num(vel[0]) << " " << num(vel[1]) << " " << num(vel[2]) << "\n";
        in << "variable wall_x equal " << num(w.point[k]) << "+" << num(vel[k]) << "*step*"
           << num(dt) << "\n";
      }
      // store_force only where P(t) is recorded (a per-atom store costs a little every step).
      in << "fix wall_" << w.name << " all wall/gran " << models << " mesh n_meshes 1 meshes mesh_"
         << w.name << " store_force ${store_force} limitForce on\n";
      moving_name = w.name;
      moving_x = w.point[k];
    }
    if (moving_name.empty())
      throw std::runtime_error("moving wall " + push->move_wall + " not found");
    write_file(dir / "setup.in", in.str());

    // Run parameters: the same dt and skin rolldem uses for this stage (overridable with -var).
    const double skin = push->skin_fraction.value_or(sc.simulation.skin_fraction) * r_min;
    // Steps of the whole push (a wall_displacement stage): its distance at V, plus the half
    // ramp the cosine start loses.
    const auto& v = push->wall_velocity;
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const long push_steps =
        speed > 0 && push->distance > 0
            ? static_cast<long>(
                  std::ceil((push->distance / speed + (ramp ? 0.5 * push->ramp_time : 0)) / dt))
            : 0;
    std::ostringstream params;
    params << "# Written by export_liggghts\n"
           << "variable dt index " << num(dt) << "\n"
           << "variable skin index " << num(skin) << "\n"
           << "variable wall_x0 index " << num(moving_x) << "\n"
           << "variable wall_vx index " << num(push->wall_velocity[0]) << "\n"
           << "variable moving_wall index " << moving_name << "\n"
           << "variable push_steps index " << push_steps << "\n"
           << "variable store_force index no\n";
    write_file(dir / "params.in", params.str());
    std::printf("export_liggghts: %zu particles, %d materials, variant %s, rolling %s, dt %.4g s, "
                "skin %.4g m, moving wall %s, %ld push steps%s\n",
                sc.particles.size(), nm, variant.c_str(), rolling ? rolling_name : "off", dt, skin,
                moving_name.c_str(), push_steps, ramp ? " (velocity ramp)" : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_liggghts: %s\n", e.what());
    return 1;
  }
  return 0;
}
