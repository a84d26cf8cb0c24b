#include "simulation_checkpoint.hpp"
#include "simulation_impl.hpp"

template class rolldem::Simulation<Kokkos::Serial>;
