// LAMMPS data files (as LAMMPS's write_data writes them) of atom_style sphere or granular, read
// into rolldem particles for `rolldem import lammps-data` (app/import_command.hpp; the rules:
// docs/running.md, "Importing a LAMMPS data file"). Plain host code, no Kokkos, no TOML.
//
// What is read: the header's atom count, atom types and orthogonal box; the Atoms section
// (atom-ID atom-type diameter density x y z [ix iy iz]), the Velocities section (atom-ID vx vy vz
// wx wy wz) and the Atom Type Labels section. Masses, Pair Coeffs, PairIJ Coeffs and the bond,
// angle, dihedral and improper type labels are skipped (they say nothing rolldem's particles
// carry; LAMMPS's sphere style itself has no per-type mass). Everything else that describes what
// rolldem cannot represent (bonds and their kin, ellipsoids, lines, triangles, bodies, a tilted
// box, the force-field coefficients of bonds) is refused, as is any damaged line. Every refusal
// is a SceneError "<file>:<line>: what".
#pragma once
#include "scene.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rolldem::scene {

struct LammpsImportOptions {
  // "sphere" or "granular" (the same columns); empty: the style the "Atoms # style" comment
  // names, which must then be there.
  std::string atom_style;
  // Material name of atom type t = material_names[t - 1]; empty: the Atom Type Labels' labels,
  // else "type<t>".
  std::vector<std::string> material_names;
  // Lengths (box, positions, diameters) and velocities are multiplied by `scale` (the time unit
  // is kept, so angular velocities are unchanged); densities by `density_scale`. A file whose
  // title line names units other than SI ("units = cgs") needs scale_given.
  double scale = 1;
  bool scale_given = false;
  double density_scale = 1;
  // The periodic axes; empty: those along which some atom has a non-zero image flag. Given, a
  // non-zero image flag along another axis is refused.
  std::optional<std::array<bool, 3>> periodic;
};

struct LammpsType {
  int type = 0;         // 1 .. N
  std::string material; // its material's name
  double density = 0;   // kg/m^3 (scaled); 0 when no atom has the type
  std::size_t atoms = 0;
  int first_line = 0; // line of its first atom (0: none)
};

struct LammpsData {
  std::string path;
  std::string title; // the first line
  std::string units; // from the title's "units = X" (write_data writes it since 2022); may be empty
  std::string atom_style;         // "sphere" or "granular"
  Vec3d box_lo{}, box_hi{};       // m (scaled)
  std::array<bool, 3> periodic{}; // as options.periodic says, or from the image flags
  bool periodic_given = false;
  bool image_flags = false;         // the Atoms lines carry ix iy iz
  bool velocities = false;          // the file has a Velocities section
  std::vector<LammpsType> types;    // types[t - 1]
  std::vector<Particle> particles;  // in increasing atom-ID order; material = its type's name
  std::vector<long long> ids;       // their atom-IDs
  std::vector<int> lines;           // their lines in the Atoms section
  std::vector<std::string> skipped; // "<file>:<line>: section 'Masses' skipped: why", in order
};

// Throws SceneError "<path>:<line>: what" (path alone when the file cannot be read).
LammpsData read_lammps_data(const std::string& path, const LammpsImportOptions& options = {});
LammpsData parse_lammps_data(const std::string& text, const std::string& path,
                             const LammpsImportOptions& options = {});

// TOML for the scene that loads the imported pack: [simulation] domain_min and domain_max (the
// box) and periodic (when an axis is), one [[materials]] block per type that has atoms, with its
// density and the keys the scene must still give commented out, and [pack] file = pack_file.
std::string lammps_scene_snippet(const LammpsData& data, const std::string& pack_file);

} // namespace rolldem::scene
