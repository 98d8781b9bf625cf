// The steady solver's restart state and its binary file: iteration, residual history anchors,
// limiter state and the conservative state of every node, so a restarted run continues bit for
// bit. A run on N ranks gathers its nodes into one file in global order, so a checkpoint restarts
// on any number of ranks (and on one).
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "cfd/solver/gas.hpp"

namespace cfd::solver {

/// The state file could not be read or does not fit the mesh.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CheckpointData {
  std::int64_t iteration = 0;
  bool limiter_frozen = false, phi_valid = false, explicit_finish = false, newton_finish = false;
  double first_residual = 0, last_drop = 1, newton_switch_drop = 0;
  double mach = 0, alpha_deg = 0;  ///< of the run that wrote it (informative)
  std::vector<Conserved> w;        ///< per node
  std::vector<Primitive> phi;      ///< limiter per node
};

/// Writes to FILE.tmp and renames, so a reader never sees half a checkpoint.
void write_checkpoint_file(const std::filesystem::path& file, const CheckpointData& data);
/// CheckpointError naming the file if it is not a checkpoint, truncated, or not of n_nodes nodes.
CheckpointData read_checkpoint_file(const std::filesystem::path& file, std::int64_t n_nodes);

}  // namespace cfd::solver
