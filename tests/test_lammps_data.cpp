// LAMMPS data files into rolldem particles (scene/lammps_data.hpp), and packs with periodic image
// counters (scene/pack_io.hpp): a hand-written sphere file read to the exact numbers, every
// refusal naming its file and line, the scene snippet, and the pack's optional ix,iy,iz columns
// (written only when needed, read back exactly; the 13-column pack unchanged).
#include "scene/checksum.hpp"
#include "scene/lammps_data.hpp"
#include "scene/pack_io.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace rolldem::scene;

namespace {

// Four spheres of two types, listed out of id order, with image flags and velocities, and the
// sections a write_data file of a granular run has besides (Pair Coeffs is skipped).
const std::string kData =
    R"(LAMMPS data file via write_data, version 2 Aug 2023, timestep = 1000, units = si

4 atoms
2 atom types

0 0.01 xlo xhi
-0.005 0.005 ylo yhi
0 0.02 zlo zhi

PairIJ Coeffs # granular

1 1 hertz/material 1e8 0.3 0.3 tangential linear_history 1 0 0.5
1 2 hertz/material 1e8 0.3 0.3 tangential linear_history 1 0 0.5
2 2 hertz/material 1e8 0.3 0.3 tangential linear_history 1 0 0.5

Atoms # sphere

3 2 0.002 7800 0.005 0 0.004 0 0 0
1 1 0.001 2500 0.001 0.002 0.0005 1 0 0
2 1 0.001 2500 0.003 -0.002 0.0005 0 -1 0
4 2 0.002 7800 0.008 0.001 0.01 -2 0 3

Velocities

1 0.1 0 0 0 0 5
2 0 -0.25 0 1.5 0 0
3 0 0 -1e-3 0 0 0
4 1 2 3 4 5 6
)";

// kData with line `n` (from 1) replaced by `text` (several lines, or none).
std::string with_line(int n, const std::string& text, const std::string& base = kData) {
  std::string out;
  std::size_t at = 0;
  for (int k = 1; at <= base.size(); ++k) {
    std::size_t end = base.find('\n', at);
    if (end == std::string::npos)
      end = base.size();
    if (k == n)
      out += text.empty() ? "" : text + "\n";
    else if (end > at || end < base.size())
      out += base.substr(at, end - at) + "\n";
    at = end + 1;
  }
  return out;
}

