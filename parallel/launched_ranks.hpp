//! How many ranks the MPI launcher started, read from its environment without initialising MPI
//! (so it holds no MPI symbol and works in builds without MPI): Open MPI's
//! OMPI_COMM_WORLD_SIZE, else the PMI_SIZE of MPICH's Hydra and Slurm; 1 when neither is set.
#pragma once
#include <cstdlib>

namespace rolldem::parallel {

inline int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) {
      const int n = std::atoi(v);
      if (n > 0)
        return n;
    }
  return 1;
}

} // namespace rolldem::parallel
