#include "simulation_impl.hpp"

template class rolldem::Simulation<Kokkos::Serial>;
