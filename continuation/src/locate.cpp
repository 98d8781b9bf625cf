#include "cont/locate.hpp"

#include <cmath>

namespace cont {

std::optional<StepPoint> point_on_step(const EquilibriumProblem& prob, const Settings& s,
                                       const Vec& y0, const Vec& t0, double step) {
  const Vec y_pred = y0 + step * t0;
  Vec y = y_pred;
  const NewtonResult r = correct_on_plane(prob, y, t0, y_pred, s);
  if (!r.converged) return std::nullopt;
  StepPoint out{.y = y, .t = Vec(), .s = step, .iterations = r.iterations};
  if (!branch_tangent(prob, y, t0, out.t)) out.t = t0;
  return out;
}

LocateResult locate_zero(const EquilibriumProblem& prob, const Settings& s, const StepPoint& p0,
                         const StepPoint& p1, double tau0, double tau1,
                         const std::function<double(const StepPoint&)>& tau) {
  const int n = prob.n();
  LocateResult res;
  double a = 0.0, fa = tau0, b = p1.s, fb = tau1;
  StepPoint pa = p0, pb = p1;
  const double tol = s.locate_tolerance * std::max(1.0, p1.y.lpNorm<Eigen::Infinity>());
  int side = 0;  // Illinois: which end was retained last
  if (tau0 == 0.0 || tau1 == 0.0) {  // a step landed exactly on the zero
    res.point = tau0 == 0.0 ? p0 : p1;
    res.bracket_s = {res.point.s, res.point.s};
    res.bracket_p = {res.point.y[n], res.point.y[n]};
    res.converged = true;
    return res;
  }
  for (res.iterations = 1; res.iterations <= s.max_locate_iterations; ++res.iterations) {
    if (std::abs(b - a) <= tol) {
      res.converged = true;
      break;
    }
    double c = b - fb * (b - a) / (fb - fa);
    // Safeguard: keep the trial point inside the bracket, away from its ends.
    const double lo = std::min(a, b), hi = std::max(a, b), w = hi - lo;
    if (!std::isfinite(c) || c <= lo + 1e-3 * w || c >= hi - 1e-3 * w) c = 0.5 * (a + b);
    auto pc = point_on_step(prob, s, p0.y, p0.t, c);
    if (!pc) {  // corrector failed inside the bracket: bisect instead
      c = 0.5 * (a + b);
      pc = point_on_step(prob, s, p0.y, p0.t, c);
      if (!pc) break;
    }
    const double fc = tau(*pc);
    if (fc == 0.0) {
      a = b = c;
      pa = pb = *pc;
      res.converged = true;
      break;
    }
    if ((fc > 0) == (fb > 0)) {  // c replaces b; a stays — halve fa if a was kept twice
      b = c, fb = fc, pb = *pc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {  // root between b and c: old b becomes a
      a = b, fa = fb, pa = pb;
      b = c, fb = fc, pb = *pc;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
  }
  // Report the end with the smaller |tau| (ties: b, the latest).
  res.point = std::abs(fa) < std::abs(fb) ? pa : pb;
  res.bracket_s = {std::min(a, b), std::max(a, b)};
  const double pa_v = pa.y[n], pb_v = pb.y[n];
  res.bracket_p = {std::min(pa_v, pb_v), std::max(pa_v, pb_v)};
  return res;
}

}  // namespace cont
