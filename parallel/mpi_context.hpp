//! The MPI session of a run (built only with ROLLDEM_MPI; the one place MPI is initialised).
//! Everything MPI-free (the decomposition, ghost plans, packing) is in the other parallel/ files.
#pragma once
#include <string>

namespace rolldem::parallel {

//! The MPI library, as `rolldem --version` names it ("Open MPI v4.1.4 (MPI 3.1)"); callable
//! before MPI_Init.
std::string mpi_library_version();

//! Initialises MPI on construction (unless it is already) and finalises it on destruction when it
//! initialised it; rank and size of MPI_COMM_WORLD.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

private:
  int rank_ = 0, size_ = 1;
  bool finalize_ = false;
};

} // namespace rolldem::parallel
