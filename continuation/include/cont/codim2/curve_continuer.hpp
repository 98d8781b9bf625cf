// Pseudo-arclength continuation of a two-parameter curve (fold or Hopf) with detection and
// location of its codimension-2 points. The same Keller predictor–corrector as for equilibria,
// on a CurveProblem; test functions come from the problem (CurveTest), located by Illinois
// regula falsi in arclength. Stops at parameter bounds, at terminal points (BT on a Hopf curve),
// on return to the start (closed curve), at max_points or when the step falls below ds_min.
#pragma once
#include <functional>
#include <memory>

#include "cont/codim2/curve.hpp"

namespace cont {

struct CurveSettings {
  double ds = 0.01;
  double ds_min = 1e-7;
  double ds_max = 0.1;
  int max_points = 400;
  double pa_min = -1e300, pa_max = 1e300;
  double pb_min = -1e300, pb_max = 1e300;
  double tolerance = 1e-10;        ///< Newton: |Δz|∞ ≤ tolerance·max(1, |z|∞)
  int max_newton_iterations = 10;
  double locate_tolerance = 1e-11; ///< arclength bracket width (relative to max(1, |z|∞))
  int max_locate_iterations = 60;
  double min_tangent_cosine = 0.8;
  /// A sign change located by Illinois is a zero (BT, CP, GH) only if |f| there is at most this
  /// fraction of max |f| at the step's ends: at a simple zero |f| ≈ |f'|·(bracket width), orders
  /// of magnitude below, even with the ~1e-5 noise of a finite-difference l1; across a pole (l1 at
  /// a zero-Hopf point) |f| grows as the bracket shrinks, across a jump it keeps the jump's size.
  double zero_fraction = 1e-2;
  /// A located spectral event (ZH, HH) is one only if its defect (CurveTest::defect: the critical
  /// eigenvalue's distance from the axis, relative to the spectrum's scale) is at most this: a
  /// located crossing sits at the count's axis (SpectrumTolerances::real = 1e-9) or closer; where
  /// two eigenvalues off the axis collide, the defect is the collision's |λ|, a fair part of the
  /// spectrum.
  double axis_fraction = 1e-6;
};

/// Observer of a running curve: after each accepted point, and to ask for a clean stop.
struct CurveObserver {
  std::function<void(const Curve&)> on_point;
  std::function<bool()> interrupted;
};

/// Follows the curve through the converged point z0 in one direction (sign +1: towards
/// increasing second parameter p_b where it moves, else increasing p_a; −1 the other way).
/// Labels are drawn from `labels` (BT1, GH1, …).
Curve follow_curve(CurveProblem& problem, const Vec& z0, int direction, const CurveSettings& s,
                   Labeler& labels, const CurveObserver& observer = {});

/// Both directions from z0, joined into one curve in arclength order (the start inside it).
Curve follow_curve_both_ways(CurveProblem& problem, const Vec& z0, const CurveSettings& s,
                             Labeler& labels, const CurveObserver& observer = {});

}  // namespace cont
