// Scene-file parser and validator (host only): the good scenes, defaults, the corpus of broken
// scenes under tests/scenes/bad/, the overlap grid against brute force, a 20,000-particle file,
// stages and variants, the [quick] overlay, generated clouds and packs.
#include "scene/accuracy_presets.hpp"
#include "scene/generate_particles.hpp"
#include "scene/pack_io.hpp"
#include "scene/pack_jitter.hpp"
#include "scene/scene.hpp"
#include "scene/toml_characters.hpp"
#include "scene/validate_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace rolldem::scene;
namespace render = rolldem::render;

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
std::string error_of(const std::string& text, const std::string& source = "t.toml",
                     bool quick = false) {
  try {
    parse_scene_string(text, source, quick);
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
  EXPECT_DOUBLE_EQ(s.output.checkpoint_every, 0.25);
  EXPECT_DOUBLE_EQ(s.output.checkpoint_wall_seconds, 30);
  EXPECT_DOUBLE_EQ(s.output.vtk_every, 0.01);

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

  EXPECT_TRUE(s.render.enabled);
  EXPECT_DOUBLE_EQ(s.render.every, 0.01);
  const render::RenderSettings& r = s.render.settings;
  EXPECT_EQ(r.field, render::Field::Layers);
  EXPECT_EQ(r.colormap, render::Colormap::Gray);
  ASSERT_TRUE(r.range.has_value());
  EXPECT_DOUBLE_EQ((*r.range)[0], -1);
  EXPECT_DOUBLE_EQ((*r.range)[1], 2.5);
  EXPECT_EQ(r.width, 800);
  EXPECT_EQ(r.height, 600);
  EXPECT_EQ(r.layers, 4);
  EXPECT_EQ(r.projection, render::Projection::Perspective);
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
  EXPECT_DOUBLE_EQ(s.output.every, 2.0 / 1000);   // duration / 1000 without [output]
  EXPECT_DOUBLE_EQ(s.output.checkpoint_every, 0); // off
  EXPECT_DOUBLE_EQ(s.output.checkpoint_wall_seconds, 600);
  EXPECT_DOUBLE_EQ(s.output.vtk_every, 0); // off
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
  const render::RenderSettings def;
  EXPECT_TRUE(r.render.enabled);
  EXPECT_DOUBLE_EQ(r.render.every, 0.5);
  EXPECT_EQ(def.field, render::Field::Uz);
  EXPECT_EQ(def.colormap, render::Colormap::Viridis);
  EXPECT_EQ(r.render.settings.field, def.field);
  EXPECT_EQ(r.render.settings.colormap, def.colormap);
  EXPECT_FALSE(r.render.settings.range.has_value());
  EXPECT_EQ(r.render.settings.width, def.width);
  EXPECT_EQ(r.render.settings.height, def.height);
  EXPECT_EQ(r.render.settings.layers, def.layers);
  EXPECT_EQ(r.render.settings.projection, def.projection);
  EXPECT_EQ(r.render.settings.view_direction, def.view_direction);
  EXPECT_EQ(r.render.settings.up, def.up);
  EXPECT_FALSE(r.render.settings.target.has_value());
  EXPECT_DOUBLE_EQ(r.render.settings.fov_deg, def.fov_deg);
  EXPECT_DOUBLE_EQ(r.render.settings.margin, def.margin);
  EXPECT_EQ(r.render.settings.background, def.background);
  EXPECT_TRUE(r.render.settings.draw_walls);
}

// [simulation] accuracy: the preset sets dt_fraction and skin_fraction, the file's own keys
// override it, and the default preset is the documented default step and skin.
TEST(SceneParse, AccuracyPresetsPickTheStepAndSkin) {
  auto with = [](const std::string& keys) {
    std::string t = kMinimal;
    t.replace(t.find("duration = 2.0"), 14, "duration = 2.0\n" + keys);
    return parse_scene_string(t, "a.toml").simulation;
  };
  const auto def = with("");
  EXPECT_EQ(def.accuracy, "balanced");
  EXPECT_EQ(def.accuracy, kDefaultAccuracy);
  EXPECT_FALSE(def.dt_fraction_given);
  EXPECT_FALSE(def.skin_fraction_given);
  const Simulation plain;
  EXPECT_DOUBLE_EQ(accuracy_preset("balanced")->dt_fraction, plain.dt_rayleigh_fraction);
  EXPECT_DOUBLE_EQ(accuracy_preset("balanced")->skin_fraction, plain.skin_fraction);
  for (const auto& p : kAccuracyPresets) {
    const auto s = with(std::string("accuracy = \"") + p.name + "\"");
    EXPECT_EQ(s.accuracy, p.name);
    EXPECT_DOUBLE_EQ(s.dt_rayleigh_fraction, p.dt_fraction) << p.name;
    EXPECT_DOUBLE_EQ(s.skin_fraction, p.skin_fraction) << p.name;
    EXPECT_STREQ(p.precision, "double") << p.name; // all keep double (results.md, "Precision")
  }
  // Finer to coarser: reference < balanced < fast in dt, and the errors they showed follow.
  EXPECT_LT(accuracy_preset("reference")->dt_fraction, accuracy_preset("balanced")->dt_fraction);
  EXPECT_LT(accuracy_preset("balanced")->dt_fraction, accuracy_preset("fast")->dt_fraction);
  for (size_t k = 0; k < kAccuracyPresets[0].measured.size(); ++k)
    EXPECT_LE(accuracy_preset("balanced")->measured[k].error,
              accuracy_preset("fast")->measured[k].error)
        << accuracy_preset("fast")->measured[k].case_name;
  const auto own = with("accuracy = \"fast\"\ndt_fraction = 0.1\nskin_fraction = 0.5");
  EXPECT_DOUBLE_EQ(own.dt_rayleigh_fraction, 0.1);
  EXPECT_DOUBLE_EQ(own.skin_fraction, 0.5);
  EXPECT_TRUE(own.dt_fraction_given);
  EXPECT_TRUE(own.skin_fraction_given);
  EXPECT_EQ(accuracy_preset("exact"), nullptr);
}

TEST(SceneParse, PrecisionIsAKeyAndAPresetSetting) {
  auto with = [](const std::string& keys) {
    std::string t = kMinimal;
    t.replace(t.find("duration = 2.0"), 14, "duration = 2.0\n" + keys);
    return parse_scene_string(t, "a.toml").simulation;
  };
  EXPECT_EQ(with("").precision, rolldem::Precision::Double);
  EXPECT_FALSE(with("").precision_given);
  for (const char* name : {"double", "mixed", "float"}) {
    const auto s = with(std::string("precision = \"") + name + "\"");
    EXPECT_STREQ(rolldem::precision_name(s.precision), name);
    EXPECT_TRUE(s.precision_given);
  }
  for (const auto& p : kAccuracyPresets)
    EXPECT_EQ(with(std::string("accuracy = \"") + p.name + "\"").precision,
              rolldem::precision_of(p.precision))
        << p.name;
  // An explicit key overrides the preset's.
  EXPECT_EQ(with("accuracy = \"reference\"\nprecision = \"mixed\"").precision,
            rolldem::Precision::Mixed);
}

TEST(SceneParse, ExplicitAutoValues) {
  const std::string text =
      std::string(kMinimal) + "[render]\nevery = 0.5\nrange = \"auto\"\nheight = 0\n";
  std::string with_dt = text;
  with_dt.replace(with_dt.find("duration = 2.0"), 14, "duration = 2.0\ndt = \"auto\"");
  const Scene s = parse_scene_string(with_dt, "a.toml");
  EXPECT_FALSE(s.simulation.dt.has_value());
  EXPECT_FALSE(s.render.settings.range.has_value());
  EXPECT_EQ(s.render.settings.height, 0);
}

// [[render.stills]]: in file order, colormap defaulting to [render]'s (after the [quick] overlay).
TEST(SceneParse, RenderStills) {
  const std::string text = std::string(kMinimal) + R"(
[render]
every = 0.5
colormap = "gray"
[[render.stills]]
file = "end_layers.png"
field = "layers"
[[render.stills]]
file = "end_speed.png"
field = "speed"
colormap = "viridis"
[quick.render]
colormap = "viridis"
)";
  const Scene s = parse_scene_string(text, "s.toml");
  ASSERT_EQ(s.render.stills.size(), 2u);
  EXPECT_EQ(s.render.stills[0].file, "end_layers.png");
  EXPECT_EQ(s.render.stills[0].field, render::Field::Layers);
  EXPECT_EQ(s.render.stills[0].colormap, render::Colormap::Gray);
  EXPECT_EQ(s.render.stills[1].file, "end_speed.png");
  EXPECT_EQ(s.render.stills[1].field, render::Field::Speed);
  EXPECT_EQ(s.render.stills[1].colormap, render::Colormap::Viridis);
  const Scene q = parse_scene_string(text, "s.toml", true);
  EXPECT_EQ(q.render.stills[0].colormap, render::Colormap::Viridis);
  EXPECT_TRUE(parse_scene_string(std::string(kMinimal) + "[render]\nevery = 0.5\n", "r.toml")
                  .render.stills.empty());

  // Messages: file:line:col, key path, why.
  const std::string head = std::string(kMinimal) + "[render]\nevery = 0.5\n[[render.stills]]\n";
  EXPECT_EQ(error_of(head + "file = \"a.png\"\nfield = \"uz\"\nsize = 3\n"),
            "t.toml:20:1: render.stills[0].size: unknown key");
  EXPECT_EQ(error_of(head + "file = \"a/b.png\"\nfield = \"uz\"\n"),
            "t.toml:18:8: render.stills[0].file: must be usable as a file name: no '/', '\\', "
            "control characters, \".\" or \"..\" (got \"a/b.png\")");
  EXPECT_EQ(error_of(head + "file = \"a.png\"\nfield = \"ur\"\n"),
            "t.toml:19:9: render.stills[0].field: must be one of \"ux\", \"uy\", \"uz\", \"u\", "
            "\"speed\", \"omega\", \"material\", \"layers\" (got \"ur\") (did you mean \"ux\"?)");
  EXPECT_EQ(
      error_of(head + "file = \"{variant}.png\"\nfield = \"uz\"\n"),
      "t.toml:18:8: render.stills[0].file: \"{variant}\" needs [[variants]]; without them the "
      "still is written once, at the end of the run");
}

