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

#include <cont/codim2/curve_continuer.hpp>
#include <cont/settings.hpp>

#include "aerobif/campaigns/optimize_spec.hpp"
#include "aerobif/input/plot_settings.hpp"

namespace aerobif {

/// [model]: a user-defined model (states, parameters, equations) or a built-in one.
struct ModelSpec {
  std::string builtin;                                     ///< "" for a user-defined model
  std::vector<std::string> states;                         ///< user-defined only
  std::vector<std::pair<std::string, double>> parameters;  ///< [model.parameters], in file order
  std::vector<std::pair<std::string, std::string>> equations;  ///< user-defined only
  /// [model.options] (built-in models): name → value as TOML text.
  std::vector<std::pair<std::string, std::string>> options;
  /// One entry of [model.monitors] (user-defined only): `name = "expression"` or
  /// `name = { expression = "...", unit = "m" }`; key: the case-file key of the expression text.
  struct Monitor {
    std::string name, expression, unit, key;
  };
  std::vector<Monitor> monitors;  ///< [model.monitors], in name order (a TOML table has no order)
  /// [model.units] (user-defined only): state, parameter or monitor name → unit ("m", "rad").
  std::vector<std::pair<std::string, std::string>> units;
};

/// [continuation]
struct ContinuationSpec {
  std::string parameter;
  double lo = 0.0, hi = 0.0;                      ///< range
  std::vector<std::pair<std::string, double>> start;  ///< state → guess; empty: all zeros
  cont::Settings settings;                         ///< ds (> 0 here), ds_min, ds_max, max_points, tolerance, at
  /// direction = "up" | "down", or the sign of ds [AUTO: sign of DS]: +1 up, −1 down (the run
  /// starts at range[1] and goes towards range[0]), 0 not given (up from the start guess, both
  /// ways from `--from LABEL`).
  int direction = 0;
};

/// [continuation.periodic] (read and validated now; used by periodic-orbit continuation)
struct PeriodicSpec {
  bool enabled = true;
  int ntst = 40;
  int ncol = 4;
  int max_points = 200;
  std::optional<std::pair<double, double>> range;
  /// Steps in the periodic arclength norm ∫|u|²dt + T² + p² [DS, DSMIN, DSMAX]; unset = derived
  /// per run from the branch's own scale (see default_periodic_steps in lco_runs.hpp).
  std::optional<double> ds, ds_min, ds_max;
  /// direction = "up" | "down", or the sign of ds: the way a branch from a saved orbit
  /// (`--from LABEL`) or a simulated cycle (`--from SIM_RUN`) is continued; 0 = both ways.
  /// Branches from Hopf points go where the cycles are (the first Lyapunov coefficient says).
  int direction = 0;
};

// [plot]: PlotSpec in plot_settings.hpp

// ---- [simulate] (aerobif simulate) -------------------------------------------------------------
/// [simulate]: direct time integration of the model with CVODE (`aerobif simulate`).
struct SimulateSpec {
  bool present = false;     ///< the table is in the file (or was created by --set simulate.KEY)
  double t_end = 0.0;       ///< final time [s for built-in models; the model's unit otherwise]; > 0
  double dt_output = 0.0;   ///< spacing of the output samples; 0 = t_end/2000
  /// Initial state (state → value; all states or none). With `perturb`: the Newton guess.
  std::vector<std::pair<std::string, double>> initial;
  /// Start from the equilibrium at the case's parameters plus perturb·d, d the real eigenvector
  /// of the rightmost eigenvalue of ∂f/∂u there (largest component 1).
  std::optional<double> perturb;
  double rtol = 1e-8;       ///< CVODE relative tolerance (cont::IntegrateOptions)
  double atol = 1e-10;      ///< CVODE absolute tolerance
  std::string method = "bdf";  ///< "bdf" (stiff) | "adams" (non-stiff)
  double max_step = 0.0;    ///< largest internal step; 0 = no limit
  long max_steps = 1'000'000;  ///< budget of internal steps over the run
};
/// What a case file is read for: `diagram` needs [continuation]; `simulate` needs [simulate].
enum class CaseUse { diagram, simulate, flutter, sweep, optimize };
// ---- end [simulate] -----------------------------------------------------------------------------

// ---- [flutter] (aerobif flutter) ---------------------------------------------------------------
/// [flutter]: linear flutter analysis (`aerobif flutter`); every key optional.
struct FlutterSpec {
  bool present = false;
  std::optional<std::pair<double, double>> range;    ///< speeds [V_lo, V_hi] (m/s), 0 < lo < hi
  int points = 200;                                  ///< sweep points, 2 … 100000
  std::optional<std::pair<double, double>> k_range;  ///< k-method reduced frequencies, 0 < lo < hi
};
// ---- end [flutter] -----------------------------------------------------------------------------

// ---- [sweep] (aerobif sweep) -------------------------------------------------------------------
/// [sweep]: two-parameter curves of Hopf and fold points (`aerobif sweep`, mission.md "sweep.json").
struct SweepSpec {
  bool present = false;
  std::string parameter;               ///< the second parameter p_b (checked against the model later)
  double lo = 0.0, hi = 0.0;           ///< range of p_b: the curves' bounds
  std::vector<double> seeds;           ///< p_b values of extra one-parameter diagrams, in [lo, hi]
  /// family = { NAME = [values] }: one sweep per value (per combination, with several names).
  std::vector<std::pair<std::string, std::vector<double>>> family;
  /// Curve steps (ds, ds_min, ds_max, max_points, tolerance; defaults scaled to the ranges) and
  /// bounds ([continuation].range for p_a, range for p_b).
  cont::CurveSettings curve;
};
// ---- end [sweep] -------------------------------------------------------------------------------

struct CaseSpec {
  std::string path;  ///< the file as given
  std::string name;  ///< file stem: runs/<name> is the default run directory
  ModelSpec model;
  ContinuationSpec continuation;
  PeriodicSpec periodic;
  PlotSpec plot;
  bool has_continuation = true;  ///< false only for CaseUse::simulate without [continuation]
  SimulateSpec simulate;         ///< [simulate]
  FlutterSpec flutter;           ///< [flutter]
  SweepSpec sweep;               ///< [sweep]
  OptimizeSpec optimize;         ///< [optimize] (optimize_spec.hpp)
  /// Bare --set NAME=VALUE overrides: model parameters (checked against the model later).
  std::vector<std::string> set_parameters;
};

/// Reads and validates a case file; `overrides` are "NAME=VALUE" strings from --set (NAME a model
/// parameter or a dotted key such as continuation.ds; VALUE in TOML syntax).
/// `use` = simulate: [continuation] becomes optional and [simulate] (with t_end) required;
/// `use` = sweep: [sweep] is required.
CaseSpec read_case_file(const std::string& path, const std::vector<std::string>& overrides = {},
                        CaseUse use = CaseUse::diagram);

}  // namespace aerobif
