// The run directory `aerobif verify` checks: its diagram.json, the model rebuilt from its
// manifest.toml, and the names compared (the model's states, then its monitors).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif::verify {

/// Names of what is compared: the states, then the monitors.
struct Names {
  std::vector<std::string> all;
  int n = 0, n_mon = 0;
  int size() const { return static_cast<int>(all.size()); }
};

struct Context {
  std::string run_dir;
  std::filesystem::path diagram_path;
  std::filesystem::path manifest_path;
  nlohmann::json doc;
  CaseSpec spec;
  ModelInstance model;
  int free = 0;
  std::string pname;
  Names names;
  std::string measure;  ///< default_measure of the run when it is a state or monitor, else ""
  cont::Vec params;     ///< the model's parameters with the continuation parameter at the point
};

/// A JSON file of a run directory; InputError (naming the file) when missing, too large or unreadable.
nlohmann::json read_json_file(const std::filesystem::path& path);

/// Reads RUN_DIR's diagram.json and manifest.toml and rebuilds the model; InputError when they do
/// not belong together (parameter unknown to the model, other states). `params` is left empty:
/// the point sets it.
Context open_run(const std::string& run_dir);

/// "b = 2.5" with the unit when there is one.
std::string param_text(const Context& c, double p);

}  // namespace aerobif::verify
