#include "simulation_impl.hpp"
#include "simulation_checkpoint.hpp"

#ifdef KOKKOS_ENABLE_OPENMP
template class rolldem::Simulation<Kokkos::OpenMP>;
#endif
