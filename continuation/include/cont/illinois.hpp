// Illinois regula falsi on a bracket [0, h] of a continuation step: superlinear, safeguarded by
// bisection, robust to a test function that cannot be evaluated at some trial point.
#pragma once
#include <cmath>
#include <optional>

namespace cont {

struct IllinoisResult {
  double s = 0.0;       ///< the end of the final bracket with the smaller |f|
  double lo = 0.0, hi = 0.0;  ///< final bracket
  bool converged = false;
  int iterations = 0;
};

/// f(s) returns nullopt when the point at s cannot be computed. f(0) = f0 and f(h) = fh have
/// opposite signs (or one is zero).
template <class F>
IllinoisResult illinois(F&& f, double h, double f0, double fh, double tol, int max_iterations) {
  IllinoisResult r;
  double a = 0.0, fa = f0, b = h, fb = fh;
  if (f0 == 0.0 || fh == 0.0) {
    r.s = r.lo = r.hi = f0 == 0.0 ? 0.0 : h;
    r.converged = true;
    return r;
  }
  int side = 0;
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    if (std::abs(b - a) <= tol) {
      r.converged = true;
      break;
    }
    double c = b - fb * (b - a) / (fb - fa);
    const double lo = std::min(a, b), hi = std::max(a, b), w = hi - lo;
    if (!std::isfinite(c) || c <= lo + 1e-3 * w || c >= hi - 1e-3 * w) c = 0.5 * (a + b);
    std::optional<double> fc = f(c);
    if (!fc) {
      c = 0.5 * (a + b);
      fc = f(c);
      if (!fc) break;
    }
    if (*fc == 0.0) {
      a = b = c;
      fa = fb = 0.0;
      r.converged = true;
      break;
    }
    if ((*fc > 0) == (fb > 0)) {
      b = c, fb = *fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = b, fa = fb;
      b = c, fb = *fc;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
  }
  r.s = std::abs(fa) < std::abs(fb) ? a : b;
  r.lo = std::min(a, b);
  r.hi = std::max(a, b);
  return r;
}

}  // namespace cont
