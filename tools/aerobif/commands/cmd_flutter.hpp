// `aerobif flutter CASE.toml`: linear flutter analysis of a built-in HGW case (no continuation).
//
//   aerobif flutter models/cases/hgw-fig7a.toml                 # -> runs/hgw-fig7a-flutter/
//   aerobif flutter models/cases/goland.toml --method k --units imperial
//
// --method state_space (default): eigenvalues of the Jacobian of the case's model (its
// aerodynamic variant, ζ, α0 ...) about its equilibrium (Newton at each V) over [flutter].range,
// modes tracked across V, g = 2 Re λ/|λ| (NASTRAN's g = 2ζ), flutter speed refined on the Hopf
// condition (Re λ = 0 of the tracked mode) to 1e-10 relative.
// --method k: the Theodorsen k-method (full C(k)) on the linear beam over [flutter].k_range.
// Optional [flutter] table: range = [V_lo, V_hi] (m/s; default the [continuation] range when its
// parameter is V), points (200), k_range = [k_lo, k_hi] (default [0.05, 3]).
// Writes DIR/vg.csv, DIR/flutter.json, DIR/vg.png/.svg and DIR/vf.png/.svg (tools/plot/plot_vg.py).
// Exit codes: 0 done (with or without a flutter point in range), 2 bad input (nothing written).
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct FlutterOptions {
  std::string case_file;
  std::string out_dir;           ///< "" = runs/<case name>-flutter
  std::vector<std::string> set;  ///< --set NAME=VALUE
  std::string method = "state_space";  ///< "state_space" | "k"
  std::string units;             ///< "" = the case's [plot] units; "si" | "imperial"
  bool quiet = false;
  bool force = false;  ///< --force: replace same-named files in a directory not aerobif's
  bool plot = true;
  std::vector<std::string> argv;
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_flutter(const FlutterOptions& options);

}  // namespace aerobif
