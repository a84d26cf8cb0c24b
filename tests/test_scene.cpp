// Scene-file parser and validator (host only): the good scene, defaults, the corpus of broken
// scenes under tests/scenes/bad/, the overlap grid against brute force, and a 20,000-particle file.
#include "scene/scene.hpp"
#include "scene/validate_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace rolldem::scene;

namespace {

const std::string kScenes = ROLLDEM_TEST_SCENES;

const char* kMinimal = R"(
[simulation]
duration = 2.0
[[materials]]
name = "glass"
density = 2500
youngs_modulus = 3e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30
[[particles]]
radius = 0.01
position = [0, 0, 0.01]
material = "glass"
)";

// The SceneError message for `text`, or "" if it parsed.
std::string error_of(const std::string& text, const std::string& source = "t.toml") {
  try {
    parse_scene_string(text, source);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

void expect_vec(const Vec3d& v, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(v[0], x);
  EXPECT_DOUBLE_EQ(v[1], y);
  EXPECT_DOUBLE_EQ(v[2], z);
}

} // namespace

TEST(SceneParse, GoodSceneHasExactlyTheWrittenValues) {
  const Scene s = parse_scene_file(kScenes + "/good.toml");
  EXPECT_EQ(s.name, "rolling_sphere");
  EXPECT_EQ(s.source, kScenes + "/good.toml");
  EXPECT_DOUBLE_EQ(s.simulation.duration, 1.5);
  ASSERT_TRUE(s.simulation.dt.has_value());
  EXPECT_DOUBLE_EQ(*s.simulation.dt, 2e-6);
  EXPECT_DOUBLE_EQ(s.simulation.dt_rayleigh_fraction, 0.1);
  expect_vec(s.simulation.gravity, 0, 0, -9.81);
  EXPECT_DOUBLE_EQ(s.simulation.skin_fraction, 0.5);
  EXPECT_DOUBLE_EQ(s.output.every, 0.001);

  ASSERT_EQ(s.materials.size(), 2u);
  const Material& glass = s.materials[0];
  EXPECT_EQ(glass.name, "glass");
  EXPECT_DOUBLE_EQ(glass.density, 2500);
  EXPECT_DOUBLE_EQ(glass.youngs_modulus, 3e9);
  EXPECT_DOUBLE_EQ(glass.poisson_ratio, 0.25);
  EXPECT_DOUBLE_EQ(glass.restitution, 0.75);
  EXPECT_DOUBLE_EQ(glass.friction_angle_deg, 30);
  EXPECT_DOUBLE_EQ(glass.rolling_angle_deg, 5);
  EXPECT_EQ(glass.rolling_model, RollingModel::Cdt);
  EXPECT_DOUBLE_EQ(glass.rolling_damping_ratio, 0.3); // default
  const Material& smooth = s.materials[1];
  EXPECT_EQ(smooth.name, "smooth");
  EXPECT_DOUBLE_EQ(smooth.density, 7800); // integer accepted for a float
  EXPECT_DOUBLE_EQ(smooth.youngs_modulus, 2e11);
  EXPECT_DOUBLE_EQ(smooth.poisson_ratio, 0.3);
  EXPECT_DOUBLE_EQ(smooth.restitution, 1);
  EXPECT_DOUBLE_EQ(smooth.friction_angle_deg, 0);
  EXPECT_DOUBLE_EQ(smooth.rolling_angle_deg, 0);
  EXPECT_EQ(smooth.rolling_model, RollingModel::Epsd);
  EXPECT_DOUBLE_EQ(smooth.rolling_damping_ratio, 0.5);
  EXPECT_EQ(s.material_index("glass"), 0);
  EXPECT_EQ(s.material_index("smooth"), 1);
  EXPECT_EQ(s.material_index("steel"), -1);

  ASSERT_EQ(s.walls.size(), 2u);
  EXPECT_EQ(s.walls[0].name, "floor");
  EXPECT_EQ(s.walls[0].type, "plane");
  expect_vec(s.walls[0].point, 0, 0, 0);
  expect_vec(s.walls[0].normal, 0, 0, 1); // written as [0, 0, 2]: stored normalised
  EXPECT_EQ(s.walls[0].material, "smooth");
  expect_vec(s.walls[0].velocity, 0.1, 0, 0);
  EXPECT_EQ(s.walls[1].name, "side");
  expect_vec(s.walls[1].point, -1, 0, 0);
  expect_vec(s.walls[1].normal, 1, 0, 0);
  EXPECT_EQ(s.walls[1].material, "glass");
  expect_vec(s.walls[1].velocity, 0, 0, 0);

  ASSERT_EQ(s.interactions.size(), 2u);
  const Interaction& gs = s.interactions[0];
  EXPECT_EQ(gs.materials[0], "glass");
  EXPECT_EQ(gs.materials[1], "smooth");
  EXPECT_EQ(gs.friction_angle_deg, 0.0);
  EXPECT_EQ(gs.rolling_angle_deg, 1.5);
  EXPECT_EQ(gs.restitution, 0.9);
  EXPECT_EQ(gs.rolling_model, RollingModel::None);
  const Interaction& gg = s.interactions[1];
  EXPECT_EQ(gg.materials[0], "glass");
  EXPECT_EQ(gg.materials[1], "glass");
  EXPECT_EQ(gg.restitution, 0.5);
  EXPECT_FALSE(gg.friction_angle_deg.has_value());
  EXPECT_FALSE(gg.rolling_angle_deg.has_value());
  EXPECT_FALSE(gg.rolling_model.has_value());

  ASSERT_EQ(s.particles.size(), 2u);
  const Particle& ball = s.particles[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_DOUBLE_EQ(ball.radius, 0.01);
  expect_vec(ball.position, 0, 0.005, 0.01);
  expect_vec(ball.velocity, 1, 0, 0);
  expect_vec(ball.angular_velocity, 0, -100, 0);
  EXPECT_EQ(ball.material, "glass");
  const Particle& big = s.particles[1];
  EXPECT_EQ(big.name, "");
  EXPECT_DOUBLE_EQ(big.radius, 0.02);
  expect_vec(big.position, 0.5, 0.005, 0.0199); // 0.5% into the floor: within the 1% limit
  expect_vec(big.velocity, 0, 0, 0);
  expect_vec(big.angular_velocity, 0, 0, 0);
  EXPECT_EQ(big.material, "smooth");

  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_EQ(s.probes[0].name, "ball");
  EXPECT_EQ(s.probes[0].particle, "ball");
  EXPECT_EQ(s.probes[0].fields, (std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz", "wx",
                                                          "wy", "wz", "fx", "fy", "fz"}));

  const RenderSection& r = s.render;
  EXPECT_TRUE(r.enabled);
  EXPECT_DOUBLE_EQ(r.every, 0.01);
  EXPECT_EQ(r.field, "layers");
  EXPECT_EQ(r.colormap, "gray");
  ASSERT_TRUE(r.range.has_value());
  EXPECT_DOUBLE_EQ((*r.range)[0], -1);
  EXPECT_DOUBLE_EQ((*r.range)[1], 2.5);
  EXPECT_EQ(r.width, 800);
  EXPECT_EQ(r.height, 600);
  EXPECT_EQ(r.layers, 4);
  EXPECT_EQ(r.projection, "perspective");
  expect_vec(r.view_direction, 0, 1, 0);
  expect_vec(r.up, 0, 0, 1);
  ASSERT_TRUE(r.target.has_value());
  expect_vec(*r.target, 0.1, 0.005, 0.05);
  EXPECT_DOUBLE_EQ(r.fov_deg, 45);
  EXPECT_DOUBLE_EQ(r.margin, 0.1);
  expect_vec(r.background, 0, 0.5, 1);
  EXPECT_FALSE(r.draw_walls);
}

TEST(SceneParse, DefaultsAreApplied) {
  const Scene s = parse_scene_string(kMinimal, "some/dir/minimal.toml");
  EXPECT_EQ(s.name, "minimal"); // file stem
  EXPECT_EQ(s.source, "some/dir/minimal.toml");
  EXPECT_FALSE(s.simulation.dt.has_value()); // "auto"
  EXPECT_DOUBLE_EQ(s.simulation.dt_rayleigh_fraction, 0.2);
  expect_vec(s.simulation.gravity, 0, 0, -9.81);
  EXPECT_DOUBLE_EQ(s.simulation.skin_fraction, 0.25);
  EXPECT_DOUBLE_EQ(s.output.every, 2.0 / 1000); // duration / 1000 without [output]
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(s.materials[0].rolling_angle_deg, 0);
  EXPECT_EQ(s.materials[0].rolling_model, RollingModel::None);
  EXPECT_DOUBLE_EQ(s.materials[0].rolling_damping_ratio, 0.3);
  EXPECT_TRUE(s.walls.empty());
  EXPECT_TRUE(s.interactions.empty());
  EXPECT_TRUE(s.probes.empty());
  ASSERT_EQ(s.particles.size(), 1u);
  EXPECT_EQ(s.particles[0].name, "");
  expect_vec(s.particles[0].velocity, 0, 0, 0);
  expect_vec(s.particles[0].angular_velocity, 0, 0, 0);
  EXPECT_FALSE(s.render.enabled);

  // [render] with only its required key: everything else as documented.
  const Scene r = parse_scene_string(std::string(kMinimal) + "[render]\nevery = 0.5\n", "r.toml");
  const RenderSection def;
  EXPECT_TRUE(r.render.enabled);
  EXPECT_DOUBLE_EQ(r.render.every, 0.5);
  EXPECT_EQ(r.render.field, def.field);
  EXPECT_EQ(r.render.colormap, def.colormap);
  EXPECT_FALSE(r.render.range.has_value());
  EXPECT_EQ(r.render.width, def.width);
  EXPECT_EQ(r.render.height, def.height);
  EXPECT_EQ(r.render.layers, def.layers);
  EXPECT_EQ(r.render.projection, def.projection);
  EXPECT_EQ(r.render.view_direction, def.view_direction);
  EXPECT_EQ(r.render.up, def.up);
  EXPECT_FALSE(r.render.target.has_value());
  EXPECT_DOUBLE_EQ(r.render.fov_deg, def.fov_deg);
  EXPECT_DOUBLE_EQ(r.render.margin, def.margin);
  EXPECT_EQ(r.render.background, def.background);
  EXPECT_TRUE(r.render.draw_walls);
}

TEST(SceneParse, ExplicitAutoValues) {
  const std::string text =
      std::string(kMinimal) + "[render]\nevery = 0.5\nrange = \"auto\"\nheight = 0\n";
  std::string with_dt = text;
  with_dt.replace(with_dt.find("duration = 2.0"), 14, "duration = 2.0\ndt = \"auto\"");
  const Scene s = parse_scene_string(with_dt, "a.toml");
  EXPECT_FALSE(s.simulation.dt.has_value());
  EXPECT_FALSE(s.render.range.has_value());
  EXPECT_EQ(s.render.height, 0);
}

TEST(SceneParse, InlineTablesWork) {
  const std::string text = R"(
simulation = { duration = 1, name = "inline" }
materials = [{ name = "m", density = 1, youngs_modulus = 1, poisson_ratio = 0, restitution = 1, friction_angle_deg = 0 }]
particles = [{ radius = 1, position = [0, 0, 0], material = "m" }, { radius = 1, position = [3, 0, 0], material = "m" }]
)";
  const Scene s = parse_scene_string(text, "x.toml");
  EXPECT_EQ(s.name, "inline");
  EXPECT_EQ(s.particles.size(), 2u);
}

