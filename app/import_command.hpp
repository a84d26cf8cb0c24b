// `rolldem import lammps-data FILE --out PACK [--atom-style S] [--material-names a,b,..]
// [--scale L] [--density-scale R] [--periodic x,y,z]`: a LAMMPS data file (scene/lammps_data.hpp)
// into a rolldem pack, and on stdout the scene TOML that loads it (docs/running.md, "Importing a
// LAMMPS data file").
#pragma once
#include <string>
#include <vector>

namespace rolldem {

struct ImportLammpsCommand {
  std::string file; // the data file
  std::string out;  // the pack to write
  std::string atom_style;
  std::vector<std::string> material_names;
  double scale = 1;
  bool scale_given = false;
  double density_scale = 1;
  std::vector<std::string> periodic; // "x", "y", "z"; empty: from the image flags
};

// Writes the pack only when the whole file was read; throws scene::SceneError (exit status 2)
// for a bad file or options, with "<file>:<line>: what". Returns 0.
int run_import_lammps_command(const ImportLammpsCommand& command);

} // namespace rolldem
