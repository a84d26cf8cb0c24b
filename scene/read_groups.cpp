//! The [[groups]] tables (read_groups.hpp).
#include "scene/read_groups.hpp"

namespace rolldem::scene {

using namespace reader;

void read_groups(const Reporter& rep, const Fields& top, Scene& scene) {
  NameIndex names("group"), materials("material");
  for (std::size_t m = 0; m < scene.materials.size(); ++m)
    materials.insert(scene.materials[m].name, m, "materials[" + std::to_string(m) + "]");
  for (const auto& [table, path] : table_array(top, "groups")) {
    const Fields f(rep, *table, path, {"name", "material", "region_min", "region_max", "fixed"});
    Group g;
    const Val name = f.need("name");
    g.name = kName(name);
    names.add(name, g.name, scene.groups.size(), path);
    if (auto v = f.maybe("material")) {
      g.material = kName(*v);
      materials.resolve(*v, g.material);
    }
    const auto lo = f.maybe("region_min"), hi = f.maybe("region_max");
    if (lo && !hi)
      f.need("region_max");
    if (hi && !lo)
      f.need("region_min");
    if (lo && hi) {
      g.region_min = Vec3{}(*lo);
      g.region_max = Vec3{}(*hi);
      for (int k = 0; k < 3; ++k)
        if (!((*g.region_max)[k] > (*g.region_min)[k]))
          hi->fail("must be > region_min in every component (component " + std::to_string(k) + ")");
    }
    if (g.material.empty() && !g.region_min)
      name.fail("a group needs a selector: material, or region_min and region_max (or both)");
    f.opt("fixed", g.fixed, Bool{});
    scene.groups.push_back(std::move(g));
  }
}

bool in_group(const Group& g, const Particle& p) {
  if (!g.material.empty() && p.material != g.material)
    return false;
  if (g.region_min)
    for (int k = 0; k < 3; ++k)
      if (!(p.position[k] >= (*g.region_min)[k] && p.position[k] <= (*g.region_max)[k]))
        return false;
  return true;
}

} // namespace rolldem::scene
