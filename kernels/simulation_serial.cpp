#include "simulation_impl.hpp"
#include "simulation_checkpoint.hpp"

template class rolldem::Simulation<Kokkos::Serial>;
