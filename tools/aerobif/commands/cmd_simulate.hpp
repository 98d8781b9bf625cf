// `aerobif simulate CASE.toml`: direct time integration of a case's model (CVODE), written to a run
// directory as it goes, with what the motion settled to and a plot.
//
//   aerobif simulate models/cases/hgw-simulate-70fts.toml        # -> runs/hgw-simulate-70fts-simulate/
//   aerobif simulate bru.toml --set simulate.t_end=200 --set b=2.5 --out run
//
// Writes DIR/simulation.csv (t, every state, every monitor; one row per output sample, flushed as
// it is computed), DIR/simulation.json (parameters, initial state, integration status and cost,
// the settled verdict per state and per monitor), DIR/manifest.toml and DIR/simulation.png/.svg.
// Exit codes: 0 complete, 2 bad input (nothing written), 3 the integration stopped early
// (failure or Ctrl-C: everything up to there is written, with a warning).
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct SimulateOptions {
  std::string case_file;
  std::string out_dir;           ///< "" = runs/<case name>-simulate
  std::vector<std::string> set;  ///< --set NAME=VALUE
  bool quiet = false;
  bool force = false;  ///< --force: replace same-named files in a directory not aerobif's
  bool plot = true;
  std::vector<std::string> argv;  ///< the command line, for manifest.toml
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_simulate(const SimulateOptions& options);

}  // namespace aerobif
