# The parallel layer (docs/mpi.md): domain decomposition, ghost plans and their packing, beside
# setup/ and above kernels/ (kernels/ stays free of MPI). rolldem_parallel is MPI-free (geometry
# on the host, plans and packing as Kokkos kernels) and always built, so it is tested in one
# process; rolldem_parallel_mpi holds every MPI call and exists only with ROLLDEM_MPI, so a build
# without MPI contains no MPI symbol.
add_library(rolldem_parallel STATIC decomposition.cpp)
target_include_directories(rolldem_parallel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_parallel PUBLIC Kokkos::kokkos PRIVATE rolldem_warnings)

if(ROLLDEM_MPI)
  add_library(rolldem_parallel_mpi STATIC mpi_context.cpp)
  target_include_directories(rolldem_parallel_mpi PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(rolldem_parallel_mpi PUBLIC rolldem_parallel MPI::MPI_CXX
    PRIVATE rolldem_warnings)
  target_compile_definitions(rolldem_parallel_mpi PUBLIC ROLLDEM_WITH_MPI=1)
endif()
