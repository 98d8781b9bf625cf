// Ipopt (interior point, gradient-based) on a FlutterDesign (`aerobif optimize`, method "ipopt").
// Gradients: dV_F/dθ from the Hopf sensitivities (implicit function theorem), dl1/dθ by central
// differences of re-solved Hopf points, the cost's exactly; the Hessian of the Lagrangian by
// limited-memory quasi-Newton (L-BFGS). The design is scaled to [0, 1] by the bounds; tol =
// `tolerance`, max_iter = max_evaluations. An evaluation that finds no flutter point is reported
// to Ipopt as an evaluation error (it shortens the step).
// Licence: Ipopt is EPL; this file (and the binary it is linked into) must not be combined with
// GPL code.
#pragma once
#include "aerobif/campaigns/optimize_problem.hpp"

namespace aerobif {

/// Minimises design.scaled_objective subject to the scaled constraints from design.start().
OptimizeOutcome run_ipopt(FlutterDesign& design, const OptimizeSpec& spec);

}  // namespace aerobif