// Every file in tests/scenes/bad/ starts with "# expect: <substring>" and may follow it with
// "# at: <line>:<column>", the position the message must carry.
TEST(SceneParse, BadCorpusIsRejectedWithTheExpectedMessage) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kScenes + "/bad"))
    if (e.path().extension() == ".toml")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::ifstream in(file);
    std::string line1, line2;
    std::getline(in, line1);
    std::getline(in, line2);
    const std::string tag = "# expect: ";
    ASSERT_EQ(line1.rfind(tag, 0), 0u) << "first line must be '# expect: ...'";
    const std::string expect = line1.substr(tag.size());
    std::string prefix = file.string() + ":";
    if (line2.rfind("# at: ", 0) == 0)
      prefix += line2.substr(6) + ": ";

    std::string message;
    try {
      parse_scene_file(file.string());
      ADD_FAILURE() << "parsed without error";
      continue;
    } catch (const SceneError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(expect), std::string::npos) << "message: " << message;
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message;
  }
}

TEST(SceneParse, MessageFormat) {
  std::string bad = kMinimal;
  bad.replace(bad.find("density = 2500"), 14, "density = -1");
  EXPECT_EQ(error_of(bad, "bad.toml"), "bad.toml:6:11: materials[0].density: must be > 0 (got -1)");
  EXPECT_EQ(error_of("[[materials]]\nname = \"m\"\n", "bad.toml"),
            "bad.toml: simulation.duration: required key missing");
  const std::string syntax = error_of("[simulation]\nduration = = 1\n", "bad.toml");
  EXPECT_EQ(syntax.rfind("bad.toml:2:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("TOML syntax error"), std::string::npos) << syntax;
}

TEST(SceneParse, MissingFileIsASceneError) {
  EXPECT_THROW(parse_scene_file(kScenes + "/does_not_exist.toml"), SceneError);
}

TEST(SceneParse, WallLimitIsOnePercentOfTheRadius) {
  const std::string wall = R"(
[[walls]]
name = "floor"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "glass"
)";
  auto with_z = [&](const std::string& z) {
    std::string t = std::string(kMinimal) + wall;
    t.replace(t.find("0, 0, 0.01]"), 11, "0, 0, " + z + "]");
    return t;
  };
  EXPECT_EQ(error_of(with_z("0.00991")), "");
  EXPECT_NE(error_of(with_z("0.00989")).find("overlaps wall walls[0] \"floor\""),
            std::string::npos);
}

namespace {

std::vector<Particle> random_particles(std::size_t n, double r_lo, double r_hi, double box,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0, box), rad(r_lo, r_hi);
  std::vector<Particle> ps(n);
  for (Particle& p : ps) {
    p.radius = rad(rng);
    p.position = {pos(rng), pos(rng), pos(rng)};
  }
  return ps;
}

std::optional<detail::PairOverlap> brute_force(const std::vector<Particle>& ps) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = i + 1; j < ps.size(); ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (ps[i].position[k] - ps[j].position[k]) * (ps[i].position[k] - ps[j].position[k]);
      const double overlap = ps[i].radius + ps[j].radius - std::sqrt(d2);
      if (overlap > detail::kPairOverlap * std::min(ps[i].radius, ps[j].radius))
        return detail::PairOverlap{i, j, overlap};
    }
  return std::nullopt;
}

} // namespace

