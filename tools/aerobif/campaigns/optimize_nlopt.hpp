// NLopt's derivative-free optimisers on a FlutterDesign (`aerobif optimize`, method "bobyqa" or
// "cobyla").
//   bobyqa: Powell's BOBYQA (bound constraints, quadratic models). With constraints (v_required,
//           supercritical) it runs inside NLopt's augmented Lagrangian (AUGLAG), which adds them to
//           the objective as penalties with multiplier updates: several hundred evaluations where
//           COBYLA needs tens.
//   cobyla: Powell's COBYLA (linear approximations, inequality constraints directly).
// The design is scaled to [0, 1] by the bounds; the first trust region has radius 0.1 there; the
// run stops when a step falls below `tolerance` (xtol_abs) or after max_evaluations designs. An
// evaluation that finds no flutter point stops the run (NLopt's forced stop).
#pragma once
#include "aerobif/campaigns/optimize_problem.hpp"

namespace aerobif {

/// Minimises design.scaled_objective subject to the scaled constraints from design.start().
OptimizeOutcome run_nlopt(FlutterDesign& design, const OptimizeSpec& spec);

}  // namespace aerobif