// The retaining wall writes the paper's Figs. 3 and 4 per variant from its scene file.
TEST(SceneParse, RetainingWallStillsAreThePapersFigures) {
  const Scene s = parse_scene_file(kScenes + "/../../examples/retaining_wall.toml", true);
  ASSERT_EQ(s.render.stills.size(), 2u);
  EXPECT_EQ(s.render.stills[0].file, "fig3_layers_{variant}.png");
  EXPECT_EQ(s.render.stills[0].field, render::Field::Layers);
  EXPECT_EQ(s.render.stills[0].colormap, s.render.settings.colormap);
  EXPECT_EQ(s.render.stills[1].file, "fig4_uz_{variant}.png");
  EXPECT_EQ(s.render.stills[1].field, render::Field::Uz);
  EXPECT_EQ(s.render.stills[1].colormap, render::Colormap::Gray);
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
// "# at: <line>:<column>", the position the message must carry, and "# quick", to parse it with
// the [quick] overlay applied. Pack files they load are in tests/scenes/packs/.
TEST(SceneParse, BadCorpusIsRejectedWithTheExpectedMessage) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kScenes + "/bad"))
    if (e.path().extension() == ".toml")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 150u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::ifstream in(file);
    std::string line1, line;
    std::getline(in, line1);
    const std::string tag = "# expect: ";
    ASSERT_EQ(line1.rfind(tag, 0), 0u) << "first line must be '# expect: ...'";
    const std::string expect = line1.substr(tag.size());
    std::string prefix = file.string() + ":";
    bool quick = false;
    for (int k = 0; k < 2 && std::getline(in, line); ++k) {
      if (line.rfind("# at: ", 0) == 0)
        prefix += line.substr(6) + ": ";
      else if (line == "# quick")
        quick = true;
    }

    std::string message;
    try {
      parse_scene_file(file.string(), quick);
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

// Valid but implausible magnitudes (a unit slip) are warnings with the key's position and a
// hint, not errors (scene/plausibility.hpp): the scene still parses.
TEST(SceneParse, ImplausibleMagnitudesAreWarnings) {
  EXPECT_TRUE(parse_scene_string(kMinimal, "t.toml").warnings.empty());
  EXPECT_TRUE(parse_scene_file(kScenes + "/good.toml").warnings.empty());
  EXPECT_TRUE(parse_scene_file(kScenes + "/stages.toml").warnings.empty());
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kMinimal;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  // 2.65 g/cm^3 typed for 2650 kg/m^3 (the time step then is sqrt(1000) ~ 30x smaller).
  const Scene g = parse_scene_string(with("density = 2500", "density = 2.65"), "t.toml");
  EXPECT_DOUBLE_EQ(g.materials[0].density, 2.65);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_EQ(g.warnings[0], "t.toml:6:11: materials[0].density: 2.65 kg/m^3 is outside the "
                           "plausible densities [100, 25000] kg/m^3 (the time step scales with "
                           "its square root); 2.65 looks like g/cm^3: 2650 kg/m^3?");
  EXPECT_TRUE(
      parse_scene_string(with("density = 2500", "density = 2650"), "t.toml").warnings.empty());
  EXPECT_EQ(parse_scene_string(with("density = 2500", "density = 3e5"), "t.toml").warnings.size(),
            1u);
  // Young's modulus in GPa, a radius in mm, a [generate] diameter in mm.
  const Scene e = parse_scene_string(with("youngs_modulus = 3e9", "youngs_modulus = 70"), "t.toml");
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_EQ(e.warnings[0].rfind("t.toml:7:18: materials[0].youngs_modulus: 70 Pa is outside", 0),
            0u)
      << e.warnings[0];
  EXPECT_NE(e.warnings[0].find("70 looks like GPa: 7e+10 Pa?"), std::string::npos) << e.warnings[0];
  EXPECT_TRUE(parse_scene_string(with("youngs_modulus = 3e9", "youngs_modulus = 2e4"), "t.toml")
                  .warnings.empty());
  const Scene r = parse_scene_string(
      with("radius = 0.01\nposition = [0, 0, 0.01]", "radius = 15\nposition = [0, 0, 15]"),
      "t.toml");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("t.toml:12:10: particles[0].radius: 15 m is outside", 0), 0u)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("15 looks like mm: 0.015 m?"), std::string::npos) << r.warnings[0];
  const Scene d = parse_scene_string(std::string(kMinimal) + R"(
[generate]
material = "glass"
count = 2
diameter = [10, 30]
region_min = [-100, -100, 1]
region_max = [100, 100, 200]
)",
                                     "t.toml");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0],
            "t.toml:19:17: generate.diameter[1]: a diameter of 30 m (radius 15 m) is "
            "outside the plausible radii [1e-07, 10] m; 30 looks like mm: 0.03 m?");
}

