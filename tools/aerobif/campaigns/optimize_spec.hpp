// [optimize]: flutter-margin design optimisation (`aerobif optimize`), as read from a case file.
//
//   [optimize]
//   objective  = "max_flutter"      # or "min_cost"
//   method     = "bobyqa"           # "bobyqa" | "cobyla" (NLopt, derivative-free) | "ipopt" (gradients)
//   [optimize.design]               # design parameters: model parameters with bounds and a start
//   D_xi = { bounds = [6e5, 2e6], start = 9.871e5 }
//
// The flutter parameter is [continuation].parameter; [continuation].range bounds the one-parameter
// diagram that finds the first Hopf point when no warm start is available (or Newton fails).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace aerobif {

/// One design parameter: a model parameter varied within [lo, hi] from `start`.
struct DesignVariable {
  std::string name;
  double lo = 0.0, hi = 0.0;    ///< bounds (lo < hi), in the parameter's unit
  std::optional<double> start;  ///< default: the parameter's value in the case (after --set)
};

struct OptimizeSpec {
  bool present = false;
  /// "max_flutter": maximise the flutter (Hopf) value of the flutter parameter;
  /// "min_cost": minimise `cost` subject to V_F >= v_required.
  std::string objective = "max_flutter";
  /// min_cost: an expression of the design parameters (a table of weights in the case file becomes
  /// the weighted sum "w1*(name1) + w2*(name2) ...").
  std::string cost;
  std::optional<double> v_required;  ///< constraint V_F >= v_required (flutter parameter's unit)
  bool supercritical = false;        ///< constraint l1 <= l1_max at the flutter point
  double l1_max = 0.0;               ///< bound of that constraint (0: l1 < 0, supercritical)
  std::string method = "bobyqa";     ///< "bobyqa" | "cobyla" | "ipopt"
  /// Budget of design evaluations (Hopf points). BOBYQA with constraints (augmented Lagrangian)
  /// typically needs several hundred.
  int max_evaluations = 1000;
  /// Convergence: NLopt's step tolerance on the design scaled to [0, 1] by the bounds; Ipopt's
  /// `tol` (scaled KKT error).
  double tolerance = 1e-6;
  /// Finite-difference step of dl1/dθ (ipopt with supercritical), relative to the bound width.
  double l1_fd_step = 1e-4;
  std::vector<DesignVariable> design;  ///< in file order
};

}  // namespace aerobif
