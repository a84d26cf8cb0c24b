#include "import_command.hpp"

#include "scene/lammps_data.hpp"
#include "scene/pack_io.hpp"

#include <cstdio>
#include <filesystem>

namespace rolldem {

int run_import_lammps_command(const ImportLammpsCommand& command) {
  scene::LammpsImportOptions options;
  options.atom_style = command.atom_style;
  options.material_names = command.material_names;
  options.scale = command.scale;
  options.scale_given = command.scale_given;
  options.density_scale = command.density_scale;
  if (!command.periodic.empty()) {
    std::array<bool, 3> axes{false, false, false};
    for (const auto& a : command.periodic) {
      if (a != "x" && a != "y" && a != "z")
        throw scene::SceneError("--periodic: \"" + a + "\" is not an axis (x, y or z)");
      axes[a[0] - 'x'] = true;
    }
    options.periodic = axes;
  }
  const scene::LammpsData data = scene::read_lammps_data(command.file, options);
  for (const auto& note : data.skipped)
    std::fprintf(stderr, "rolldem import: %s\n", note.c_str());

  scene::Pack pack;
  pack.scene_name = "lammps:" + std::filesystem::path(command.file).filename().string();
  pack.particles = data.particles;
  scene::write_pack(command.out, pack);

  std::size_t imaged = 0;
  for (const auto& p : data.particles)
    imaged += p.image[0] != 0 || p.image[1] != 0 || p.image[2] != 0;
  std::fprintf(stderr,
               "rolldem import: %zu atoms of %s (atom_style %s%s%s) -> %s%s; row k of the pack is "
               "the atom with the k-th smallest atom-ID\n",
               data.particles.size(), command.file.c_str(), data.atom_style.c_str(),
               data.units.empty() ? "" : ", units ", data.units.c_str(), command.out.c_str(),
               imaged ? (", " + std::to_string(imaged) + " with image counters").c_str() : "");
  if (!data.velocities)
    std::fprintf(stderr, "rolldem import: the file has no Velocities section: every particle "
                         "starts at rest\n");
  std::fputs(scene::lammps_scene_snippet(data, command.out).c_str(), stdout);
  return 0;
}

} // namespace rolldem