// Non-ASCII text stays legal where TOML allows it (strings, comments, a byte-order mark), and is
// refused with its position where toml++ 3.3 would reach undefined behaviour (toml_characters.hpp).
TEST(SceneParse, NonAsciiCharactersOnlyWhereTomlAllowsThem) {
  std::string ok = std::string("\xEF\xBB\xBF# 30\xC2\xB0 friction, \xCF\x88 = 0\n") + kMinimal;
  for (const char* from : {"name = \"glass\"", "material = \"glass\""}) {
    const std::string f = from;
    const std::string to = f.substr(0, f.size() - 1) + " \xC3\xB8 2 mm \xE3\x80\x81\"";
    ok.replace(ok.find(f), f.size(), to);
  }
  const std::string extra = "[notes]\n"
                            "a = '\xE2\x80\x83'\n"
                            "ml = \"\"\"\n\xC2\xA7 \\\"\xC2\xA7\\\n   x\xC2\xA7 \"\"\"\"\n"
                            "ml2 = '''\xEF\xB1\xBF''''\n";
  // Only the characters are checked here: [notes] is not a scene table.
  EXPECT_NO_THROW(check_toml_characters(ok + extra, "ok.toml"));
  const Scene s = parse_scene_string(ok, "ok.toml");
  EXPECT_EQ(s.materials.at(0).name, "glass \xC3\xB8 2 mm \xE3\x80\x81");

  const auto check = [](const std::string& text, const std::string& expect) {
    try {
      check_toml_characters(text, "t.toml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expect, 0), 0u) << e.what();
    }
  };
  check("a = 1\xCC\xAA\n", "t.toml:1:6: character U+032A outside a string or comment");
  check("x = \"\xC2\xA7\"\nb = \xEF\xB1\xBF\n", "t.toml:2:5: character U+FC7F");
  check("# \xC2\xB0\n\xC2\xB0 = 1\n", "t.toml:2:1: character U+00B0");
  check("s = \"\"\"\\\n  \xC2\xA7\"\"\"\n",
        "t.toml:2:3: character U+00A7 right after a line-ending backslash");
  check("s = \"\"\"\\\xC2\xA7\"\"\"\n",
        "t.toml:1:9: character U+00A7 after a backslash is not a TOML escape");
  check("s = \"\"\"a\"\"\"\"\xC2\xA7\n", "t.toml:1:13: character U+00A7 outside");
  check("s = 'a\xED\xA0\x80'\n", "t.toml:1:7: malformed UTF-8"); // a surrogate
  check("s = 'a\xC0\xAF'\n", "t.toml:1:7: malformed UTF-8");     // overlong '/'
  check("s = 'a\xE2\x80'", "t.toml:1:7: malformed UTF-8");       // truncated
  // A quote escaped in a basic string does not end it, so the degree sign is still inside.
  EXPECT_NO_THROW(check_toml_characters("s = \"\\\"\xC2\xB0\"\n", "t.toml"));
  // A quote opens a string only where TOML can start one; mid-token toml++ reads on as a bare
  // value and classifies what follows (found by the fuzzer: fuzz/regressions/).
  check("s =0\"0-\\\xC2\xA7\n\"", "t.toml:1:9: character U+00A7 outside");
  check("v = 1.\"\xC2\xA7\"\n", "t.toml:1:8: character U+00A7 outside");
  EXPECT_NO_THROW(check_toml_characters("a.\"\xC2\xA7\" = 1\n[t.'\xC2\xB0']\nx = [\"\xC2\xB0\",\n  "
                                        "{k.\"\xC2\xB0\" = '\xC2\xB0'}, \"\xC2\xB0\"]\n",
                                        "t.toml"));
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

// --- stages, variants and the [quick] overlay ----------------------------------------------------

namespace {

void expect_override(const MaterialOverride& o, const std::string& name,
                     std::optional<double> friction, std::optional<double> rolling,
                     std::optional<double> restitution, std::optional<RollingModel> model) {
  SCOPED_TRACE(name);
  EXPECT_EQ(o.name, name);
  EXPECT_EQ(o.friction_angle_deg, friction);
  EXPECT_EQ(o.rolling_angle_deg, rolling);
  EXPECT_EQ(o.restitution, restitution);
  EXPECT_EQ(o.rolling_model, model);
}

} // namespace

TEST(SceneStages, StagesSceneHasExactlyTheWrittenValues) {
  const Scene s = parse_scene_file(kScenes + "/stages.toml");
  EXPECT_EQ(s.name, "passive_push");
  EXPECT_DOUBLE_EQ(s.simulation.duration, 1.0 + 0.25 + 2.0); // no duration: sum of the stages'
  EXPECT_DOUBLE_EQ(s.output.every, (1.0 + 0.25 + 2.0) / 1000);
  EXPECT_TRUE(s.pack_file.empty());

  const Generate& g = s.generate;
  EXPECT_TRUE(g.enabled);
  EXPECT_EQ(g.material, "glass");
  EXPECT_EQ(g.count, 300);
  EXPECT_EQ(g.seed, 2016u);
  EXPECT_EQ(g.diameter_min, 0.0015);
  EXPECT_EQ(g.diameter_max, 0.0025);
  expect_vec(g.region_min, 0, 0, 0);
  expect_vec(g.region_max, 0.2, 0.01, 0.3);
  ASSERT_EQ(s.particles.size(), 301u); // [[particles]] first, then the cloud
  EXPECT_EQ(s.particles[0].name, "tracer");
  EXPECT_EQ(s.particles[0].material, "steel");
  const std::vector<Particle> cloud = generate_particles(g);
  for (std::size_t i = 1; i < s.particles.size(); ++i) {
    EXPECT_EQ(s.particles[i].material, "glass");
    EXPECT_EQ(s.particles[i].position, cloud[i - 1].position);
    EXPECT_EQ(s.particles[i].radius, cloud[i - 1].radius);
  }

  ASSERT_EQ(s.stages.size(), 3u);
  const Stage& deposit = s.stages[0];
  EXPECT_EQ(deposit.name, "deposit");
  EXPECT_EQ(deposit.until, Stage::Until::Settled);
  EXPECT_EQ(deposit.duration, 1.0);
  EXPECT_EQ(deposit.settle_ratio, 1e-5);
  EXPECT_TRUE(deposit.frictionless);
  EXPECT_EQ(deposit.modulus_scale, 0.01);
  EXPECT_EQ(deposit.damping_rate, 20.0);
  EXPECT_FALSE(deposit.remove_above.has_value());
  EXPECT_EQ(deposit.save_pack, "");
  EXPECT_FALSE(deposit.reset_reference);
  EXPECT_EQ(deposit.move_wall, "");
  EXPECT_TRUE(deposit.materials.empty());

  const Stage& trim = s.stages[1];
  EXPECT_EQ(trim.name, "trim");
  EXPECT_EQ(trim.until, Stage::Until::Time);
  EXPECT_EQ(trim.duration, 0.25);
  EXPECT_EQ(trim.remove_above, 0.1);
  EXPECT_EQ(trim.save_pack, "pack.csv");
  EXPECT_TRUE(trim.reset_reference);
  EXPECT_FALSE(trim.frictionless);
  ASSERT_EQ(trim.materials.size(), 2u);
  expect_override(trim.materials[0], "glass", 30.0, 2.0, 0.4, RollingModel::Epsd);
  expect_override(trim.materials[1], "steel", std::nullopt, std::nullopt, 0.8, std::nullopt);

  const Stage& push = s.stages[2];
  EXPECT_EQ(push.name, "push");
  EXPECT_EQ(push.until, Stage::Until::WallDisplacement);
  EXPECT_EQ(push.duration, 2.0);
  EXPECT_TRUE(push.reset_reference);
  EXPECT_EQ(push.move_wall, "gamma");
  expect_vec(push.wall_velocity, -0.05, 0, 0);
  EXPECT_EQ(push.ramp_time, 0.005);
  EXPECT_EQ(push.distance, 0.02);

  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_EQ(s.variants[0].name, "psi0");
  ASSERT_EQ(s.variants[0].materials.size(), 1u);
  expect_override(s.variants[0].materials[0], "glass", std::nullopt, 0.0, std::nullopt,
                  std::nullopt);
  EXPECT_EQ(s.variants[1].name, "baseline");
  EXPECT_TRUE(s.variants[1].materials.empty());
}

TEST(SceneStages, QuickOverlayMergesByNameAndReplacesValues) {
  const Scene full = parse_scene_file(kScenes + "/stages.toml");
  const Scene s = parse_scene_file(kScenes + "/stages.toml", true);
  EXPECT_EQ(s.generate.count, 40); // [quick.generate] count
  EXPECT_EQ(s.generate.seed, 2016u);
  EXPECT_EQ(s.generate.diameter_max, 0.0025);
  EXPECT_EQ(s.particles.size(), 41u);
  EXPECT_EQ(s.output.every, 0.01); // a section the main document does not have
  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_DOUBLE_EQ(s.simulation.duration, 1.0 + 0.25 + 0.05);

  // "deposit" is not named in [quick]: unchanged.
  EXPECT_EQ(s.stages[0].name, "deposit");
  EXPECT_EQ(s.stages[0].duration, 1.0);
  EXPECT_EQ(s.stages[0].settle_ratio, 1e-5);
  // "trim": only its steel override changes.
  const Stage& trim = s.stages[1];
  EXPECT_EQ(trim.duration, 0.25);
  EXPECT_EQ(trim.save_pack, "pack.csv");
  ASSERT_EQ(trim.materials.size(), 2u);
  expect_override(trim.materials[0], "glass", 30.0, 2.0, 0.4, RollingModel::Epsd);
  expect_override(trim.materials[1], "steel", std::nullopt, std::nullopt, 0.7, std::nullopt);
  // "push": two values replaced, the rest kept.
  const Stage& push = s.stages[2];
  EXPECT_EQ(push.name, "push");
  EXPECT_EQ(push.duration, 0.05);
  EXPECT_EQ(push.distance, 0.001);
  EXPECT_EQ(push.until, Stage::Until::WallDisplacement);
  EXPECT_EQ(push.move_wall, "gamma");
  expect_vec(push.wall_velocity, -0.05, 0, 0);
  EXPECT_EQ(push.ramp_time, 0.005);

  ASSERT_EQ(s.variants.size(), 2u);
  ASSERT_EQ(s.variants[0].materials.size(), 1u);
  EXPECT_EQ(s.variants[0].materials[0].rolling_angle_deg, 0.5);
  EXPECT_EQ(s.variants[1].name, "baseline");

  // Everything else as without --quick.
  EXPECT_EQ(s.name, full.name);
  EXPECT_EQ(s.materials.size(), full.materials.size());
  EXPECT_EQ(s.walls.size(), full.walls.size());
  EXPECT_EQ(s.probes.size(), full.probes.size());
}

TEST(SceneStages, QuickOverlayDetails) {
  const std::string quick_bad = std::string(kMinimal) + "[[quick.stages]]\nname = \"nope\"\n";
  // Ignored without quick (but it must still be a table), and a no-op where there is none.
  EXPECT_EQ(error_of(quick_bad), "");
  EXPECT_EQ(parse_scene_string(kMinimal, "t.toml", true).particles.size(), 1u);
  EXPECT_EQ(error_of(quick_bad, "t.toml", true),
            "t.toml:16:8: quick.stages[0].name: no stages entry is named \"nope\"");
  EXPECT_EQ(error_of("quick = 1\n" + std::string(kMinimal)),
            "t.toml:1:9: quick: expected a table, got integer");

  // A value replaces, arrays included; tables merge; inline tables work like [quick.x].
  const Scene q = parse_scene_string(
      std::string(kMinimal) + "[quick]\nsimulation = { duration = 0.5, gravity = [0, 0, -1] }\n"
                              "materials = [{ name = \"glass\", density = 1000 }]\n",
      "t.toml", true);
  EXPECT_EQ(q.simulation.duration, 0.5);
  expect_vec(q.simulation.gravity, 0, 0, -1);
  EXPECT_EQ(q.simulation.skin_fraction, 0.25);
  EXPECT_EQ(q.materials[0].density, 1000);
  EXPECT_EQ(q.materials[0].youngs_modulus, 3e9);

  // Messages about values from [quick] point into [quick].
  const std::string bad_value = std::string(kMinimal) + "[quick.simulation]\nduration = -1\n";
  EXPECT_EQ(error_of(bad_value), "");
  EXPECT_EQ(error_of(bad_value, "t.toml", true),
            "t.toml:16:12: simulation.duration: must be > 0 (got -1)");
  // [[particles]] entries are matched by name too; unnamed ones cannot be.
  EXPECT_NE(error_of(std::string(kMinimal) + "[[quick.particles]]\nname = \"ball\"\nradius = 1\n",
                     "t.toml", true)
                .find("quick.particles[0].name: no particles entry is named \"ball\""),
            std::string::npos);
}

TEST(SceneStages, DefaultsAreApplied) {
  const std::string text = std::string(kMinimal) +
                           "[[stages]]\nname = \"fill\"\nduration = 0.5\nsave_pack = \"p.csv\"\n"
                           "[[stages]]\nname = \"after\"\nduration = 0.25\n"
                           "[[variants]]\nname = \"v\"\n";
  const Scene s = parse_scene_string(text, "t.toml");
  EXPECT_EQ(s.simulation.duration, 2.0); // given: kept, not the stages' sum
  EXPECT_EQ(s.output.every, 2.0 / 1000);
  EXPECT_FALSE(s.generate.enabled);
  EXPECT_TRUE(s.pack_file.empty());
  ASSERT_EQ(s.stages.size(), 2u);
  const Stage def;
  const Stage& st = s.stages[1];
  EXPECT_EQ(st.name, "after");
  EXPECT_EQ(st.duration, 0.25);
  EXPECT_EQ(st.until, Stage::Until::Time);
  EXPECT_EQ(st.settle_ratio, 1e-6);
  EXPECT_EQ(st.settle_ratio, def.settle_ratio);
  EXPECT_FALSE(st.frictionless);
  EXPECT_EQ(st.modulus_scale, 1.0);
  EXPECT_EQ(st.damping_rate, 0.0);
  EXPECT_FALSE(st.remove_above.has_value());
  EXPECT_EQ(st.save_pack, "");
  EXPECT_FALSE(st.reset_reference);
  EXPECT_EQ(st.move_wall, "");
  expect_vec(st.wall_velocity, 0, 0, 0);
  EXPECT_EQ(st.ramp_time, 0.0);
  EXPECT_EQ(st.distance, 0.0);
  EXPECT_TRUE(st.materials.empty());
  ASSERT_EQ(s.variants.size(), 1u);
  EXPECT_TRUE(s.variants[0].materials.empty());

  // Settled stage without settle_ratio; a moving wall without ramp_time.
  std::string wall = std::string(kMinimal) +
                     "[[walls]]\nname = \"w\"\ntype = \"plane\"\npoint = [1, 0, 0]\n"
                     "normal = [-1, 0, 0]\nmaterial = \"glass\"\n"
                     "[[stages]]\nname = \"s\"\nuntil = \"settled\"\nduration = 1\n"
                     "[[stages]]\nname = \"m\"\nduration = 1\nmove_wall = \"w\"\n"
                     "wall_velocity = [-1, 0, 0]\n";
  const Scene w = parse_scene_string(wall, "t.toml");
  EXPECT_EQ(w.stages[0].until, Stage::Until::Settled);
  EXPECT_EQ(w.stages[0].settle_ratio, 1e-6);
  EXPECT_EQ(w.stages[1].ramp_time, 0.0);

  // Without [[stages]] (or with an empty array) simulation.duration is required.
  std::string no_duration = kMinimal;
  no_duration.replace(no_duration.find("duration = 2.0"), 14, "");
  EXPECT_EQ(error_of(no_duration + "stages = []\n"),
            "t.toml:2:1: simulation.duration: required key missing");
  EXPECT_EQ(parse_scene_string(no_duration + "[[stages]]\nname = \"a\"\nduration = 3\n", "t.toml")
                .simulation.duration,
            3.0);
}

// --- [generate] ----------------------------------------------------------------------------------

namespace {

std::string generate_scene(unsigned long long seed, int count, const std::string& diameter) {
  std::string text = kMinimal;
  text.replace(text.find("[[particles]]"), std::string::npos, "");
  return text +
         "[[walls]]\nname = \"floor\"\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
         "material = \"glass\"\n"
         "[generate]\nmaterial = \"glass\"\ncount = " +
         std::to_string(count) + "\nseed = " + std::to_string(seed) + "\ndiameter = " + diameter +
         "\nregion_min = [-0.05, 0.0, 0.0]\nregion_max = [0.15, 0.01, 0.3]\n";
}

bool same_particles(const std::vector<Particle>& a, const std::vector<Particle>& b) {
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].radius != b[i].radius || a[i].position != b[i].position ||
        a[i].velocity != b[i].velocity || a[i].material != b[i].material)
      return false;
  return true;
}

} // namespace

