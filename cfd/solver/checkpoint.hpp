// The steady solver's restart state and its binary file: iteration, residual history anchors,
// limiter state and the conservative state of every node, so a restarted run continues bit for
// bit. A run on N ranks gathers its nodes into one file in global order, so a checkpoint restarts
// on any number of ranks (and on one).
//
// The file also carries a fingerprint: the keys and values that define the solution (mesh, flow,
// scheme), given by the caller, so that a restart can refuse a checkpoint of another case, naming
// the keys that differ (the solver does not know the case file: tools/aerobif/input/cfd_case.cpp makes
// the list). Format 4: magic, header, fingerprint, states, FNV-1a 64 checksum of all before it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cfd/solver/gas.hpp"

namespace cfd::solver {

/// The state file could not be read or does not fit the mesh.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// (key, value) pairs, e.g. ("cfd.flow.mach", "0.8"); values as text, compared exactly.
using Fingerprint = std::vector<std::pair<std::string, std::string>>;

struct CheckpointData {
  std::int64_t iteration = 0;
  bool limiter_frozen = false, phi_valid = false, explicit_finish = false, newton_finish = false;
  double first_residual = 0, last_drop = 1, newton_switch_drop = 0;
  double mach = 0, alpha_deg = 0;  ///< of the run that wrote it (informative)
  Fingerprint fingerprint;         ///< what defines the solution (set by the caller; the solver leaves it empty)
  std::vector<Conserved> w;        ///< per node
  std::vector<Primitive> phi;      ///< limiter per node
};

/// Writes to FILE.tmp and renames, so a reader never sees half a checkpoint. CheckpointError
/// naming the file when a write fails (a full disk): the previous checkpoint is then kept.
void write_checkpoint_file(const std::filesystem::path& file, const CheckpointData& data);
/// CheckpointError naming the file if it is not a checkpoint (or one of an older format, without a
/// fingerprint), truncated, of the wrong size, fails its checksum, or is not of n_nodes nodes.
CheckpointData read_checkpoint_file(const std::filesystem::path& file, std::int64_t n_nodes);
/// The fingerprint alone (the header is checked, the states are not read): to compare it with the
/// case before the node count, so that a checkpoint of another case is refused by its keys.
Fingerprint read_checkpoint_fingerprint(const std::filesystem::path& file);

}  // namespace cfd::solver
