// What a level needs from the other MPI ranks: the state of its halo nodes (the layers next to its
// own, held by the neighbouring ranks) and sums, minima and maxima over all ranks. A Level with
// no Halo (nullptr) is the whole mesh on one rank, and every call below is a no-op there.
// cfd_solver itself never calls MPI: mpi_halo.cpp implements this over MPI when aerobif is built
// with it, so the solver builds and runs without MPI.
#pragma once

#include <memory>
#include <span>

#include "cfd/solver/gas.hpp"

namespace cfd::solver {

class Halo {
 public:
  virtual ~Halo() = default;
  /// Sends the values of the owned nodes that other ranks hold as halo, and overwrites this
  /// level's halo nodes with their owners' values.
  virtual void exchange(std::span<Conserved> values) const = 0;
  virtual double sum(double x) const = 0;
  virtual double min(double x) const = 0;
  virtual double max(double x) const = 0;
  /// The same ranks and neighbours for another level over the same layers (a multigrid coarse
  /// level whose nodes are numbered layer by layer): layer_begin are its node ranges per layer.
  virtual std::unique_ptr<Halo> for_level(std::span<const int> layer_begin) const = 0;
};

}  // namespace cfd::solver
