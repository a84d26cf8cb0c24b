// A parsed and validated scene: plain host data, independent of Kokkos.
// The TOML format is documented in docs/scene-file.md (a public contract).
#pragma once
#include "kernels/contact_law_kind.hpp"
#include "kernels/precision.hpp"
#include "kernels/rolling_model.hpp"
#include "render/render_settings.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rolldem::scene {

using Vec3d = std::array<double, 3>;

using RollingModel = rolldem::RollingModel;     // one enum: kernels/rolling_model.hpp
using ContactLawKind = rolldem::ContactLawKind; // one enum: kernels/contact_law_kind.hpp

struct Material {
  std::string name;
  double density = 0;        // kg/m^3
  double youngs_modulus = 0; // Pa (hertz)
  double poisson_ratio = 0;  // - (hertz)
  double restitution = 1;    // (0, 1] (hertz)
  // contact_law = "hooke" (LAMMPS gran/hooke/history): springs [N/m] and dampings per unit
  // effective mass [1/s]; kt defaults to 2/7 kn, gamma_t to gamma_n / 2.
  double kn = 0, kt = 0, gamma_n = 0, gamma_t = 0;
  double friction_angle_deg = 0; // [0, 90)
  double rolling_angle_deg = 0;  // [0, 90)
  RollingModel rolling_model = RollingModel::None;
  double rolling_damping_ratio = 0.3; // EPSD only: eta_r, fraction of critical rolling damping
};

// Overrides the mixing rule for one unordered pair of materials.
struct Interaction {
  std::array<std::string, 2> materials;
  std::optional<double> friction_angle_deg;
  std::optional<double> rolling_angle_deg;
  std::optional<double> restitution;
  std::optional<RollingModel> rolling_model;
  // hooke: an omitted kt is 2/7 of a given kn, an omitted gamma_t half a given gamma_n.
  std::optional<double> kn, kt, gamma_n, gamma_t;
};

struct Wall {
  std::string name;
  std::string type = "plane";
  Vec3d point{0, 0, 0};
  Vec3d normal{0, 0, 1}; // unit, points into the material
  std::string material;
  Vec3d velocity{0, 0, 0};
};

struct Particle {
  std::string name; // optional; needed only to be named by a probe
  double radius = 0;
  Vec3d position{0, 0, 0};
  Vec3d velocity{0, 0, 0};
  Vec3d angular_velocity{0, 0, 0};
  std::string material;
  // Periodic image counters: the unwrapped centre is position + image * (domain_max - domain_min)
  // along each periodic axis (packs may carry them; 0 elsewhere).
  std::array<int, 3> image{0, 0, 0};
};

// [[groups]]: particles chosen by material and/or a box around their centres at the run's
// start; a fixed group is held in place (LAMMPS's fix freeze: a rough base made of spheres).
struct Group {
  std::string name;
  std::string material;                        // empty: any material
  std::optional<Vec3d> region_min, region_max; // both or neither
  bool fixed = false;
};

struct Probe {
  std::string name;
  std::string particle;            // name of a [[particles]] entry
  std::vector<std::string> fields; // x y z vx vy vz wx wy wz fx fy fz
};

struct Simulation {
  double duration = 0;               // s
  std::optional<double> dt;          // s; empty = "auto"
  double dt_rayleigh_fraction = 0.2; // dt = fraction * Rayleigh time of the smallest particle
  // The contact law (one per scene) and, for hooke, LAMMPS's limit_damping (F_n >= 0: the
  // default here, not LAMMPS's) and dt = "auto"'s fraction of the lightest pair's collision
  // time t_c = pi / sqrt(kn/m* - (gamma_n/2)^2) (the dt_fraction key in a hooke scene).
  ContactLawKind contact_law = ContactLawKind::Hertz;
  bool limit_damping = true;
  double dt_collision_fraction = 0.02;
  Vec3d gravity{0, 0, -9.81};
  double skin_fraction = 0.25; // Verlet skin as a fraction of the smallest radius
  // The accuracy preset (accuracy_presets.hpp) that set dt_fraction and skin_fraction, and
  // whether the file gave either key itself (which then overrides the preset's).
  std::string accuracy = "balanced";
  bool dt_fraction_given = false, skin_fraction_given = false;
  // Floating-point precision of the kernels (kernels/precision.hpp): the preset's, or the key's.
  Precision precision = Precision::Double;
  bool precision_given = false;
  // Run-time watchdog (kernels/watchdog_rules.hpp): deepest overlap allowed, as a fraction of the
  // smaller radius, and the domain box (empty = automatic).
  double max_overlap_fraction = 0.1;
  std::optional<Vec3d> domain_min, domain_max;
  // Periodic axes (`periodic = ["x", "y"]`): the domain box wraps along them (needs domain_min
  // and domain_max); periodic_where: "<source>:<line>:<col>: simulation.periodic" for messages.
  std::array<bool, 3> periodic{false, false, false};
  std::string periodic_where;
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
};

