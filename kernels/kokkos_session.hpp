// Kokkos initialisation with a thread count, across Kokkos 3.x and 4.x APIs.
#pragma once
#include <Kokkos_Core.hpp>

namespace rolldem {

class KokkosSession {
public:
  explicit KokkosSession(int threads) {
#if KOKKOS_VERSION >= 40000
    Kokkos::InitializationSettings settings;
    if (threads > 0)
      settings.set_num_threads(threads);
    settings.set_disable_warnings(true);
    Kokkos::initialize(settings);
#else
    Kokkos::InitArguments args;
    args.num_threads = threads > 0 ? threads : -1;
    args.disable_warnings = true;
    Kokkos::initialize(args);
#endif
  }
  ~KokkosSession() {
    Kokkos::finalize();
  }
  KokkosSession(const KokkosSession&) = delete;
  KokkosSession& operator=(const KokkosSession&) = delete;
};

} // namespace rolldem
