//! The MPI session (mpi_context.hpp).
#include "parallel/mpi_context.hpp"

#include <mpi.h>

namespace rolldem::parallel {

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string name(text, static_cast<std::size_t>(length));
  name = name.substr(0, name.find_first_of(",\n")); // "Open MPI v4.1.4, package: ..." -> name
  int version = 0, subversion = 0;
  MPI_Get_version(&version, &subversion);
  return name + " (MPI " + std::to_string(version) + "." + std::to_string(subversion) + ")";
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    MPI_Init(&argc, &argv);
    finalize_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalize_ && !finalized)
    MPI_Finalize();
}

} // namespace rolldem::parallel
