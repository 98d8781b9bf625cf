// Accurate location of a zero of a test function between two points of a branch.
//
// Points between y0 and y1 (one pseudo-arclength step h apart along the tangent t0 of y0) are
// parametrised by s ∈ [0, h]: predictor y0 + s·t0, corrected on the plane through it normal to
// t0. The test function is then a smooth scalar function of s, and Illinois regula falsi
// (superlinear, safeguarded by bisection) shrinks the bracket — AUTO's secant location of
// special points, with the bracket kept so the result reports how well it is known.
#pragma once
#include <functional>
#include <optional>

#include "cont/equilibrium_problem.hpp"
#include "cont/point.hpp"

namespace cont {

/// A point of the step, corrected, with its tangent.
struct StepPoint {
  Vec y;
  Vec t;
  double s = 0.0;
  int iterations = 0;  ///< Newton iterations of the corrector
};

struct LocateResult {
  StepPoint point;
  Interval bracket_s;  ///< final bracket in s
  Interval bracket_p;  ///< the same bracket in the free parameter
  bool converged = false;
  int iterations = 0;
};

/// Corrected point at arclength s along the step from (y0, t0); nullopt when Newton fails.
std::optional<StepPoint> point_on_step(const EquilibriumProblem& prob, const Settings& s,
                                       const Vec& y0, const Vec& t0, double step);

/// Finds s* ∈ (0, h) with tau(point(s*)) = 0, given tau0 = tau(y0) and tau1 = tau(y1) of
/// opposite signs. The bracket is shrunk to locate_tolerance·max(1, |y|∞) in s.
LocateResult locate_zero(const EquilibriumProblem& prob, const Settings& s, const StepPoint& p0,
                         const StepPoint& p1, double tau0, double tau1,
                         const std::function<double(const StepPoint&)>& tau);

}  // namespace cont
