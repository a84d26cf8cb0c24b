// The list of Kokkos execution spaces every kernel test runs on (like Cabana's test harness,
// but as GoogleTest typed tests): whatever the linked Kokkos enables.
#pragma once
#include <Kokkos_Core.hpp>
#include <gtest/gtest.h>

namespace rolldem::test {
using Backends = ::testing::Types<
#ifdef KOKKOS_ENABLE_OPENMP
    Kokkos::OpenMP,
#endif
#ifdef KOKKOS_ENABLE_CUDA
    Kokkos::Cuda,
#endif
#ifdef KOKKOS_ENABLE_HIP
    Kokkos::Experimental::HIP,
#endif
    Kokkos::Serial>;
} // namespace rolldem::test

struct BackendNames {
  template <class T>
  static std::string GetName(int) {
    return T::name();
  }
};