// The SceneError of parsing `text` as "t.data", or "parsed".
std::string error_of(const std::string& text, const LammpsImportOptions& options = {}) {
  try {
    parse_lammps_data(text, "t.data", options);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "parsed";
}

class TempDir {
public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "rolldem_test_lammps_XXXXXX").string();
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
  std::string file(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

TEST(LammpsData, ReadsASphereFileToTheExactNumbers) {
  const LammpsData d = parse_lammps_data(kData, "t.data");
  EXPECT_EQ(d.units, "si");
  EXPECT_EQ(d.atom_style, "sphere");
  EXPECT_TRUE(d.image_flags);
  EXPECT_TRUE(d.velocities);
  EXPECT_EQ(d.box_lo, (Vec3d{0, -0.005, 0}));
  EXPECT_EQ(d.box_hi, (Vec3d{0.01, 0.005, 0.02}));
  // Periodic where an image flag is non-zero: x (atoms 1, 4), y (atom 2), z (atom 4).
  EXPECT_EQ(d.periodic, (std::array<bool, 3>{true, true, true}));
  ASSERT_EQ(d.particles.size(), 4u);
  EXPECT_EQ(d.ids, (std::vector<long long>{1, 2, 3, 4})); // sorted by atom-ID
  EXPECT_EQ(d.lines, (std::vector<int>{19, 20, 18, 21}));
  const Particle& p1 = d.particles[0];
  EXPECT_EQ(p1.material, "type1");
  EXPECT_EQ(p1.radius, 0.001 / 2);
  EXPECT_EQ(p1.position, (Vec3d{0.001, 0.002, 0.0005}));
  EXPECT_EQ(p1.velocity, (Vec3d{0.1, 0, 0}));
  EXPECT_EQ(p1.angular_velocity, (Vec3d{0, 0, 5}));
  EXPECT_EQ(p1.image, (std::array<int, 3>{1, 0, 0}));
  EXPECT_EQ(d.particles[1].velocity, (Vec3d{0, -0.25, 0}));
  EXPECT_EQ(d.particles[1].angular_velocity, (Vec3d{1.5, 0, 0}));
  EXPECT_EQ(d.particles[1].image, (std::array<int, 3>{0, -1, 0}));
  EXPECT_EQ(d.particles[2].material, "type2");
  EXPECT_EQ(d.particles[2].radius, 0.002 / 2);
  EXPECT_EQ(d.particles[2].velocity, (Vec3d{0, 0, -1e-3}));
  const Particle& p4 = d.particles[3];
  EXPECT_EQ(p4.position, (Vec3d{0.008, 0.001, 0.01}));
  EXPECT_EQ(p4.velocity, (Vec3d{1, 2, 3}));
  EXPECT_EQ(p4.angular_velocity, (Vec3d{4, 5, 6}));
  EXPECT_EQ(p4.image, (std::array<int, 3>{-2, 0, 3}));
  ASSERT_EQ(d.types.size(), 2u);
  EXPECT_EQ(d.types[0].density, 2500);
  EXPECT_EQ(d.types[0].atoms, 2u);
  EXPECT_EQ(d.types[0].first_line, 19);
  EXPECT_EQ(d.types[1].density, 7800);
  EXPECT_EQ(d.types[1].material, "type2");
  ASSERT_EQ(d.skipped.size(), 1u);
  EXPECT_EQ(d.skipped[0], "t.data:10: section 'PairIJ Coeffs' skipped: the contact law comes "
                          "from the scene's [[materials]]");
}

TEST(LammpsData, OptionsScaleNameAndMakePeriodic) {
  LammpsImportOptions o;
  o.scale = 0.5;
  o.scale_given = true;
  o.density_scale = 1000;
  o.material_names = {"glass", "steel"};
  o.periodic = std::array<bool, 3>{true, true, true};
  const LammpsData d = parse_lammps_data(kData, "t.data", o);
  EXPECT_EQ(d.box_hi, (Vec3d{0.01 * 0.5, 0.005 * 0.5, 0.02 * 0.5}));
  EXPECT_EQ(d.particles[3].radius, 0.002 / 2 * 0.5);
  EXPECT_EQ(d.particles[3].position, (Vec3d{0.008 * 0.5, 0.001 * 0.5, 0.01 * 0.5}));
  EXPECT_EQ(d.particles[3].velocity, (Vec3d{0.5, 1, 1.5}));        // lengths per time
  EXPECT_EQ(d.particles[3].angular_velocity, (Vec3d{4, 5, 6}));    // rad per time: unchanged
  EXPECT_EQ(d.particles[3].image, (std::array<int, 3>{-2, 0, 3})); // counts: unchanged
  EXPECT_EQ(d.particles[0].material, "glass");
  EXPECT_EQ(d.particles[3].material, "steel");
  EXPECT_EQ(d.types[1].density, 7800.0 * 1000);
  EXPECT_TRUE(d.periodic_given);

  // Without image flags and without velocities: all zero, nothing periodic.
  std::string plain = kData.substr(0, kData.find("Velocities"));
  for (const char* row : {" 0 0 0\n", " 1 0 0\n", " 0 -1 0\n", " -2 0 3\n"})
    plain.replace(plain.find(row), std::string(row).size(), "\n");
  const LammpsData q = parse_lammps_data(plain, "t.data");
  EXPECT_FALSE(q.image_flags);
  EXPECT_FALSE(q.velocities);
  EXPECT_EQ(q.periodic, (std::array<bool, 3>{false, false, false}));
  EXPECT_EQ(q.particles[3].image, (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(q.particles[3].velocity, (Vec3d{0, 0, 0}));

  // Type labels name the materials, and Atoms lines may use them; granular is sphere's columns.
  std::string labelled = with_line(16, "Atom Type Labels\n\n1 glass\n2 steel\n\nAtoms # granular");
  labelled.replace(labelled.find("\n3 2 "), 5, "\n3 steel ");
  const LammpsData l = parse_lammps_data(labelled, "t.data");
  EXPECT_EQ(l.atom_style, "granular");
  EXPECT_EQ(l.particles[2].material, "steel");
  EXPECT_EQ(l.particles[0].material, "glass");

  // A zero-tilt "triclinic" box is the orthogonal box.
  EXPECT_EQ(error_of(with_line(8, "0 0.02 zlo zhi\n0 0 0 xy xz yz")), "parsed");
}

TEST(LammpsData, SnippetGivesTheDomainMaterialsAndPack) {
  const LammpsData d = parse_lammps_data(kData, "t.data");
  const std::string s = lammps_scene_snippet(d, "pack.csv");
  EXPECT_NE(s.find("[simulation]\ndomain_min = [0, -0.005, 0]\ndomain_max = [0.01, 0.005, 0.02]\n"
                   "periodic = [\"x\", \"y\", \"z\"]"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("[[materials]]\nname = \"type1\" # LAMMPS atom type 1, 2 atoms\n"
                   "density = 2500\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("name = \"type2\" # LAMMPS atom type 2, 2 atoms\ndensity = 7800\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("[pack]\nfile = \"pack.csv\""), std::string::npos) << s;
}

// Every refusal: "t.data:<line>: what".
TEST(LammpsData, EachRefusalNamesFileAndLine) {
  struct Case {
    std::string text;
    std::string expect; // the whole message after "t.data:"
  };
  const std::string atoms = "Atoms # sphere";
  const std::vector<Case> cases = {
      // Header.
      {with_line(8, "0 0.02 zlo zhi\n0.001 0 0 xy xz yz"),
       "9: a triclinic box (tilt factors xy xz yz = 0.001 0 0) is not supported: rolldem's "
       "domain is an axis-aligned box"},
      {with_line(8, "1 0 0 avec"),
       "8: a general triclinic box (avec) is not supported: rolldem's domain is an axis-aligned "
       "box"},
      {with_line(4, "2 atom types\n3 bonds"),
       "5: 3 bonds: bonds are not supported (rolldem's particles are unbonded spheres)"},
      {with_line(4, "2 atom types\n1 velocity units"),
       "5: unknown header keyword 'velocity units'"},
      {with_line(6, "0 abc xlo xhi"), "6: unknown header keyword 'abc xlo xhi'"},
      {with_line(6, "0 0.01x xlo xhi"), "6: xhi: '0.01x' is not a number"},
      {with_line(6, "0.01 0 xlo xhi"), "6: xlo xhi: 0.01 0 is not a box (lo must be < hi)"},
      {with_line(6, "0 xlo xhi"), "6: 'xlo xhi' takes 2 values, the line has 1"},
      {with_line(3, "4.5 atoms"), "3: atoms: '4.5' is not a whole number"},
      {with_line(4, "2 atom types\n5 atoms"), "5: header keyword 'atoms' repeats line 3"},
      {with_line(7, ""), "15: the header has no 'ylo yhi' line (the box)"},
      {with_line(1, "LAMMPS data file via write_data, version 2 Aug 2023, units = cgs"),
       "1: the title line says units = cgs and rolldem's units are SI (m, s, kg): give --scale, "
       "the length of the file's distance unit in m (e.g. --scale 0.01 for cgs, --scale 1 to "
       "take the numbers as they are), and --density-scale for its densities (1000 for "
       "g/cm^3)"},
      // Sections.
      {with_line(16, "Bonds\n\n1 1 1 2\n\n" + atoms), "16: section 'Bonds' is not supported "
                                                      "(rolldem's spheres are not bonded)"},
      {with_line(16, "Ellipsoids\n\n1 1 1 1 1 0 0 0\n\n" + atoms),
       "16: section 'Ellipsoids' is not supported (rolldem's particles are spheres)"},
      {with_line(16, "Bond Coeffs # harmonic\n\n1 1 1\n\n" + atoms),
       "16: section 'Bond Coeffs' is not supported (rolldem has no bonded force field)"},
      {with_line(16, "Fix rigid\n\n1\n\n" + atoms),
       "16: section 'Fix rigid' is not supported (not a LAMMPS data file section rolldem reads "
       "(Atoms, Velocities, Atom Type Labels; skipped: Masses, Pair Coeffs, PairIJ Coeffs, type "
       "labels of bonds and their kin))"},
      {with_line(22, "\nAtoms # sphere\n\n5 1 0.001 2500 0 0 0 0 0 0\n"),
       "23: section 'Atoms' repeats line 16"},
      // The atom style.
      {with_line(16, "Atoms"),
       "16: the Atoms section does not say its atom style (write_data writes 'Atoms # sphere'): "
       "give --atom-style sphere if its lines are 'atom-ID atom-type diameter density x y z "
       "[ix iy iz]'"},
      {with_line(16, "Atoms # ellipsoid"),
       "16: atom style 'ellipsoid' is not supported (only sphere and granular: 'atom-ID "
       "atom-type diameter density x y z [ix iy iz]')"},
      {with_line(16, "Atoms # hybrid sphere bond"),
       "16: atom style 'hybrid' is not supported (only sphere and granular: 'atom-ID atom-type "
       "diameter density x y z [ix iy iz]')"},
      // Atoms lines.
      {with_line(19, "1 1 0.001 2500 0.001 0.002 0.0005 1 0"),
       "19: an Atoms line of atom style sphere has 7 columns (atom-ID atom-type diameter density "
       "x y z) or 10 (and ix iy iz), this one has 9"},
      {with_line(19, "1 1 0.001 2500 0.001 0.002 0.0005"),
       "19: image flags (ix iy iz) on some Atoms lines only: this one has none, line 18 has "
       "them"},
      {with_line(19, "3 1 0.001 2500 0.001 0.002 0.0005 1 0 0"),
       "19: atom-ID 3 repeats the atom of line 18"},
      {with_line(19, "0 1 0.001 2500 0.001 0.002 0.0005 1 0 0"), "19: atom-ID 0 is not >= 1"},
      {with_line(19, "1 3 0.001 2500 0.001 0.002 0.0005 1 0 0"),
       "19: atom type 3 is not in 1..2 (line 4: 2 atom types)"},
      {with_line(19, "1 glass 0.001 2500 0.001 0.002 0.0005 1 0 0"),
       "19: atom type 'glass' is not a label of the Atom Type Labels section (the file has none "
       "before Atoms)"},
      {with_line(19, "1 1 0 2500 0.001 0.002 0.0005 1 0 0"),
       "19: diameter 0 is not > 0 (a point particle: rolldem has only spheres)"},
      {with_line(19, "1 1 -0.001 2500 0.001 0.002 0.0005 1 0 0"), "19: diameter -0.001 is not > 0"},
      {with_line(19, "1 1 0.001 0 0.001 0.002 0.0005 1 0 0"), "19: density 0 is not > 0"},
      {with_line(19, "1 1 0.001 -2500 0.001 0.002 0.0005 1 0 0"), "19: density -2500 is not > 0"},
      {with_line(19, "1 1 0.001 2500 0.001 abc 0.0005 1 0 0"), "19: y: 'abc' is not a number"},
      {with_line(19, "1 1 0.001 2500 0.001 nan 0.0005 1 0 0"), "19: y: nan is not a finite number"},
      {with_line(19, "1 1 0.001 2500 0.001 0.002 0.0005 1.5 0 0"),
       "19: ix: '1.5' is not a whole number"},
      {with_line(20, "2 1 0.001 2600 0.003 -0.002 0.0005 0 -1 0"),
       "20: atom type 1 has density 2600 here and 2500 at line 19: rolldem's density is per "
       "material, and each atom type becomes one material (give atoms of another density a type "
       "of their own)"},
      {with_line(21, ""), "16: the Atoms section has 3 lines, the header says 4 atoms (line 3)"},
      {with_line(21, "4 2 0.002 7800 0.008 0.001 0.01 -2 0 3\n5 2 0.002 7800 0 0 0 0 0 0"),
       "22: more Atoms lines than the 4 atoms of the header (line 3)"},
      // Velocities.
      {with_line(28, "5 1 2 3 4 5 6"),
       "28: velocity of atom-ID 5, which the Atoms section (line 16) does not have"},
      {with_line(28, "1 1 2 3 4 5 6"), "28: atom-ID 1 has a velocity already (line 25)"},
      {with_line(28, ""),
       "23: atom-ID 4 (line 21) has no line in the Velocities section (LAMMPS needs one per "
       "atom)"},
      {with_line(28, "4 1 2 3 4 5"),
       "28: a Velocities line of atom style sphere has 7 columns (atom-ID vx vy vz wx wy wz), "
       "this one has 6"},
      {with_line(28, "4 1 2 3 4 5 x6"), "28: wz: 'x6' is not a number"},
      {with_line(16, "Velocities\n\n1 0 0 0 0 0 0\n\n" + atoms),
       "16: the Velocities section comes before the Atoms section (LAMMPS reads it after)"},
      // No atoms.
      {with_line(3, "0 atoms").substr(0, kData.find("Atoms #") - 1), "3: the file has no atoms"},
  };
  for (const Case& c : cases)
    EXPECT_EQ(error_of(c.text), "t.data:" + c.expect) << c.text;

  // The options' refusals.
  LammpsImportOptions names;
  names.material_names = {"glass"};
  EXPECT_EQ(error_of(kData, names),
            "t.data:4: --material-names gives 1 names and the file has 2 atom types");
  names.material_names = {"glass", "glass"};
  EXPECT_EQ(error_of(kData, names), "t.data:4: atom types 1 and 2 would both be material 'glass'");
  names.material_names = {"glass", "st eel"};
  EXPECT_EQ(error_of(kData, names), "t.data:4: material name 'st eel' of atom type 2 must be "
                                    "non-empty without commas, quotes, blanks or '#'");
  LammpsImportOptions xy;
  xy.periodic = std::array<bool, 3>{true, true, false};
  EXPECT_EQ(error_of(kData, xy),
            "t.data:21: image flag iz = 3 along z, which --periodic does not make periodic");
  LammpsImportOptions style;
  style.atom_style = "sphere";
  EXPECT_EQ(error_of(with_line(16, "Atoms"), style), "parsed"); // --atom-style fills the gap
  EXPECT_EQ(error_of(with_line(16, "Atoms # charge"), style),
            "t.data:16: the Atoms section says atom style 'charge' and --atom-style says "
            "'sphere'");
  LammpsImportOptions cgs;
  cgs.scale = 0.01;
  cgs.scale_given = true;
  EXPECT_EQ(error_of(with_line(1, "LAMMPS data file via write_data, units = cgs"), cgs), "parsed");

  // A file that is not there.
  try {
    read_lammps_data("/nonexistent/t.data");
    ADD_FAILURE() << "read";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/t.data: cannot open LAMMPS data file");
  }
}

TEST(LammpsData, ReadsAFileAndItsPackRoundTrips) {
  const TempDir dir;
  const LammpsData d = read_lammps_data(dir.file("spheres.data", kData));
  Pack pack;
  pack.scene_name = "lammps:spheres.data";
  pack.particles = d.particles;
  write_pack(dir.path("pack.csv"), pack);
  const std::string text = slurp(dir.path("pack.csv"));
  EXPECT_NE(text.find("\nid,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n3,,type2,0.001,0.0080000000000000002,0.001,0.01,1,2,3,4,5,6,-2,0,3\n"),
            std::string::npos)
      << text;
  const Pack back = read_pack(dir.path("pack.csv"));
  ASSERT_EQ(back.particles.size(), d.particles.size());
  for (std::size_t k = 0; k < d.particles.size(); ++k) {
    const Particle &a = d.particles[k], &b = back.particles[k];
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.velocity, b.velocity);
    EXPECT_EQ(a.angular_velocity, b.angular_velocity);
    EXPECT_EQ(a.image, b.image);
  }
  EXPECT_EQ(back.rows.at(3).column[15], 66); // iz of row 3
}

// Without a non-zero image counter the pack is the 13-column pack, byte for byte.
TEST(PackImages, AllZeroImagesWriteTheOldFormat) {
  const TempDir dir;
  Pack pack;
  pack.scene_name = "s";
  pack.time = 0.5;
  Particle p;
  p.material = "glass";
  p.radius = 0.5;
  p.position = {1, 2, 3};
  p.velocity = {0.25, 0, 0};
  pack.particles = {p, p};
  pack.particles[1].name = "top";
  write_pack(dir.path("old.csv"), pack);
  const std::string body = "# rolldem pack v1\n# scene s\n# time 0.5\n# particles 2\n"
                           "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz\n"
                           "0,,glass,0.5,1,2,3,0.25,0,0,0,0,0\n"
                           "1,top,glass,0.5,1,2,3,0.25,0,0,0,0,0\n";
  EXPECT_EQ(slurp(dir.path("old.csv")), body + "# checksum rolldem-hash64 " +
                                            rolldem::Hash64::to_hex(rolldem::hash64(body)) + "\n");
  EXPECT_EQ(read_pack(dir.path("old.csv")).particles[1].image, (std::array<int, 3>{0, 0, 0}));

  // One non-zero counter: all rows get the three columns.
  pack.particles[1].image = {0, 0, -1};
  write_pack(dir.path("new.csv"), pack);
  const std::string body2 = "# rolldem pack v1\n# scene s\n# time 0.5\n# particles 2\n"
                            "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz\n"
                            "0,,glass,0.5,1,2,3,0.25,0,0,0,0,0,0,0,0\n"
                            "1,top,glass,0.5,1,2,3,0.25,0,0,0,0,0,0,0,-1\n";
  EXPECT_EQ(slurp(dir.path("new.csv")), body2 + "# checksum rolldem-hash64 " +
                                            rolldem::Hash64::to_hex(rolldem::hash64(body2)) + "\n");
  EXPECT_EQ(read_pack(dir.path("new.csv")).particles[1].image, (std::array<int, 3>{0, 0, -1}));
}

TEST(PackImages, RefusalsNameFileLineAndColumn) {
  const TempDir dir;
  const std::string head = "# rolldem pack v1\n# particles 1\n"
                           "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz\n";
  auto refusal = [&](const std::string& row) {
    const std::string path = dir.file("p.csv", head + row);
    try {
      read_pack(path);
    } catch (const SceneError& e) {
      return std::string(e.what()).substr(path.size());
    }
    return std::string("loaded");
  };
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0,1,-2,3\n"), "loaded");
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0,1,0.5,3\n"),
            ":4:35: iy: \"0.5\" is not a whole number (an image counter)");
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0,1,0,99999999999\n"),
            ":4:37: iz: \"99999999999\" is not a whole number (an image counter)");
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0,1,0,\n"),
            ":4:37: iz: \"\" is not a whole number (an image counter)");
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0\n"), ":4:32: expected 16 columns, got 13");
  EXPECT_EQ(refusal("0,,glass,0.01,0,0,0,0,0,0,0,0,0,1,2,3,4\n"),
            ":4:39: expected 16 columns, got 17");
}

// A scene's [pack] carries the counters into its particles.
TEST(PackImages, ASceneLoadsThem) {
  const TempDir dir;
  Pack pack;
  pack.particles = parse_lammps_data(kData, "t.data").particles;
  for (auto& p : pack.particles)
    p.material = "glass";
  write_pack(dir.path("pack.csv"), pack);
  const std::string scene = dir.file("scene.toml", R"([simulation]
duration = 1.0
[[materials]]
name = "glass"
density = 2500
youngs_modulus = 3e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30
[pack]
file = "pack.csv"
)");
  const Scene s = parse_scene_file(scene);
  ASSERT_EQ(s.particles.size(), 4u);
  EXPECT_EQ(s.particles[0].image, (std::array<int, 3>{1, 0, 0}));
  EXPECT_EQ(s.particles[1].image, (std::array<int, 3>{0, -1, 0}));
  EXPECT_EQ(s.particles[3].image, (std::array<int, 3>{-2, 0, 3}));
}