TEST(SceneGenerate, ReproducibleBySeedWithinItsBoundsAndWithoutOverlaps) {
  const std::string diameter = "[0.0015, 0.0025]";
  const Scene a = parse_scene_string(generate_scene(2016, 2000, diameter), "g.toml");
  const Scene b = parse_scene_string(generate_scene(2016, 2000, diameter), "g.toml");
  const Scene c = parse_scene_string(generate_scene(2017, 2000, diameter), "g.toml");
  ASSERT_EQ(a.particles.size(), 2000u);
  EXPECT_TRUE(same_particles(a.particles, b.particles));
  ASSERT_EQ(c.particles.size(), 2000u);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    differ += a.particles[i].position != c.particles[i].position;
  EXPECT_EQ(differ, a.particles.size()); // every sphere moves with the seed

  double d_lo = 1, d_hi = 0;
  for (const Particle& p : a.particles) {
    EXPECT_EQ(p.material, "glass");
    EXPECT_EQ(p.name, "");
    expect_vec(p.velocity, 0, 0, 0);
    d_lo = std::min(d_lo, 2 * p.radius);
    d_hi = std::max(d_hi, 2 * p.radius);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p.position[k] - p.radius, a.generate.region_min[k]);
      EXPECT_LE(p.position[k] + p.radius, a.generate.region_max[k]);
    }
  }
  EXPECT_GE(d_lo, 0.0015);
  EXPECT_LE(d_hi, 0.0025);
  EXPECT_LT(d_lo, 0.0016); // the range is used, not just one end of it
  EXPECT_GT(d_hi, 0.0024);
  // No contact at all, not merely none beyond the 1% limit.
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    for (std::size_t j = i + 1; j < a.particles.size(); ++j) {
      const Particle &p = a.particles[i], &q = a.particles[j];
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (p.position[k] - q.position[k]) * (p.position[k] - q.position[k]);
      ASSERT_GT(std::sqrt(d2), p.radius + q.radius) << i << " " << j;
    }

  // Equal diameters are allowed; a count the region cannot hold is an error at [generate].
  const Scene mono = parse_scene_string(generate_scene(1, 10, "[0.002, 0.002]"), "g.toml");
  for (const Particle& p : mono.particles)
    EXPECT_EQ(p.radius, 0.001);
  const std::string err = error_of(generate_scene(1, 1000000, diameter), "g.toml");
  EXPECT_EQ(err.rfind("g.toml:17:1: generate: the region holds ", 0), 0u) << err;
  EXPECT_NE(err.find("fewer than count = 1000000"), std::string::npos) << err;
}

