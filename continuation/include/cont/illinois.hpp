// Illinois regula falsi on a bracket [0, h] of a continuation step: superlinear, safeguarded by
// bisection, robust to a test function that cannot be evaluated at some trial point.
//
// `converged` says only that the bracket is narrow: a sign change across a pole or a jump of f
// closes in just as well. Whether the located point is a zero of f is the caller's question:
// f_s (and f_lo, f_hi) give the test function's values there, to be judged against f's own scale
// (is_zero_at).
#pragma once
#include <cmath>
#include <optional>

namespace cont {

struct IllinoisResult {
  double s = 0.0;       ///< the end of the final bracket with the smaller (weighted) |f|
  double lo = 0.0, hi = 0.0;  ///< final bracket
  bool converged = false;     ///< the bracket is narrower than tol (not: f is small there)
  int iterations = 0;
  double f_lo = std::nan(""), f_hi = std::nan("");  ///< f at lo and at hi (unweighted values)
  double f_s = std::nan("");                         ///< f at s
};

/// Whether the located point is a zero of f rather than a pole or a jump that changes f's sign:
/// |f(s)| at most `fraction` of `scale` (the size f has near the bracket, e.g. max |f| at the
/// step's ends). At a simple zero |f(s)| ≈ |f'|·(bracket width), far below its scale; across a
/// pole |f| grows as the bracket shrinks, across a jump it stays of the jump's size.
inline bool is_zero_at(const IllinoisResult& r, double scale, double fraction) {
  return std::isfinite(r.f_s) && std::abs(r.f_s) <= fraction * scale;
}

/// f(s) returns nullopt when the point at s cannot be computed. f(0) = f0 and f(h) = fh have
/// opposite signs (or one is zero).
template <class F>
IllinoisResult illinois(F&& f, double h, double f0, double fh, double tol, int max_iterations) {
  IllinoisResult r;
  // fa, fb: the values regula falsi works with (fa halved when the same end is kept twice);
  // va, vb: the true values at a and b.
  double a = 0.0, fa = f0, b = h, fb = fh;
  double va = f0, vb = fh;
  if (f0 == 0.0 || fh == 0.0) {
    r.s = r.lo = r.hi = f0 == 0.0 ? 0.0 : h;
    r.f_s = r.f_lo = r.f_hi = 0.0;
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
      fa = fb = va = vb = 0.0;
      r.converged = true;
      break;
    }
    if ((*fc > 0) == (fb > 0)) {
      b = c, fb = vb = *fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = b, fa = fb, va = vb;
      b = c, fb = vb = *fc;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
  }
  // Which end is returned is decided on the weighted values, as it always was (callers' results
  // unchanged); f_s is the true value there.
  const bool a_smaller = std::abs(fa) < std::abs(fb);
  r.s = a_smaller ? a : b;
  r.f_s = a_smaller ? va : vb;
  r.lo = std::min(a, b);
  r.hi = std::max(a, b);
  r.f_lo = a < b ? va : vb;
  r.f_hi = a < b ? vb : va;
  return r;
}

}  // namespace cont
