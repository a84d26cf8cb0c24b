#include "render_command.hpp"

#include "kernels/particles.hpp"
#include "render/renderer.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace rolldem {
namespace {

// "a, b or c": the names of enum values 0 .. last, in the enum's order.
template <class E>
std::string expected_names(E last) {
  std::string out;
  for (int i = 0; i <= static_cast<int>(last); ++i)
    out += (i == 0                        ? ""
            : i == static_cast<int>(last) ? " or "
                                          : ", ") +
           std::string(render::name_of(static_cast<E>(i)));
  return out;
}

// --field and --colormap through the scene file's name tables (render/render_settings.hpp).
render::Field field_option(const std::string& name) {
  if (const auto f = render::field_from_name(name))
    return *f;
  throw render::RenderError("render: unknown field \"" + name + "\" (expected " +
                            expected_names(render::Field::Material) + ")");
}

render::Colormap colormap_option(const std::string& name) {
  if (name == "grey")
    return render::Colormap::Gray; // `rolldem render` has always taken it
  if (const auto c = render::colormap_from_name(name))
    return *c;
  throw render::RenderError("render: unknown colormap \"" + name + "\" (expected " +
                            expected_names(render::Colormap::Viridis) + ")");
}

} // namespace

int run_render_command(const RenderCommand& cmd) {
  using Device = Kokkos::Device<Kokkos::DefaultHostExecutionSpace, Kokkos::HostSpace>;
  try {
    const scene::Pack pack = scene::read_pack(cmd.pack);
    render::RenderSettings settings;
    std::vector<scene::Wall> walls;
    std::map<std::string, int> material;
    if (!cmd.scene.empty()) {
      const scene::Scene s = scene::parse_scene_file(cmd.scene);
      if (s.render.enabled)
        settings = s.render.settings;
      walls = s.walls;
      for (size_t m = 0; m < s.materials.size(); ++m)
        material[s.materials[m].name] = static_cast<int>(m);
    }
    // Walls move: draw them where the pack says they were.
    for (auto& w : walls)
      for (const auto& [name, point] : pack.walls)
        if (name == w.name)
          w.point = point;
    if (!cmd.field.empty())
      settings.field = field_option(cmd.field);
    if (!cmd.colormap.empty())
      settings.colormap = colormap_option(cmd.colormap);
    if (cmd.width > 0)
      settings.width = cmd.width;
    if (cmd.height >= 0)
      settings.height = cmd.height;

    std::vector<scene::Particle> ref;
    if (!cmd.reference.empty()) {
      ref = scene::read_pack(cmd.reference).particles;
      if (ref.size() != pack.particles.size())
        throw scene::SceneError(cmd.reference + ": has " + std::to_string(ref.size()) +
                                " particles, " + cmd.pack + " has " +
                                std::to_string(pack.particles.size()));
    }
    const int n = static_cast<int>(pack.particles.size());
    ParticleViews<Device> p(n);
    scene::Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (int i = 0; i < n; ++i) {
      const auto& q = pack.particles[i];
      for (int d = 0; d < 3; ++d) {
        p.x(i, d) = q.position[d];
        p.v(i, d) = q.velocity[d];
        p.omega(i, d) = q.angular_velocity[d];
        p.x_ref(i, d) = ref.empty() ? q.position[d] : ref[i].position[d];
        lo[d] = std::min(lo[d], std::min(p.x(i, d), p.x_ref(i, d)) - q.radius);
        hi[d] = std::max(hi[d], std::max(p.x(i, d), p.x_ref(i, d)) + q.radius);
      }
      p.radius(i) = q.radius;
      // Materials by the scene's order, else by first appearance in the pack.
      auto it = material.find(q.material);
      if (it == material.end())
        it = material.emplace(q.material, static_cast<int>(material.size())).first;
      p.material(i) = it->second;
      p.id(i) = i;
    }
    hi[2] += 0.3 * (hi[2] - lo[2]);
    std::vector<render::WallPlane> planes;
    for (const auto& w : walls)
      planes.push_back({w.point, w.normal});
    render::Renderer r(settings, lo, hi, planes);
    const std::string field(render::name_of(settings.field));
    const std::string out = cmd.out.empty() ? cmd.pack + "." + field + ".png" : cmd.out;
    render::write_png(out, r.render_frame(p, pack.time));
    std::fprintf(stderr, "rolldem: rendered %d particles (%s, %s) to %s\n", n, field.c_str(),
                 std::string(render::name_of(settings.colormap)).c_str(), out.c_str());
    return 0;
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

} // namespace rolldem
