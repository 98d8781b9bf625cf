// `aerobif optimize CASE.toml`: flutter-margin design optimisation on the case's [optimize] table.
//
//   aerobif optimize models/cases/hgw-optimize-flutter.toml          # -> runs/hgw-optimize-flutter-optimize/
//   aerobif optimize models/cases/hgw-optimize-stiffness.toml --set optimize.method=ipopt
//
// Design parameters (model parameters with bounds) are varied to maximise the flutter (Hopf) value
// of [continuation].parameter, or to minimise a cost subject to V_F >= v_required and, optionally,
// l1 <= l1_max (supercritical flutter), by NLopt's BOBYQA or COBYLA (derivative-free) or Ipopt
// (gradients from the Hopf sensitivities). Each evaluation re-solves the Hopf point from the
// nearest design already solved, and falls back to a one-parameter diagram over
// [continuation].range (optimize_problem.hpp).
// Writes DIR/history.csv (one row per design evaluated, flushed as it goes), DIR/optimize.json
// (settings, history, result, status), DIR/manifest.toml (the case resolved: re-runs the same
// optimisation) and DIR/optimize.png/.svg (tools/plot/plot_optimize.py).
// Exit codes: 0 converged to a feasible design; 2 bad input (nothing written; also when the start
// design has no flutter point); 3 stopped early or ended infeasible (everything so far written).
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct OptimizeOptions {
  std::string case_file;
  std::string out_dir;           ///< "" = runs/<case name>-optimize
  std::vector<std::string> set;  ///< --set NAME=VALUE
  bool quiet = false;
  bool force = false;  ///< --force: replace same-named files in a directory not aerobif's
  bool plot = true;
  std::vector<std::string> argv;  ///< the command line, for optimize.json and manifest.toml
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_optimize(const OptimizeOptions& options);

}  // namespace aerobif
