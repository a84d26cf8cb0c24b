// The [profiles] section (scene/read_profiles.cpp, docs/scene-file.md "Profiles"): its values and
// defaults from the domain box, and every refusal at its key's line and column.
#include "scene/scene.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace rolldem::scene;

namespace {

// Lines 1-16; [profiles] (if any) follows from line 17 on.
const std::string kBase = R"([simulation]
duration = 0.1
domain_min = [0.0, 0.0, 0.0]
domain_max = [0.2, 0.1, 0.5]
periodic = ["x"]
[[materials]]
name = "glass"
density = 2500
youngs_modulus = 3e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30
[[particles]]
radius = 0.01
position = [0.1, 0.05, 0.02]
material = "glass"
)";

// The same without the domain box (lines 1-13).
const std::string kNoBox = R"([simulation]
duration = 0.1
[[materials]]
name = "glass"
density = 2500
youngs_modulus = 3e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30
[[particles]]
radius = 0.01
position = [0.1, 0.05, 0.02]
material = "glass"
)";

std::string error_of(const std::string& text) {
  try {
    parse_scene_string(text, "t.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(ProfilesSection, AbsentMeansOff) {
  EXPECT_FALSE(parse_scene_string(kBase, "t.toml").profiles.enabled);
}

TEST(ProfilesSection, DefaultsComeFromTheDomainBox) {
  const Scene s = parse_scene_string(kBase + "[profiles]\naxis = \"z\"\nbins = 10\n", "t.toml");
  ASSERT_TRUE(s.profiles.enabled);
  EXPECT_EQ(s.profiles.axis, 2);
  EXPECT_EQ(s.profiles.bins, 10);
  ASSERT_TRUE(s.profiles.lo && s.profiles.hi);
  EXPECT_DOUBLE_EQ(*s.profiles.lo, 0.0);
  EXPECT_DOUBLE_EQ(*s.profiles.hi, 0.5);
  EXPECT_DOUBLE_EQ(s.profiles.cross_section, 0.2 * 0.1);
  // Along y: the cross-section is z by x.
  const Scene y =
      parse_scene_string(kBase + "[profiles]\naxis = \"y\"\nbins = 4\nlo = 0.02\n", "t.toml");
  EXPECT_EQ(y.profiles.axis, 1);
  EXPECT_DOUBLE_EQ(*y.profiles.lo, 0.02);
  EXPECT_DOUBLE_EQ(*y.profiles.hi, 0.1);
  EXPECT_DOUBLE_EQ(y.profiles.cross_section, 0.5 * 0.2);
}

TEST(ProfilesSection, WithoutABoxTheCrossSectionIsGivenAndTheRangeLeftToTheRun) {
  const Scene s = parse_scene_string(
      kNoBox + "[profiles]\naxis = \"x\"\nbins = 3\ncross_section = 0.01\n", "t.toml");
  EXPECT_EQ(s.profiles.axis, 0);
  EXPECT_FALSE(s.profiles.lo.has_value());
  EXPECT_FALSE(s.profiles.hi.has_value());
  EXPECT_DOUBLE_EQ(s.profiles.cross_section, 0.01);
}

TEST(ProfilesSection, RefusalsNameTheKeyLineAndColumn) {
  // No box and no cross_section: at the section's header (line 14).
  EXPECT_EQ(error_of(kNoBox + "[profiles]\naxis = \"z\"\nbins = 3\n"),
            "t.toml:14:1: profiles: the bins' volume needs the cross-section across the axis: set "
            "simulation.domain_min and domain_max, or profiles.cross_section [m^2]");
  const std::string e1 = error_of(kBase + "[profiles]\naxis = \"w\"\nbins = 3\n");
  EXPECT_NE(e1.find("t.toml:18:8: profiles.axis:"), std::string::npos) << e1;
  const std::string e2 = error_of(kBase + "[profiles]\naxis = \"z\"\nbins = 0\n");
  EXPECT_NE(e2.find("t.toml:19:8: profiles.bins:"), std::string::npos) << e2;
  const std::string e3 =
      error_of(kBase + "[profiles]\naxis = \"z\"\nbins = 2\nlo = 0.3\nhi = 0.1\n");
  EXPECT_NE(e3.find("t.toml:21:6: profiles.hi: profiles.hi (0.1 m) must be > profiles.lo (0.3 m)"),
            std::string::npos)
      << e3;
  // lo given above the box's top: hi defaults to the box's.
  const std::string e4 = error_of(kBase + "[profiles]\naxis = \"z\"\nbins = 2\nlo = 0.6\n");
  EXPECT_NE(e4.find("t.toml:20:6: profiles.lo:"), std::string::npos) << e4;
  // Along the periodic x the bins stay within the box.
  const std::string e5 = error_of(kBase + "[profiles]\naxis = \"x\"\nbins = 2\nhi = 0.3\n");
  EXPECT_NE(e5.find("t.toml:20:6: profiles.hi: is above simulation.domain_max along the periodic "
                    "axis x (0.2 m)"),
            std::string::npos)
      << e5;
  const std::string e6 =
      error_of(kBase + "[profiles]\naxis = \"z\"\nbins = 2\ncross_section = -1\n");
  EXPECT_NE(e6.find("t.toml:20:17: profiles.cross_section:"), std::string::npos) << e6;
  const std::string e7 = error_of(kBase + "[profiles]\naxis = \"z\"\nbin = 2\n");
  EXPECT_NE(e7.find("t.toml:19:1: profiles.bin:"), std::string::npos) << e7;
  EXPECT_NE(e7.find("did you mean \"bins\""), std::string::npos) << e7;
}
