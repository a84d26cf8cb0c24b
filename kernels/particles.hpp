// Particle state as structure-of-arrays Kokkos Views in one memory space, declared by ONE field
// list (ROLLDEM_PARTICLE_FIELDS) that also drives allocation, host mirrors, the spatial sort's
// permutation, trimming and checkpoint I/O: adding a field is one line there (docs/design.md).
// N x 3 Views use the device type's default layout: LayoutRight (x,y,z of one particle
// adjacent, one cache line) on host backends, LayoutLeft (coalesced) on GPUs.
#pragma once
#include "precision.hpp"
#include "types.hpp"
#include <string>
#include <type_traits>

namespace rolldem {

//! Tags of a field on the list (a bit set).
namespace field {
constexpr unsigned none = 0;
constexpr unsigned snapshot = 1; //!< read by particles_in_id_order (the watchdog keeps these)
} // namespace field

//! The particle field list: X(View data type, name, tags) per field, in checkpoint order (the
//! name is the checkpoint's field name: renaming or reordering needs a kSimulationVersion bump).
//! Every field has one row per particle (extent 0 = n) and is permuted, trimmed, mirrored and
//! checkpointed with its particle; any rank and value type a View and the archive support.
#define ROLLDEM_PARTICLE_FIELDS(X)                                                                 \
  X(S* [3], x, field::snapshot)       /* centre position [m] */                                    \
  X(S* [3], v, field::snapshot)       /* velocity [m/s] */                                         \
  X(S* [3], omega, field::snapshot)   /* angular velocity [rad/s] */                               \
  X(F* [3], force, field::none)       /* total force of the current step [N] */                    \
  X(F* [3], torque, field::none)      /* total torque of the current step [N m] */                 \
  X(S* [3], x_ref, field::none)       /* reference for displacements (stage/run start) */          \
  X(S*, radius, field::snapshot)      /* [m] */                                                    \
  X(S*, mass, field::none)            /* [kg] */                                                   \
  X(S*, inv_mass, field::none)        /* [1/kg] */                                                 \
  X(S*, inv_inertia, field::none)     /* 1 / (2/5 m r^2) [1/(kg m^2)] */                           \
  X(int*, material, field::snapshot)  /* index into the scene's material list */                   \
  X(int*, id, field::snapshot)        /* stable id (input order); survives trim and sort */        \
  X(int* [3], image, field::snapshot) /* periodic images crossed: unwrapped x + image * L */

//! The list's members as Member<data type>, plus the count n: ParticleViews and its host mirror.
template <template <class> class Member, class Precision>
struct ParticleFieldSet {
  using S = typename Precision::state;
  using F = typename Precision::force;
  int n = 0;
#define ROLLDEM_FIELD_MEMBER(type, name, tags) Member<type> name;
  ROLLDEM_PARTICLE_FIELDS(ROLLDEM_FIELD_MEMBER)
#undef ROLLDEM_FIELD_MEMBER
};

//! fn(name, ps.field...) for every field of the list, in list order, for field sets `ps` of any
//! Member (e.g. a ParticleViews and its mirror, zipped); only fields carrying all of `Only`.
template <unsigned Only = 0, class Fn, class... Sets>
void for_each_particle_field(Fn&& fn, Sets&... ps) {
#define ROLLDEM_FIELD_VISIT(type, name, tags)                                                      \
  if constexpr (((tags)&Only) == Only)                                                             \
    fn(#name, ps.name...);
  ROLLDEM_PARTICLE_FIELDS(ROLLDEM_FIELD_VISIT)
#undef ROLLDEM_FIELD_VISIT
}

//! Member templates of the field sets: Views in DeviceType, and their host mirrors.
template <class DeviceType>
struct ParticleMembers {
  template <class T>
  using view = Kokkos::View<T, DeviceType>;
  template <class T>
  using host_mirror = typename Kokkos::View<T, DeviceType>::HostMirror;
};

//! The particles' fields as Views in one memory space (the members: ROLLDEM_PARTICLE_FIELDS).
template <class DeviceType, class Precision = DoublePrecision>
struct ParticleViews : ParticleFieldSet<ParticleMembers<DeviceType>::template view, Precision> {
  using Fields = ParticleFieldSet<ParticleMembers<DeviceType>::template view, Precision>;
  using precision = Precision;
  using state_type = typename Precision::state;
  using force_type = typename Precision::force;
  using device_type = DeviceType;
  using memory_space = typename DeviceType::memory_space;
  using vec_view = Kokkos::View<state_type* [3], DeviceType>;
  using scalar_view = Kokkos::View<state_type*, DeviceType>;
  using int_view = Kokkos::View<int*, DeviceType>;
  using HostMirror = ParticleFieldSet<ParticleMembers<DeviceType>::template host_mirror, Precision>;

  ParticleViews() = default;
  explicit ParticleViews(int count) { allocate(count); }

  //! n = count; each field (with all of `Only`; the others stay empty) a zeroed View labelled
  //! prefix + its name.
  template <unsigned Only = 0>
  void allocate(int count, const std::string& prefix = "") {
    static_assert(sizeof(ParticleViews) == sizeof(Fields),
                  "ParticleViews: put per-particle data on ROLLDEM_PARTICLE_FIELDS, not here");
    this->n = count;
    for_each_particle_field<Only>(
        [&](const char* name, auto& v) { v = std::decay_t<decltype(v)>(prefix + name, count); },
        *this);
  }

  //! Host mirrors of every field (create_mirror_view: the Views themselves on host backends).
  HostMirror create_mirror_view() const {
    HostMirror h;
    h.n = this->n;
    for_each_particle_field(
        [](const char*, auto& m, const auto& v) { m = Kokkos::create_mirror_view(v); }, h, *this);
    return h;
  }
};

} // namespace rolldem
