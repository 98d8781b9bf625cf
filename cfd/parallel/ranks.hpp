// The MPI ranks of an `aerobif cfd` run, behind an interface that also builds without MPI: this
// library is compiled from ranks_mpi.cpp when Open MPI is found, from ranks_serial.cpp otherwise,
// so callers carry no #ifdef. MPI starts only when the process was launched by mpiexec (a plain
// `aerobif cfd` never initialises MPI), and it is finalised when the program exits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cfd/solver/halo.hpp"

namespace cfd::parallel {

/// True if this build has MPI.
bool built_with_mpi();
/// True if this process was started by mpiexec (its environment says so), MPI built in or not.
bool launched_by_mpiexec();
/// Starts MPI if launched by mpiexec (idempotent); afterwards rank() / size() are valid.
void start();
int rank();
int size();

/// The halo of a rank that holds layers [0, layer_begin.size() - 1) locally and owns the local
/// layers [own_first, own_last): the layers below (above) are copies of rank - 1's (rank + 1's),
/// and it sends its first send_below (last send_above) owned layers to those ranks' halos.
std::unique_ptr<solver::Halo> make_layer_halo(std::span<const int> layer_begin, int own_first, int own_last,
                                              int send_below, int send_above);

/// Rank 0 receives every rank's bytes, concatenated in rank order (other ranks get nothing).
std::vector<std::byte> gather_to_root(std::span<const std::byte> mine);
double max_over_ranks(double x);
double sum_over_ranks(double x);
/// Stops every rank with this exit code (a failure seen by one rank only).
[[noreturn]] void abort_all(int code);

}  // namespace cfd::parallel