// --- [pack] --------------------------------------------------------------------------------------

namespace {

class TempDir {
public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "rolldem_test_scene_XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
      throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

private:
  fs::path path_;
};

const char* kPackScene = R"([simulation]
duration = 1.0
[[materials]]
name = "glass"
density = 2500
youngs_modulus = 3e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30
[[walls]]
name = "floor"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "glass"
[pack]
file = "data/pack.csv"
)";

// Particles with values that only survive a round trip if all 17 digits are written.
std::vector<Particle> awkward_particles() {
  std::vector<Particle> ps;
  for (int i = 0; i < 50; ++i) {
    Particle p;
    p.name = i % 7 == 0 ? "p" + std::to_string(i) : "";
    p.material = "glass";
    p.radius = 0.001 + 1e-3 / 3 + i * 1e-19;
    p.position = {0.1 + 0.2 + 0.003 * i, -1.0 / 3, 0.01 + std::nextafter(0.002, 1.0) * i};
    p.velocity = {1e-300, -0.0, std::numeric_limits<double>::min()}; // smallest normal
    p.angular_velocity = {std::sqrt(2.0), -std::acos(-1.0), 1e300};
    ps.push_back(p);
  }
  return ps;
}

bool bitwise_equal(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

} // namespace

TEST(ScenePack, LoadsAWrittenPackExactly) {
  const TempDir dir;
  Pack pack;
  pack.scene_name = "deposit";
  pack.time = 0.75;
  pack.particles = awkward_particles();
  fs::create_directories(dir.path() / "data");
  write_pack((dir.path() / "data" / "pack.csv").string(), pack);
  const std::string scene_path = dir.file(
      "scene.toml", std::string(kPackScene) +
                        "[[particles]]\nname = \"ball\"\nradius = 0.01\nposition = [-1, 0, 0.5]\n"
                        "material = \"glass\"\n"
                        "[[probes]]\nname = \"p7\"\nparticle = \"p7\"\nfields = [\"z\"]\n");
  const Scene s = parse_scene_file(scene_path);
  EXPECT_EQ(s.pack_file, (dir.path() / "data/pack.csv").string());
  ASSERT_EQ(s.particles.size(), 1 + pack.particles.size());
  EXPECT_EQ(s.particles[0].name, "ball"); // [[particles]] first
  for (std::size_t i = 0; i < pack.particles.size(); ++i) {
    SCOPED_TRACE(i);
    const Particle &want = pack.particles[i], &got = s.particles[1 + i];
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.material, want.material);
    EXPECT_TRUE(bitwise_equal(got.radius, want.radius));
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(bitwise_equal(got.position[k], want.position[k])) << k;
      EXPECT_TRUE(bitwise_equal(got.velocity[k], want.velocity[k])) << k;
      EXPECT_TRUE(bitwise_equal(got.angular_velocity[k], want.angular_velocity[k])) << k;
    }
  }
  ASSERT_EQ(s.probes.size(), 1u); // pack particles' names can be probed
  EXPECT_EQ(s.probes[0].particle, "p7");

  // The path is relative to the scene's folder, also for parse_scene_string; [pack] alone is
  // enough particles; [generate] comes before the pack.
  const Scene t = parse_scene_string(kPackScene, (dir.path() / "other.toml").string());
  EXPECT_EQ(t.particles.size(), pack.particles.size());
  const Scene g = parse_scene_string(std::string(kPackScene) +
                                         "[generate]\nmaterial = \"glass\"\ncount = 5\n"
                                         "diameter = [0.001, 0.001]\nregion_min = [-0.1, 0, 0.1]\n"
                                         "region_max = [0, 0.1, 0.2]\n",
                                     (dir.path() / "gen.toml").string());
  ASSERT_EQ(g.particles.size(), 5 + pack.particles.size());
  EXPECT_EQ(g.generate.seed, 1u); // default
  EXPECT_TRUE(bitwise_equal(g.particles[5].position[0], pack.particles[0].position[0]));
}

