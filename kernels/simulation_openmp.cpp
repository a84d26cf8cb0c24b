#include "simulation_checkpoint.hpp"
#include "simulation_impl.hpp"

#ifdef KOKKOS_ENABLE_OPENMP
template class rolldem::Simulation<Kokkos::OpenMP>;
#endif
