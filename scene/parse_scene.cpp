//! Scene-file parser: TOML (toml++) -> validated Scene. The format is a public contract documented
//! in docs/scene-file.md; every rejection is a SceneError "<source>:<line>:<col>: <key path>:
//! <why>". A short pipeline: characters check -> TOML parse -> [quick] overlay -> section readers
//! -> particle sources ([generate], [pack]) -> geometry checks -> plausibility warnings.
#include "scene/packing_recipe.hpp"
#include "scene/particle_sources.hpp"
#include "scene/plausibility.hpp"
#include "scene/quick_overlay.hpp"
#include "scene/read_sections.hpp"
#include "scene/scene.hpp"
#include "scene/toml_characters.hpp"
#include "scene/toml_reader.hpp"

#include <fstream>
#include <sstream>
#include <string_view>

namespace rolldem::scene {

Scene parse_scene_string(const std::string& text, const std::string& source_name, bool quick) {
  const reader::Reporter rep(source_name);
  check_toml_characters(text, source_name); // before toml++: see toml_characters.hpp
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    rep.fail(&e.source(), "", "TOML syntax error: " + std::string(e.description()));
  }
  apply_quick_overlay(root, quick, rep);
  std::string recipe = packing_recipe(root);
  SceneDescription d = read_sections(root, source_name);
  d.scene.packing_recipe = std::move(recipe);
  add_particle_sources(d.scene, d.where);
  check_geometry(d.scene, d.where);
  d.scene.warnings = plausibility_warnings(root, d.scene, d.where);
  return std::move(d.scene);
}

Scene parse_scene_file(const std::string& path, bool quick) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(path + ": cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw SceneError(path + ": cannot read scene file");
  return parse_scene_string(text.str(), path, quick);
}

int Scene::material_index(const std::string& material_name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == material_name)
      return static_cast<int>(i);
  return -1;
}

} // namespace rolldem::scene