struct Output {
  double every = 0; // s between rows of series.csv
  // Checkpoints for --resume (0 = off): every this many s of simulated time, and every this
  // many s of wall-clock time; also on SIGINT/SIGTERM.
  double checkpoint_every = 0;
  double checkpoint_wall_seconds = 600;
  // VTK files for ParaView (app/vtk_output.hpp) every this many s of simulated time (0 = off).
  double vtk_every = 0;
};

// [[render.stills]]: one PNG of the final state, written at the end of each [[variants]] run
// (or of the run, without variants) into the output folder; the other settings are [render]'s.
struct Still {
  std::string file; // "fig3_layers_{variant}.png": "{variant}" becomes the variant's name
  render::Field field = render::Field::Uz;
  render::Colormap colormap = render::Colormap::Viridis; // default: [render]'s colormap
};

// [render]: PNG frames written during a run (see render/). Present = enabled. The field,
// colormap and projection names are checked by the parser and stored as render/ enums.
struct RenderSection {
  bool enabled = false;
  double every = 0;                // s of simulated time between frames
  render::RenderSettings settings; // what a frame shows and how (defaults as documented)
  std::vector<Still> stills;
};

// Partial material settings applied by a stage or a variant (unset = unchanged).
struct MaterialOverride {
  std::string name; // the material it changes
  std::optional<double> friction_angle_deg;
  std::optional<double> rolling_angle_deg;
  std::optional<double> restitution;
  std::optional<RollingModel> rolling_model;
};

// How a size distribution or a set of fractions counts: by number of spheres or by their mass.
enum class SizeBasis { Number, Mass };
enum class SizeDistribution { Uniform, Normal, Lognormal, Table };

// One component of a [generate] deposit (docs/scene-file.md, [generate]): a material and the
// distribution of its diameters. The form without [[generate.components]] is one uniform
// component by number with fraction 1.
struct SizeComponent {
  std::string name;     // [[generate.components]] name; default: the material's
  std::string material; // a material's name
  double density = 0;   // kg/m^3: the material's (set by the parser)
  double fraction = 1;  // share of the deposit, by [generate] fractions (number or mass)
  SizeDistribution distribution = SizeDistribution::Uniform;
  SizeBasis basis = SizeBasis::Number;       // what the distribution or table describes
  double diameter_min = 0, diameter_max = 0; // m: cut-offs (a table's smallest and largest)
  double mean = 0, sd = 0; // m: normal and lognormal, of the diameter (untruncated)
  std::vector<std::array<double, 2>> table; // (diameter m, fraction): sorted by diameter
};

// [generate]: a reproducible random cloud of non-overlapping spheres (appended to [[particles]]).
struct Generate {
  bool enabled = false;
  std::string material; // the form without components: its material (else empty)
  int count = 0;
  unsigned long long seed = 1;
  // m: the smallest and largest diameter any component can draw (the cells' edge is 1.02 max)
  double diameter_min = 0, diameter_max = 0;
  Vec3d region_min{0, 0, 0}, region_max{0, 0, 0}; // every sphere lies wholly inside this box
  SizeBasis fractions = SizeBasis::Number;        // how the components' fractions count
  std::vector<SizeComponent> components;          // empty: one uniform component (material)
  std::size_t first_particle = 0; // index of the cloud's first sphere in Scene::particles
};