// The grid must find exactly the pair brute force finds, for mono- and very polydisperse sets.
TEST(SceneGeometry, GridAgreesWithBruteForce) {
  struct Case {
    double r_lo, r_hi, box;
  };
  for (const Case c : {Case{1, 1, 60}, Case{0.1, 3, 80}, Case{0.01, 20, 400}, Case{1, 1, 1e6}}) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const auto ps = random_particles(300, c.r_lo, c.r_hi, c.box, seed);
      const auto expected = brute_force(ps);
      const auto got = detail::find_pair_overlap(ps);
      ASSERT_EQ(got.has_value(), expected.has_value()) << "seed " << seed;
      if (got) {
        EXPECT_EQ(got->first, expected->first) << "seed " << seed;
        EXPECT_EQ(got->second, expected->second) << "seed " << seed;
      }
    }
  }
}

namespace {

// A lattice of n touching-free spheres above a floor, as scene text.
std::string lattice_scene(int n, bool add_overlap) {
  std::ostringstream t;
  t << "[simulation]\nduration = 1\n"
    << "[[materials]]\nname = \"glass\"\ndensity = 2500\nyoungs_modulus = 3e9\n"
    << "poisson_ratio = 0.25\nrestitution = 0.75\nfriction_angle_deg = 30\n"
    << "[[walls]]\nname = \"floor\"\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
    << "material = \"glass\"\n";
  t.precision(17);
  const int side = 30;
  for (int i = 0; i < n; ++i) {
    const double x = 0.021 * (i % side), y = 0.021 * (i / side % side),
                 z = 0.0105 + 0.021 * (i / (side * side));
    t << "[[particles]]\nname = \"p" << i << "\"\nradius = 0.01\nposition = [" << x << ", " << y
      << ", " << z << "]\nmaterial = \"glass\"\n";
  }
  if (add_overlap) // sits between particle 0 and the one above it, overlapping both
    t << "[[particles]]\nradius = 0.01\nposition = [0.0, 0.0, 0.02]\nmaterial = \"glass\"\n";
  return t.str();
}

} // namespace

TEST(SceneParse, TwentyThousandParticles) {
  const int n = 20000;
  const Scene s = parse_scene_string(lattice_scene(n, false), "big.toml");
  ASSERT_EQ(s.particles.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(s.particles[12345].name, "p12345");
  EXPECT_DOUBLE_EQ(s.particles[n - 1].position[2], 0.0105 + 0.021 * ((n - 1) / 900));

  const std::string err = error_of(lattice_scene(n, true), "big.toml");
  EXPECT_NE(err.find("particles[20000].position: particles[20000] (unnamed) overlaps "
                     "particles[0] \"p0\""),
            std::string::npos)
      << err;
}
