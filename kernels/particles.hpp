// Particle state as structure-of-arrays Kokkos Views in one memory space.
// N x 3 Views use the device type's default layout: LayoutRight (x,y,z of one particle
// adjacent, one cache line) on host backends, LayoutLeft (coalesced) on GPUs.
#pragma once
#include "types.hpp"
#include <string>

namespace rolldem {

template <class DeviceType>
struct ParticleViews {
  using device_type = DeviceType;
  using memory_space = typename DeviceType::memory_space;
  using vec_view = Kokkos::View<real* [3], DeviceType>;
  using scalar_view = Kokkos::View<real*, DeviceType>;
  using int_view = Kokkos::View<int*, DeviceType>;

  int n = 0;
  vec_view x;        // centre position [m]
  vec_view v;        // velocity [m/s]
  vec_view omega;    // angular velocity [rad/s]
  vec_view force;    // total force of the current step [N]
  vec_view torque;   // total torque of the current step [N m]
  vec_view force_prev;   // force and torque of the previous step (swapped with the above each
  vec_view torque_prev;  // step): predict v(t+dt) for the damping terms, see contact_law.hpp
  vec_view x_ref;    // reference position for displacement fields (start of a stage or run)
  scalar_view radius;       // [m]
  scalar_view mass;         // [kg]
  scalar_view inv_mass;     // [1/kg]
  scalar_view inv_inertia;  // 1 / (2/5 m r^2) [1/(kg m^2)]
  int_view material;        // index into the scene's material list
  int_view id;              // stable id (input order); survives trimming and sorting

  ParticleViews() = default;
  explicit ParticleViews(int count) { allocate(count); }

  void allocate(int count) {
    n = count;
    x = vec_view("x", count);
    v = vec_view("v", count);
    omega = vec_view("omega", count);
    force = vec_view("force", count);
    torque = vec_view("torque", count);
    force_prev = vec_view("force_prev", count);
    torque_prev = vec_view("torque_prev", count);
    x_ref = vec_view("x_ref", count);
    radius = scalar_view("radius", count);
    mass = scalar_view("mass", count);
    inv_mass = scalar_view("inv_mass", count);
    inv_inertia = scalar_view("inv_inertia", count);
    material = int_view("material", count);
    id = int_view("id", count);
  }
};

}  // namespace rolldem
