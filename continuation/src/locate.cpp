#include "cont/locate.hpp"

#include <map>

#include "cont/illinois.hpp"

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
  std::map<double, StepPoint> points{{0.0, p0}, {p1.s, p1}};
  auto f = [&](double step) -> std::optional<double> {
    auto pc = point_on_step(prob, s, p0.y, p0.t, step);
    if (!pc) return std::nullopt;
    const double v = tau(*pc);
    points[step] = std::move(*pc);
    return v;
  };
  const double tol = s.locate_tolerance * std::max(1.0, p1.y.lpNorm<Eigen::Infinity>());
  const IllinoisResult r = illinois(f, p1.s, tau0, tau1, tol, s.max_locate_iterations);
  LocateResult res;
  res.point = points.at(r.s);
  res.iterations = r.iterations;
  res.converged = r.converged;
  res.bracket_s = {r.lo, r.hi};
  const double plo = points.count(r.lo) ? points.at(r.lo).y[n] : res.point.y[n];
  const double phi = points.count(r.hi) ? points.at(r.hi).y[n] : res.point.y[n];
  res.bracket_p = {std::min(plo, phi), std::max(plo, phi)};
  return res;
}

}  // namespace cont
