// A Kokkos profiling region for the lifetime of a scope: external Kokkos tools
// (KOKKOS_PROFILE_LIBRARY, e.g. a space-time stack or kernel timer) attribute the named kernels
// launched inside it to the region. Costs nothing when no tool is loaded.
#pragma once
#include <Kokkos_Core.hpp>
#include <string>

namespace rolldem {

class ProfilingRegion {
public:
  explicit ProfilingRegion(const std::string& name) { Kokkos::Profiling::pushRegion(name); }
  ~ProfilingRegion() { Kokkos::Profiling::popRegion(); }
  ProfilingRegion(const ProfilingRegion&) = delete;
  ProfilingRegion& operator=(const ProfilingRegion&) = delete;
};

} // namespace rolldem
