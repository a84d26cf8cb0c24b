//! One element of a View in any memory space, copied to the host (messages, probe columns:
//! a few values per output step, never in the step loop).
#pragma once
#include <Kokkos_Core.hpp>

namespace rolldem {

template <class View, class... Index>
auto view_element(const View& v, Index... i) {
  auto one = Kokkos::subview(v, i...);
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), one);
  return h();
}

} // namespace rolldem
