//! Particles copied to the host in id order (the memory order is the spatial sort's; the id is
//! the input order). Used for packs, final states and the watchdog's last good state.
#pragma once
#include "simulation_config.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <vector>

namespace rolldem {

//! Particles: ParticleViews, or any struct with its members n, x, v, omega, radius, material, id,
//! image (the watchdog's copy of the last good state).
template <class Particles>
std::vector<ParticleState> particles_in_id_order(const Particles& p) {
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.omega);
  auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  auto mat = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.material);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
  auto image = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.image);
  std::vector<int> by_id(p.n);
  for (int i = 0; i < p.n; ++i)
    by_id[i] = i;
  std::sort(by_id.begin(), by_id.end(), [&](int a, int b) { return id(a) < id(b); });
  std::vector<ParticleState> out(p.n);
  for (int k = 0; k < p.n; ++k) {
    const int i = by_id[k];
    auto& q = out[k];
    q.id = id(i);
    q.material = mat(i);
    q.radius = r(i);
    for (int d = 0; d < 3; ++d) {
      q.position[d] = x(i, d);
      q.velocity[d] = v(i, d);
      q.angular_velocity[d] = w(i, d);
      q.image[d] = image(i, d);
    }
  }
  return out;
}

} // namespace rolldem