// [[stages]]: run one after another; each may change the physics and ends on a condition.
struct Stage {
  enum class Until { Time, Settled, WallDisplacement };
  std::string name;
  Until until = Until::Time;
  double duration = 0;        // s: length (Time) or upper limit (Settled, WallDisplacement)
  double settle_ratio = 1e-6; // Settled: kinetic energy < ratio * sum_i m_i g d_i
  bool frictionless = false;  // friction and rolling off for every pair during the stage
  double modulus_scale = 1;   // Young's moduli x scale during the stage (packing speed-up)
  double damping_rate = 0;    // 1/s: background damping v, w *= exp(-rate dt) each step (packing)
  std::optional<double> skin_fraction; // Verlet skin for this stage (fast stages want a larger one)
  std::optional<double> remove_above;  // at the start: remove particles whose centre z > this
  std::string save_pack;        // at the end: write the state to this file in the output folder
  bool reset_reference = false; // at the start: displacement reference x_ref = x
  std::string move_wall;        // wall moved during the stage (empty = none)
  Vec3d wall_velocity{0, 0, 0}; // m/s, reached after ramp_time
  double ramp_time = 0;         // s: velocity ramps as V (1 - cos(pi t / ramp_time)) / 2
  double distance = 0;          // WallDisplacement: m travelled by move_wall
  std::vector<MaterialOverride> materials;
};

// [[variants]]: the stages after the last one with save_pack run once per variant, each from
// the saved pack, with these overrides; results go to <out>/<variant name>/.
struct Variant {
  std::string name;
  std::vector<MaterialOverride> materials;
};

// [parallel] (docs/mpi.md): how an MPI run divides the domain; a one-rank run ignores it.
struct ParallelSection {
  std::optional<std::array<int, 3>> ranks_grid; // [nx, ny, nz]; empty: chosen from the box
  // "<source>:<line>:<col>: parallel.ranks_grid", for the messages of the decomposition, which
  // checks the grid against the rank count and the interaction range when the run starts.
  std::string ranks_grid_where;
  // Rebalance at a list build when the most loaded rank owns more than 1 + this times the mean
  // (0 = never; parallel/decomposition.hpp, Decomposition::rebalanced).
  double rebalance_above = 0;
};

// [profiles] (docs/scene-file.md): binned averages along an axis written to profiles.csv at
// every series row (kernels/profiles.hpp). Absent: nothing is computed.
struct ProfilesSection {
  bool enabled = false;
  int axis = 2;             // 0, 1, 2: x, y, z
  int bins = 0;             // equal bins of [lo, hi]
  std::optional<double> lo; // m; default: simulation.domain_min, else the particles' extent
  std::optional<double> hi; // m; at the run's start (app/profiles_output.hpp)
  double cross_section = 0; // m^2: given, or the domain's extent across the axis
};

struct Scene {
  std::string name;   // from the file name (stem) unless [simulation].name is set
  std::string source; // file path, for messages
  Simulation simulation;
  Output output;
  std::vector<Material> materials;
  std::vector<Interaction> interactions;
  std::vector<Wall> walls;
  std::vector<Particle> particles;
  std::vector<Probe> probes;
  std::vector<Group> groups;
  RenderSection render;
  Generate generate;
  std::string pack_file; // [pack] file: initial particles from a saved pack (resolved path)
  std::vector<Stage> stages;
  std::vector<Variant> variants;
  ParallelSection parallel;
  ProfilesSection profiles;
  // Everything that decides the saved pack, as canonical TOML (packing_recipe.hpp): an earlier
  // run's pack is reused when this and the particles it starts from are the same.
  std::string packing_recipe;
  // Values that are valid but implausible (a unit slip?): "<source>:<line>:<col>: <key path>:
  // <why>; <hint>?" (plausibility.hpp). Not errors: `rolldem run` prints them and runs.
  std::vector<std::string> warnings;

  int material_index(const std::string& material_name) const; // -1 if absent
};

// Every problem in a scene file: message names the key path and, where known, line:column.
class SceneError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// quick = true applies the scene's [quick] overlay before validation (the app's --quick).
Scene parse_scene_file(const std::string& path, bool quick = false);
Scene parse_scene_string(const std::string& text, const std::string& source_name,
                         bool quick = false);

} // namespace rolldem::scene