TEST(ScenePack, RecipeRoundTripsAndIsOptional) {
  const TempDir dir;
  Pack pack;
  pack.scene_name = "deposit";
  pack.particles = awkward_particles();
  pack.recipe = "0123456789abcdef";
  const std::string path = (dir.path() / "pack.csv").string();
  write_pack(path, pack);
  EXPECT_EQ(read_pack(path).recipe, pack.recipe);
  pack.recipe.clear(); // packs of older versions have no recipe line
  write_pack(path, pack);
  EXPECT_EQ(read_pack(path).recipe, "");
  EXPECT_EQ(read_pack(path).particles.size(), pack.particles.size());
}

// What decides the saved pack: a change in a packing stage, a material, [generate] or the series
// spacing that "settled" is tested on changes the recipe; comments, checkpoints, [render],
// [[probes]], [[variants]] and the push after the pack do not.
TEST(SceneStages, PackingRecipeCoversExactlyWhatMakesThePack) {
  std::ifstream in(kScenes + "/stages.toml");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string base = buf.str();
  const std::string source = kScenes + "/stages.toml";
  auto recipe = [&](const std::string& text, bool quick = false) {
    return parse_scene_string(text, source, quick).packing_recipe;
  };
  auto edit = [&](const std::string& from, const std::string& to) {
    const std::size_t at = base.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string t = base;
    return t.replace(at, from.size(), to);
  };
  const std::string r = recipe(base);
  EXPECT_NE(r.find("remove_above"), std::string::npos);
  EXPECT_EQ(r.find("wall_velocity"), std::string::npos); // the push is not in it
  EXPECT_EQ(recipe("# a comment\n" + base + "\n# another\n"), r);
  EXPECT_EQ(recipe(edit("wall_velocity = [-0.05, 0, 0]", "wall_velocity = [-0.1, 0, 0]")), r);
  EXPECT_EQ(recipe(edit("name = \"baseline\"", "name = \"other\"")), r);
  EXPECT_EQ(recipe(edit("fields = [\"x\", \"z\"]", "fields = [\"z\"]")), r);
  EXPECT_EQ(recipe(base + "[render]\nevery = 0.5\n"), r);
  const std::string with_output = base + "[output]\nevery = 0.01\n";
  EXPECT_NE(recipe(with_output), r);
  EXPECT_EQ(recipe(with_output + "checkpoint_every = 0.1\n"), recipe(with_output));
  EXPECT_EQ(recipe(with_output + "vtk_every = 0.1\n"), recipe(with_output));
  EXPECT_NE(recipe(edit("remove_above = 0.1", "remove_above = 0.09")), r);
  EXPECT_NE(recipe(edit("count = 300", "count = 301")), r);
  EXPECT_NE(recipe(edit("youngs_modulus = 5.0e6", "youngs_modulus = 6.0e6")), r);
  EXPECT_NE(recipe(base, true), r); // [quick] changes [generate]
  EXPECT_EQ(recipe(base, true), recipe(base, true));
}

