// From a [model] spec to a runnable model: the user-defined expression model or a built-in one,
// wrapped for the continuation engine, with names, units and monitors for the outputs.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <cont/system.hpp>

#include "aerobif/input/case_file.hpp"

namespace aerobif {

struct ModelInstance {
  std::string kind;  ///< "user" or the built-in name
  std::shared_ptr<cont::System> system;
  std::vector<std::string> state_names;
  std::vector<std::string> param_names;
  std::vector<std::string> monitor_names;
  cont::Vec params;  ///< defaults with the case file's [model.parameters] applied
  /// name → unit, for parameters, states and monitors ("-" when dimensionless or unknown).
  std::vector<std::pair<std::string, std::string>> units;
  /// Monitor values at (u, p), in monitor_names order.
  std::function<void(const cont::Vec& u, const cont::Vec& p, cont::Vec& out)> monitors;
  /// "" when p is admissible, else "NAME: reason".
  std::function<std::string(const cont::Vec& p)> check_params;
  /// Resolved options (built-in models) as (name, TOML value text), for manifest.toml.
  std::vector<std::pair<std::string, std::string>> options;
  std::string default_measure;  ///< what the diagram plots by default
  /// Optional: named numbers describing a critical eigenvector (e.g. participation by field).
  std::function<std::vector<std::pair<std::string, double>>(const cont::CVec&)> describe_mode;

  int param_index(const std::string& name) const;  ///< −1 if unknown
  int state_index(const std::string& name) const;
  std::string unit_of(const std::string& name) const;
};

/// Builds the model of a case; InputError (naming spec.path and the key) on any problem.
ModelInstance make_model(const CaseSpec& spec);

/// The state guess of [continuation].start (all zeros when absent); InputError on an unknown
/// state or a partial table.
cont::Vec start_vector(const CaseSpec& spec, const ModelInstance& model);

}  // namespace aerobif
