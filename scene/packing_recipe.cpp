#include "scene/packing_recipe.hpp"

#include <sstream>

namespace rolldem::scene {

std::string packing_recipe(const toml::table& root) {
  toml::table t = root;
  for (const char* key : {"render", "probes", "variants"})
    t.erase(key);
  // [output] every stays: "settled" is tested on the series rows it spaces.
  if (toml::table* out = t["output"].as_table())
    for (const char* key : {"checkpoint_every", "checkpoint_wall_seconds"})
      out->erase(key);
  if (toml::array* stages = t["stages"].as_array()) {
    std::size_t keep = 0; // stages up to and including the last with save_pack
    for (std::size_t k = 0; k < stages->size(); ++k)
      if (const toml::table* st = (*stages)[k].as_table(); st && st->contains("save_pack"))
        keep = k + 1;
    while (stages->size() > keep)
      stages->pop_back();
  }
  std::ostringstream out;
  out << toml::toml_formatter(t, toml::format_flags::none);
  return out.str();
}

} // namespace rolldem::scene
