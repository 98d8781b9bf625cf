// Case files (TOML, mission.md "Case files"): reading, validation and --set overrides.
//
// Every value is checked for type and sense before anything runs; any problem is an InputError
// naming the file and the dotted key. Unknown keys are errors (a typo must not be silently
// ignored).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <cont/settings.hpp>

namespace aerobif {

/// [model]: a user-defined model (states, parameters, equations) or a built-in one.
struct ModelSpec {
  std::string builtin;                                     ///< "" for a user-defined model
  std::vector<std::string> states;                         ///< user-defined only
  std::vector<std::pair<std::string, double>> parameters;  ///< [model.parameters], in file order
  std::vector<std::pair<std::string, std::string>> equations;  ///< user-defined only
  /// [model.options] (built-in models): name → value as TOML text.
  std::vector<std::pair<std::string, std::string>> options;
};

/// [continuation]
struct ContinuationSpec {
  std::string parameter;
  double lo = 0.0, hi = 0.0;                      ///< range
  std::vector<std::pair<std::string, double>> start;  ///< state → guess; empty: all zeros
  cont::Settings settings;                         ///< ds, ds_min, ds_max, max_points, tolerance, at
};

/// [continuation.periodic] (read and validated now; used by periodic-orbit continuation)
struct PeriodicSpec {
  bool enabled = true;
  int ntst = 40;
  int ncol = 4;
  int max_points = 200;
  std::optional<std::pair<double, double>> range;
};

/// [plot]
struct PlotSpec {
  std::string measure;  ///< a state, a monitor or "norm"; "" = the model's default
  std::string units = "si";
};

struct CaseSpec {
  std::string path;  ///< the file as given
  std::string name;  ///< file stem: runs/<name> is the default run directory
  ModelSpec model;
  ContinuationSpec continuation;
  PeriodicSpec periodic;
  PlotSpec plot;
  /// Bare --set NAME=VALUE overrides: model parameters (checked against the model later).
  std::vector<std::string> set_parameters;
};

/// Reads and validates a case file; `overrides` are "NAME=VALUE" strings from --set (NAME a model
/// parameter or a dotted key such as continuation.ds; VALUE in TOML syntax).
CaseSpec read_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace aerobif
