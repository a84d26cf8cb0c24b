//! The [quick] overlay (quick_overlay.hpp).
#include "scene/quick_overlay.hpp"

namespace rolldem::scene {
namespace {

using reader::quote;
using reader::suggestion;
using reader::type_name;

class QuickOverlay {
public:
  explicit QuickOverlay(const reader::Reporter& rep) : rep_(rep) {}

  // Removes [quick] from `root`; merges it first when `apply`.
  void apply(toml::table& root, bool apply) const {
    toml::node* q = root.get("quick");
    if (!q)
      return;
    if (!q->is_table())
      rep_.fail(*q, "quick", "expected a table, got " + type_name(*q));
    toml::table overlay = std::move(*q->as_table());
    root.erase("quick");
    if (!apply)
      return;
    if (const toml::node* nested = overlay.get("quick"))
      rep_.fail(*nested, "quick.quick", "[quick] cannot contain another [quick]");
    merge_table(root, overlay, "quick");
  }

private:
  static bool is_table_array(const toml::node& n) {
    const auto* a = n.as_array();
    return a && !a->empty() &&
           std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_table(); });
  }

  // `path`: where the overlay's values are, for messages ("quick.stages[0]").
  void merge_table(toml::table& dst, toml::table& src, const std::string& path) const {
    for (auto&& [key, value] : src) {
      const std::string sub = path + "." + std::string(key.str());
      toml::node* d = dst.get(key.str());
      if (d && d->is_table() && value.is_table()) {
        merge_table(*d->as_table(), *value.as_table(), sub);
      } else if (is_table_array(value) && (!d || d->is_array())) {
        merge_by_name(d ? d->as_array() : nullptr, *value.as_array(), sub, std::string(key.str()));
      } else {
        dst.insert_or_assign(key, std::move(value));
      }
    }
  }

  // Each overlay entry changes the entry of `dst` with the same "name"; `what` names `dst`.
  void merge_by_name(toml::array* dst, toml::array& src, const std::string& path,
                     const std::string& what) const {
    for (std::size_t i = 0; i < src.size(); ++i) {
      const std::string epath = path + "[" + std::to_string(i) + "]";
      toml::table& entry = *src.get(i)->as_table();
      const toml::node* name = entry.get("name");
      if (!name)
        rep_.fail(&entry.source(), epath + ".name",
                  "required key missing (an array of tables under [quick] changes the entry of "
                  "the same name)");
      if (!name->is_string())
        rep_.fail(*name, epath + ".name", "expected a string, got " + type_name(*name));
      const std::string& wanted = name->as_string()->get();
      toml::table* target = nullptr;
      std::vector<std::string_view> names;
      for (std::size_t k = 0; dst && k < dst->size() && !target; ++k) {
        toml::table* t = dst->get(k)->as_table();
        const toml::node* n = t ? t->get("name") : nullptr;
        if (!n || !n->is_string())
          continue;
        if (n->as_string()->get() == wanted)
          target = t;
        else
          names.push_back(n->as_string()->get());
      }
      if (!target)
        rep_.fail(*name, epath + ".name",
                  "no " + what + " entry is named " + quote(wanted) + suggestion(wanted, names));
      merge_table(*target, entry, epath);
    }
  }

  const reader::Reporter& rep_;
};

} // namespace

void apply_quick_overlay(toml::table& root, bool apply, const reader::Reporter& rep) {
  QuickOverlay(rep).apply(root, apply);
}

} // namespace rolldem::scene
