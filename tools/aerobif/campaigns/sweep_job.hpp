// The members of `aerobif sweep`: the case read and checked, one member per combination of
// [sweep].family values (a single member without a family), each with its own model instance and
// its planned one-parameter diagrams. Every input error surfaces while the job is prepared, before
// anything is written.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "aerobif/campaigns/sweep_run.hpp"
#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

struct SweepJob {
  CaseSpec spec;
  ModelInstance probe;  ///< the case's model (names and units); never evaluated
  std::vector<SweepMember> members;
  bool family = false;
  std::filesystem::path dir;  ///< the sweep directory
  std::vector<double> elapsed;  ///< seconds per member
  bool ended = false;           ///< every worker has returned: the status is final
};

/// Builds every member (its own model instance, parameters checked, diagram starts corrected):
/// all input errors surface here, before anything is written.
/// `set`: --set NAME=VALUE; `out_dir`: "" = runs/<case name>.
SweepJob prepare_sweep(const std::string& case_file, const std::vector<std::string>& set, const std::string& out_dir);

}  // namespace aerobif
