// Whether mpiexec started this process, from the variables Open MPI, MPICH and PMIx set; the same
// in the builds with and without MPI (the latter refuses to run as N copies of one rank).
#include <cstdlib>

#include "cfd/parallel/ranks.hpp"

namespace cfd::parallel {

bool launched_by_mpiexec() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace cfd::parallel
