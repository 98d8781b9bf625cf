# cfd_parallel: the MPI ranks of a cfd run (halo exchange by spanwise layers, gathers,
# reductions). Open MPI when found, otherwise one rank: the rest of aerobif builds either way.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND AEROBIF_WITH_MPI)
  add_library(cfd_parallel STATIC ranks_mpi.cpp ranks_launch.cpp)
  target_link_libraries(cfd_parallel PUBLIC cfd_solver PRIVATE MPI::MPI_CXX fmt::fmt)
  message(STATUS "aerobif cfd: MPI ${MPI_CXX_VERSION} (mpiexec: ${MPIEXEC_EXECUTABLE})")
else()
  add_library(cfd_parallel STATIC ranks_serial.cpp ranks_launch.cpp)
  target_link_libraries(cfd_parallel PUBLIC cfd_solver)
  message(STATUS "aerobif cfd: built without MPI (one rank)")
endif()
