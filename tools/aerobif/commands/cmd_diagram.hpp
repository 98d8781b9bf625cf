// `aerobif diagram CASE.toml`: equilibria with stability and special points (then LCO branches),
// written to a run directory with a plot.
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct DiagramOptions {
  std::string case_file;
  std::string out_dir;               ///< "" = runs/<case name>
  std::vector<std::string> set;      ///< --set NAME=VALUE
  std::string from;                  ///< --from RUN_DIR/LABEL (a labelled point) or SIM_RUN (a simulated cycle)
  bool quiet = false;
  bool plot = true;
  bool force = false;                ///< --force: replace same-named files in a directory not aerobif's
  std::vector<std::string> argv;     ///< the command line, for manifest.toml
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_diagram(const DiagramOptions& options);

}  // namespace aerobif
