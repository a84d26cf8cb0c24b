// What one VTK frame of a running simulation holds: the particles as points with their fields,
// and the walls as polygons. The fields are read where the renderer reads them: the
// simulation's Views through create_mirror_view_and_copy (on host backends the Views themselves,
// no copy; on devices one copy of what is written, on output steps only). Contact counts and
// layers are computed on the device first (kernels/contact_count.hpp, and the renderer's own
// layer kernel, render/field_kernel.hpp, so a "layers" PNG and initial_layer agree). Templated
// on the simulation type, whatever its template parameters.
#pragma once
#include "app/vtk_polydata.hpp"
#include "kernels/contact_count.hpp"
#include "kernels/pair_state.hpp"
#include "render/field_kernel.hpp"
#include "render/walls.hpp"

#include <Kokkos_Core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace rolldem {

template <class Sim>
class VtkFrame {
public:
  //! `layers`: bands of the reference height for initial_layer ([render] layers).
  explicit VtkFrame(int layers) : layers_(layers) {}

  //! Points in id (input) order, whatever the memory order, so point k is the same particle in
  //! every frame; point data: id, radius, velocity, angular_velocity, displacement (x - x_ref),
  //! material, initial_layer, contact_count.
  //! On several ranks (collective): each rank counts its particles' contacts (its list reaches
  //! ghost rows, which hold their owners' current positions after a step), the counts and the
  //! particles are gathered, and every rank makes the whole frame.
  vtk::PolyData particles(const Sim& sim) {
    if (!sim.link()) {
      count_contacts(sim, sim.particles().x, sim.particles().radius);
      return frame_of(sim, sim.particles(), [&](int i) { return contacts_h_(i); });
    }
    const auto& p = sim.particles();
    const int n = p.n, total = n + sim.ghosts();
    using S = typename Sim::precision::state;
    Kokkos::View<S* [3], device_type> x("rolldem::vtk::x_rows", total);
    Kokkos::View<S*, device_type> r("rolldem::vtk::r_rows", total);
    const auto state = sim.pair_state_rows();
    Kokkos::parallel_for(
        "rolldem::vtk_rows", Kokkos::RangePolicy<typename Sim::execution_space>(0, total),
        KOKKOS_LAMBDA(const int i) {
          for (int d = 0; d < 3; ++d)
            x(i, d) = i < n ? p.x(i, d) : state(i, pair_state::kX + d);
          r(i) = i < n ? p.radius(i) : state(i, pair_state::kRadius);
        });
    count_contacts(sim, x, r);
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
    std::vector<double> mine;
    for (int i = 0; i < n; ++i)
      mine.insert(mine.end(), {static_cast<double>(id(i)), static_cast<double>(contacts_h_(i))});
    const std::vector<double> all = sim.link()->all_rows(mine, 2);
    std::vector<int> by_id(sim.initial_particles(), 0);
    for (std::size_t k = 0; k + 1 < all.size(); k += 2)
      by_id[static_cast<int>(all[k])] = static_cast<int>(all[k + 1]);
    const auto whole = sim.whole_particles();
    const auto whole_id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), whole.id);
    return frame_of(sim, whole, [&](int i) { return by_id[whole_id(i)]; });
  }

  // The frame of particles p (the simulation's, or the gathered system) with contact counts
  // count_of(row).
  template <class Particles, class CountOf>
  vtk::PolyData frame_of(const Sim& sim, const Particles& p, const CountOf& count_of) {
    const int n = p.n;
    if (static_cast<int>(layer_.extent(0)) < n)
      layer_ = decltype(layer_)(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "rolldem::vtk::layer"), n);
    render::compute_field(p, render::Field::Layers, layers_, layer_);
    Kokkos::fence();

    const Kokkos::HostSpace host;
    const auto x = Kokkos::create_mirror_view_and_copy(host, p.x);
    const auto x_ref = Kokkos::create_mirror_view_and_copy(host, p.x_ref);
    const auto image = Kokkos::create_mirror_view_and_copy(host, p.image);
    const PeriodicBox box = sim.periodic_box();
    const auto v = Kokkos::create_mirror_view_and_copy(host, p.v);
    const auto w = Kokkos::create_mirror_view_and_copy(host, p.omega);
    const auto r = Kokkos::create_mirror_view_and_copy(host, p.radius);
    const auto mat = Kokkos::create_mirror_view_and_copy(host, p.material);
    const auto id = Kokkos::create_mirror_view_and_copy(host, p.id);
    const auto layer = Kokkos::create_mirror_view_and_copy(host, layer_);

    // Memory rows in id order: ids are unique and below initial_particles() (no sort needed).
    std::vector<int> row_of(sim.initial_particles(), -1), order;
    for (int i = 0; i < n; ++i)
      row_of[id(i)] = i;
    order.reserve(n);
    for (const int i : row_of)
      if (i >= 0)
        order.push_back(i);
    vtk::PolyData d;
    d.time = sim.time();
    d.points.resize(3 * n);
    std::vector<double> radius(n), vel(3 * n), omega(3 * n), disp(3 * n);
    std::vector<std::int32_t> ids(n), material(n), layers(n), count(n);
    for (int k = 0; k < n; ++k) {
      const int i = order[k];
      for (int c = 0; c < 3; ++c) {
        d.points[3 * k + c] = x(i, c);
        vel[3 * k + c] = v(i, c);
        omega[3 * k + c] = w(i, c);
        // In double in any precision; of the unwrapped position along a periodic axis.
        const double xu =
            static_cast<double>(x(i, c)) +
            (box.along(c)
                 ? image(i, c) * static_cast<double>(
                                     static_cast<std::decay_t<decltype(x(i, c))>>(box.length[c]))
                 : 0.0);
        disp[3 * k + c] = xu - x_ref(i, c);
      }
      radius[k] = r(i);
      ids[k] = id(i);
      material[k] = mat(i);
      layers[k] = static_cast<std::int32_t>(layer(i));
      count[k] = count_of(i);
    }
    d.vertex_per_point();
    d.point_data.push_back(vtk::make_array("id", ids));
    d.point_data.push_back(vtk::make_array("radius", radius));
    d.point_data.push_back(vtk::make_array("velocity", vel, 3));
    d.point_data.push_back(vtk::make_array("angular_velocity", omega, 3));
    d.point_data.push_back(vtk::make_array("displacement", disp, 3));
    d.point_data.push_back(vtk::make_array("material", material));
    d.point_data.push_back(vtk::make_array("initial_layer", layers));
    d.point_data.push_back(vtk::make_array("contact_count", count));
    d.active_scalars = "radius"; // what a Glyph filter scales by
    d.active_vectors = "velocity";
    return d;
  }

  //! One polygon per wall: its plane clipped to the box [lo, hi] (a wall that misses the box
  //! has none); cell data: wall (its index in [[walls]]), normal, velocity.
  static vtk::PolyData walls(const Sim& sim, const std::array<double, 3>& lo,
                             const std::array<double, 3>& hi) {
    vtk::PolyData d;
    d.time = sim.time();
    d.polygons = true;
    std::vector<std::int32_t> index;
    std::vector<double> normal, velocity;
    for (int k = 0; k < sim.walls().n; ++k) {
      const auto& wall = sim.walls().w[k];
      // Named arrays, not braced lists in the calls: nvcc's host pass (CUDA builds compile this
      // file with nvcc_wrapper) mis-parses braced lists beside Eigen's accessors.
      const std::array<double, 3> point = {wall.point.x, wall.point.y, wall.point.z};
      const std::array<double, 3> facing = {wall.normal.x, wall.normal.y, wall.normal.z};
      const auto polygon = render::clip_plane_to_box(point, facing, lo, hi);
      if (polygon.size() < 3)
        continue;
      for (const auto& q : polygon) {
        d.connectivity.push_back(static_cast<std::int64_t>(d.n_points()));
        for (int c = 0; c < 3; ++c)
          d.points.push_back(q[c]);
      }
      d.offsets.push_back(static_cast<std::int64_t>(d.connectivity.size()));
      index.push_back(k);
      normal.insert(normal.end(), {wall.normal.x, wall.normal.y, wall.normal.z});
      velocity.insert(velocity.end(), {wall.velocity.x, wall.velocity.y, wall.velocity.z});
    }
    d.cell_data.push_back(vtk::make_array("wall", index));
    d.cell_data.push_back(vtk::make_array("normal", normal, 3));
    d.cell_data.push_back(vtk::make_array("velocity", velocity, 3));
    return d;
  }

  // contacts_ (and its host copy) of the simulation's particles; x, r: the positions and radii of
  // every row its list reaches (the particle Views on one rank). Public: nvcc refuses a
  // KOKKOS_LAMBDA in a private member function.
  template <class X, class R>
  void count_contacts(const Sim& sim, const X& x, const R& r) {
    const int n = sim.particles().n;
    if (static_cast<int>(contacts_.extent(0)) < n)
      contacts_ = decltype(contacts_)(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "rolldem::vtk::contacts"), n);
    const auto& nb = sim.neighbors();
    contact_count(x, r, nb.cur.offset, nb.cur.count, nb.cur.neighbors, nb.index.col_offset,
                  nb.index.col_slot, nb.index.owner, sim.walls(), n, contacts_, nb.cur.image,
                  sim.periodic_box());
    Kokkos::fence();
    contacts_h_ = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_);
  }

private:
  using device_type = typename Sim::device_type;
  int layers_;
  Kokkos::View<int*, device_type> contacts_;
  Kokkos::View<int*, Kokkos::HostSpace> contacts_h_;
  render::FieldView<device_type> layer_;
};

} // namespace rolldem