TEST(ScenePack, BadPacksAreClearErrors) {
  const TempDir dir;
  const std::string scene = dir.file("scene.toml", kPackScene);
  const std::string pack_path = (dir.path() / "data" / "pack.csv").string();
  fs::create_directories(dir.path() / "data");
  auto error = [&] {
    try {
      parse_scene_file(scene);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string at = scene + ":17:8: pack.file: ";

  EXPECT_EQ(error(), at + pack_path + ": cannot open pack file");

  Pack pack;
  pack.particles = awkward_particles();
  pack.particles[3].material = "steel";
  write_pack(pack_path, pack);
  const std::string steel = error(); // row 3 is line 9; its material starts after "3,,"
  EXPECT_EQ(steel, at +
                       "pack particle 3 has material \"steel\", which the scene does not "
                       "define (pack file " +
                       pack_path + ":9:4)")
      << steel;

  // Truncated: a row missing, or a row cut short.
  pack.particles = awkward_particles();
  write_pack(pack_path, pack);
  std::string text;
  {
    std::ifstream in(pack_path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::size_t checksum_line = text.rfind('\n', text.size() - 2) + 1;
  EXPECT_EQ(text.compare(checksum_line, 11, "# checksum "), 0) << "write_pack's last line";
  const std::size_t last_row = text.rfind('\n', checksum_line - 2) + 1;
  std::ofstream(pack_path, std::ios::trunc) << text.substr(0, last_row);
  EXPECT_EQ(error(), at + pack_path + ":55:1: header says 50 particles, file has 49 (truncated?)");
  std::ofstream(pack_path, std::ios::trunc) << text.substr(0, last_row + 20);
  const std::string cut = error();
  EXPECT_EQ(cut.rfind(at + pack_path + ":55:", 0), 0u) << cut;
  EXPECT_NE(cut.find(": expected 13 columns, got "), std::string::npos) << cut;

  // A pack that does not fit the scene: a sphere sunk into the floor, or overlapping another.
  pack.particles = awkward_particles();
  pack.particles[4].position[2] = 0.5 * pack.particles[4].radius;
  write_pack(pack_path, pack);
  const std::string wall = error();
  EXPECT_EQ(wall.rfind(at + "pack particle 4 overlaps wall walls[0] \"floor\": centre is ", 0), 0u)
      << wall;
  EXPECT_NE(wall.find("(pack file " + pack_path + ":10:"), std::string::npos) << wall;
  pack.particles = awkward_particles();
  pack.particles[9].position = pack.particles[8].position;
  write_pack(pack_path, pack);
  const std::string pair = error();
  EXPECT_EQ(pair.rfind(at + "pack particle 9 overlaps pack particle 8 by ", 0), 0u) << pair;
  EXPECT_NE(pair.find("(pack file " + pack_path + ":15:"), std::string::npos) << pair;

  // Names are unique across [[particles]] and the pack.
  pack.particles = awkward_particles();
  write_pack(pack_path, pack);
  const std::string twice = dir.file(
      "twice.toml", std::string(kPackScene) + "[[particles]]\nname = \"p14\"\nradius = 0.01\n"
                                              "position = [-1, 0, 0.5]\nmaterial = \"glass\"\n");
  try {
    parse_scene_file(twice);
    ADD_FAILURE() << "parsed";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("pack particle 14 is named \"p14\", like particles[0]"),
              std::string::npos)
        << e.what();
  }
}

std::string refusal_text(const std::string& path) {
  try {
    read_pack(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "loaded";
}

// Each refusal of read_pack names the file, the line and the column of the offending value:
// numbers that are not finite, radii that are not > 0, ids that repeat or are not whole
// numbers, and a checksum line that does not match what precedes it (without one, a pack
// written by hand still loads).
TEST(ScenePack, EachRefusalNamesFileLineAndColumn) {
  const TempDir dir;
  const std::string head = "# rolldem pack v1\n# scene hand\n# time 0\n# particles 2\n"
                           "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz\n";
  const std::string row0 = "0,,glass,0.01,0.3,0,0.02,0,0,0,0,0,0\n";
  const std::string row1 = "1,b,glass,0.01,0.5,0,0.02,0,0,0,0,0,0\n";
  const std::string path = dir.file("pack.csv", head + row0 + row1);
  EXPECT_EQ(read_pack(path).particles.size(), 2u); // by hand, no checksum line: loads
  EXPECT_EQ(read_pack(path).rows.at(1).line, 7);
  EXPECT_EQ(read_pack(path).rows.at(1).column[4], 16); // x of "1,b,glass,0.01,0.5"
  auto refusal = [&](const std::string& second_row) {
    dir.file("pack.csv", head + row0 + second_row);
    try {
      read_pack(path);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_EQ(refusal("1,b,glass,0.01,nan,0,0.02,0,0,0,0,0,0\n"),
            path + ":7:16: x: nan is not a finite number");
  EXPECT_EQ(refusal("1,b,glass,0.01,0.5,0,0.02,0,0,-inf,0,0,0\n"),
            path + ":7:31: vz: -inf is not a finite number");
  EXPECT_EQ(refusal("1,b,glass,0.01,0.5,0,0.02,0,0,0,0,0,1e999\n"),
            path + ":7:37: wz: 1e999 is not a finite number");
  EXPECT_EQ(refusal("1,b,glass,0,0.5,0,0.02,0,0,0,0,0,0\n"),
            path + ":7:11: radius: must be > 0 (got 0)");
  EXPECT_EQ(refusal("1,b,glass,-0.01,0.5,0,0.02,0,0,0,0,0,0\n"),
            path + ":7:11: radius: must be > 0 (got -0.01)");
  EXPECT_EQ(refusal("1,b,glass,0.01,0.5,0,0.02,0,0,0,0,0,0\n").substr(0, 6), "loaded");
  EXPECT_EQ(refusal("0,b,glass,0.01,0.5,0,0.02,0,0,0,0,0,0\n"),
            path + ":7:1: id: 0 repeats the id of line 6 (ids must be unique)");
  EXPECT_EQ(refusal("1.5,b,glass,0.01,0.5,0,0.02,0,0,0,0,0,0\n"),
            path + ":7:1: id: \"1.5\" is not a whole number >= 0");
  EXPECT_EQ(refusal("1,b,glass,0.01,0.5,0,0.0x2,0,0,0,0,0,0\n"),
            path + ":7:22: z: malformed number \"0.0x2\"");
  EXPECT_EQ(refusal("1,b,glass,0.01,0.5,0,0.02,0,0,0,0,0\n"),
            path + ":7:36: expected 13 columns, got 12");

  // write_pack's checksum line: checked when present, anywhere a byte changed.
  Pack pack;
  pack.scene_name = "deposit";
  pack.particles = awkward_particles();
  write_pack(path, pack);
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t sum_at = text.rfind("# checksum rolldem-hash64 ");
  ASSERT_NE(sum_at, std::string::npos);
  EXPECT_EQ(text.size() - sum_at, 26 + 16 + 1u) << "the last line, 16 hex digits";
  EXPECT_EQ(read_pack(path).particles.size(), 50u);
  std::string edited = text;
  const std::size_t y = edited.find(",-0.33333333333333331,");
  ASSERT_NE(y, std::string::npos);
  edited[y + 5] = '4'; // still a valid pack, a different y
  dir.file("pack.csv", edited);
  try {
    read_pack(path);
    ADD_FAILURE() << "an edited pack with its old checksum loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":56:27: checksum ", 0), 0u) << e.what();
  }
  dir.file("pack.csv", edited.substr(0, sum_at)); // the checksum line deleted: a hand edit
  EXPECT_EQ(read_pack(path).particles.size(), 50u);
  dir.file("pack.csv", text.substr(0, sum_at) + text.substr(sum_at) + row0);
  EXPECT_EQ(refusal_text(path).rfind(path + ":57:1: a line after the \"# checksum\" line", 0), 0u)
      << refusal_text(path);
}

// A scene reading a pack refuses, with the pack file's line and column, a centre outside the
// scene's domain and spheres overlapping beyond the scene's overlap limit.
TEST(ScenePack, SceneRefusalsNameThePackFilesLineAndColumn) {
  const TempDir dir;
  const std::string head = "# rolldem pack v1\n# particles 2\n"
                           "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz\n"
                           "0,,glass,0.01,0.3,0,0.02,0,0,0,0,0,0\n";
  dir.file("data/pack.csv", head + "1,,glass,0.01,0.5,0.25,0.02,0,0,0,0,0,0\n");
  const std::string scene =
      std::string(kPackScene)
          .replace(std::string(kPackScene).find("duration = 1.0\n"), 15,
                   "duration = 1.0\ndomain_min = [-1, -0.1, -1]\ndomain_max = [1, 0.1, 1]\n");
  const std::string scene_path = dir.file("scene.toml", scene);
  const std::string pack_path = (dir.path() / "data/pack.csv").string();
  auto error = [&] {
    try {
      parse_scene_file(scene_path);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("parsed");
  };
  const std::string outside = error(); // y = 0.25 > 0.1: line 5, column 19
  EXPECT_NE(outside.find("pack particle 1: centre (0.5, 0.25, 0.02) m lies outside the domain"),
            std::string::npos)
      << outside;
  EXPECT_NE(outside.find("(pack file " + pack_path + ":5:19)"), std::string::npos) << outside;
  dir.file("data/pack.csv", head + "1,,glass,0.01,0.319,0,0.02,0,0,0,0,0,0\n");
  const std::string overlap = error(); // 0.001 m, 10% of r: beyond the scene's 1%
  EXPECT_NE(overlap.find("pack particle 1 overlaps pack particle 0 by "), std::string::npos)
      << overlap;
  EXPECT_NE(overlap.find("(pack file " + pack_path + ":5:15)"), std::string::npos) << overlap;
  dir.file("data/pack.csv", head + "1,,glass,0.01,0.31995,0,0.02,0,0,0,0,0,0\n");
  EXPECT_EQ(error(), "parsed"); // 5e-5 m = 0.5% of r: within the limit
  EXPECT_TRUE(parse_scene_file(scene_path).warnings.empty());
  // Implausible radii are a warning at the first one's field, with the count of the others.
  dir.file("data/pack.csv", "# rolldem pack v1\n# particles 2\n"
                            "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz\n"
                            "0,,glass,5e-8,0.3,0,0.02,0,0,0,0,0,0\n"
                            "1,,glass,5e-8,0.5,0,0.02,0,0,0,0,0,0\n");
  const Scene tiny = parse_scene_file(scene_path);
  ASSERT_EQ(tiny.warnings.size(), 1u);
  EXPECT_EQ(tiny.warnings[0], pack_path +
                                  ":4:10: pack particle 0 radius: 5e-08 m is outside the plausible "
                                  "radii [1e-07, 10] m (and 1 more in this pack); is it in m?");
}

// read_pack parses with std::strtod: std::stod would throw std::out_of_range for subnormal
// numbers, so a pack holding e.g. a velocity of 1e-310 that write_pack wrote would not load.
TEST(ScenePack, SubnormalValuesRoundTrip) {
  const TempDir dir;
  Pack pack;
  pack.particles = awkward_particles();
  pack.particles[0].velocity[2] = 5e-324;
  const std::string path = (dir.path() / "pack.csv").string();
  write_pack(path, pack);
  const Pack back = read_pack(path);
  ASSERT_EQ(back.particles.size(), pack.particles.size());
  EXPECT_TRUE(bitwise_equal(back.particles[0].velocity[2], 5e-324));
}

TEST(PackJitter, ReproducibleFromTheSeedBoundedAndValid) {
  std::vector<Particle> pack;
  for (int i = 0; i < 50; ++i) {
    Particle p;
    p.radius = 1e-3;
    p.position = {2.1e-3 * (i % 5), 2.1e-3 * ((i / 5) % 5), 2.1e-3 * (i / 25)};
    p.material = "glass";
    pack.push_back(p);
  }
  const double a = 1e-9;
  const auto one = rolldem::scene::jittered(pack, a, 3, 0.1);
  const auto again = rolldem::scene::jittered(pack, a, 3, 0.1);
  const auto other = rolldem::scene::jittered(pack, a, 4, 0.1);
  ASSERT_EQ(one.size(), pack.size());
  bool differs = false, moved = false;
  for (size_t i = 0; i < pack.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(one[i].position[k], again[i].position[k]); // the same seed: the same bits
      differs |= one[i].position[k] != other[i].position[k];
      const double d = one[i].position[k] - pack[i].position[k];
      moved |= d != 0;
      EXPECT_LE(std::fabs(d), a * (1 + 1e-6)); // within the amplitude (and rounding of x)
      EXPECT_EQ(one[i].radius, pack[i].radius);
    }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(differs);
  // Two spheres already overlapping by 5 % of r: beyond a 1 % limit, refused; within 10 %, kept.
  std::vector<Particle> two(2, pack[0]);
  two[1].position = {1.95e-3, 0, 0};
  EXPECT_THROW(rolldem::scene::jittered(two, a, 1, 0.01), SceneError);
  EXPECT_NO_THROW(rolldem::scene::jittered(two, a, 1, 0.1));
  EXPECT_THROW(rolldem::scene::jittered(pack, -1e-9, 1, 0.1), SceneError);
  EXPECT_THROW(rolldem::scene::jittered(pack, std::nan(""), 1, 0.1), SceneError);
}

TEST(SceneParse, ParallelRebalanceAbove) {
  EXPECT_EQ(parse_scene_string(kMinimal, "m.toml").parallel.rebalance_above, 0); // off
  EXPECT_EQ(
      parse_scene_string(std::string(kMinimal) + "[parallel]\nrebalance_above = 0.1\n", "p.toml")
          .parallel.rebalance_above,
      0.1);
  try {
    parse_scene_string(std::string(kMinimal) + "[parallel]\nrebalance_above = -0.1\n", "p.toml");
    ADD_FAILURE() << "a negative rebalance_above was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("parallel.rebalance_above"), std::string::npos)
        << e.what();
  }
}

TEST(SceneParse, ParallelRanksGrid) {
  const Scene good = parse_scene_file(kScenes + "/good.toml");
  ASSERT_TRUE(good.parallel.ranks_grid);
  EXPECT_EQ(*good.parallel.ranks_grid, (std::array<int, 3>{2, 1, 1}));
  EXPECT_FALSE(parse_scene_string(kMinimal, "m.toml").parallel.ranks_grid);
  EXPECT_FALSE(parse_scene_string(std::string(kMinimal) + "[parallel]\n", "m.toml")
                   .parallel.ranks_grid); // an empty table: the grid is chosen at run time
  const Scene s =
      parse_scene_string(std::string(kMinimal) + "[parallel]\nranks_grid = [2, 3, 1]\n", "p.toml");
  ASSERT_TRUE(s.parallel.ranks_grid);
  EXPECT_EQ(*s.parallel.ranks_grid, (std::array<int, 3>{2, 3, 1}));
  // Where the decomposition's messages point (it checks the grid against the rank count).
  EXPECT_EQ(s.parallel.ranks_grid_where, "p.toml:16:14: parallel.ranks_grid");
  // The [quick] overlay may change it.
  const std::string quick = std::string(kMinimal) +
                            "[parallel]\nranks_grid = [2, 3, 1]\n[quick.parallel]\n" +
                            "ranks_grid = [1, 1, 4]\n";
  EXPECT_EQ(*parse_scene_string(quick, "q.toml").parallel.ranks_grid,
            (std::array<int, 3>{2, 3, 1}));
  EXPECT_EQ(*parse_scene_string(quick, "q.toml", true).parallel.ranks_grid,
            (std::array<int, 3>{1, 1, 4}));
}

TEST(SceneParse, PeriodicAxesNeedTheDomainAndAllowParallelWalls) {
  std::string text = kMinimal;
  text.replace(text.find("duration = 2.0"), 14,
               "duration = 2.0\ndomain_min = [-0.1, -0.1, 0]\ndomain_max = [0.1, 0.1, 1]\n"
               "periodic = [\"y\", \"x\"]");
  text += "[[walls]]\nname = \"floor\"\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
          "material = \"glass\"\n";
  const Scene s = parse_scene_string(text, "p.toml");
  EXPECT_TRUE(s.simulation.periodic[0]);
  EXPECT_TRUE(s.simulation.periodic[1]);
  EXPECT_FALSE(s.simulation.periodic[2]);
  EXPECT_TRUE(s.simulation.any_periodic());
  EXPECT_EQ(s.simulation.periodic_where, "p.toml:6:12: simulation.periodic");
  const Scene plain = parse_scene_string(kMinimal, "m.toml");
  EXPECT_FALSE(plain.simulation.any_periodic());
}
