#include "scene/packing_recipe.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace rolldem::scene {
namespace {

// A canonical text of a node: tables in key order (toml++ keeps them sorted), values tagged by
// type, doubles with 17 digits. Not toml++'s toml_formatter: its line-length estimate converts
// log10 of a small double to size_t (undefined behaviour the scene fuzzer found).
void write_node(std::ostream& out, const toml::node& n) {
  if (const toml::table* t = n.as_table()) {
    out << '{';
    for (auto&& [key, value] : *t) {
      out << std::quoted(std::string(key.str())) << '=';
      write_node(out, value);
      out << ';';
    }
    out << '}';
  } else if (const toml::array* a = n.as_array()) {
    out << '[';
    for (const toml::node& value : *a) {
      write_node(out, value);
      out << ',';
    }
    out << ']';
  } else if (const auto* v = n.as_string()) {
    out << 's' << std::quoted(v->get());
  } else if (const auto* v = n.as_integer()) {
    out << 'i' << v->get();
  } else if (const auto* v = n.as_floating_point()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "d%.17g", v->get());
    out << buf;
  } else if (const auto* v = n.as_boolean()) {
    out << (v->get() ? "true" : "false");
  } else if (const auto* v = n.as_date()) {
    out << 'D' << *v;
  } else if (const auto* v = n.as_time()) {
    out << 'T' << *v;
  } else if (const auto* v = n.as_date_time()) {
    out << 'W' << *v;
  }
}

} // namespace

std::string packing_recipe(const toml::table& root) {
  toml::table t = root;
  for (const char* key : {"render", "probes", "variants", "profiles"})
    t.erase(key);
  // [output] every stays: "settled" is tested on the series rows it spaces.
  if (toml::table* out = t["output"].as_table())
    for (const char* key : {"checkpoint_every", "checkpoint_wall_seconds", "vtk_every"})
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
  write_node(out, t);
  return out.str();
}

} // namespace rolldem::scene
