#include "cont/equilibrium_continuer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "cont/locate.hpp"
#include "cont/test_functions.hpp"

namespace cont {
namespace {
/// Adds the seconds elapsed in its scope to a counter.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& sink) : sink_(sink), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  double& sink_;
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace

BranchStart start_from_guess(const EquilibriumProblem& prob, const Vec& u_guess,
                             const Settings& s) {
  const int n = prob.n();
  if (u_guess.size() != n) throw StartError("start: the guess has the wrong number of states");
  Vec y(n + 1);
  y.head(n) = u_guess;
  y[n] = prob.base_params()[prob.free()];
  const NewtonResult r = newton_at_fixed_parameter(prob, y, s);
  if (!r.converged)
    throw StartError(fmt::format("start: Newton did not converge at p = {:.10g} ({}; |f| = {:.3g})",
                                 y[n], r.reason, r.residual));
  const Mat J = prob.state_jacobian(y);
  Eigen::PartialPivLU<Mat> lu(J);
  const double rcond = lu.rcond();
  if (!(rcond > 1e-13))
    throw StartError(fmt::format(
        "start: the Jacobian is singular at p = {:.10g} (reciprocal condition {:.2g}); start at "
        "another parameter value",
        y[n], rcond));
  Vec e = Vec::Zero(n + 1);
  e[n] = 1.0;
  BranchStart start;
  start.y = y;
  if (!branch_tangent(prob, y, e, start.t))
    throw StartError("start: no tangent to the branch (singular bordered Jacobian)");
  if (start.t[n] < 0) start.t = -start.t;
  return start;
}

EquilibriumContinuer::EquilibriumContinuer(const EquilibriumProblem& prob, const Settings& s,
                                           Labeler& labels, BranchStart start, int branch_id,
                                           SpecialHook hook)
    : prob_(prob), s_(s), labels_(labels), hook_(std::move(hook)), y_(std::move(start.y)),
      t_(std::move(start.t)), ds_(std::abs(s.ds)) {
  if (!(s_.ds_min > 0) || !(s_.ds_max >= s_.ds_min))
    throw std::invalid_argument("settings: need 0 < ds_min <= ds_max");
  ds_ = std::clamp(ds_, s_.ds_min, s_.ds_max);
  branch_.id = branch_id;
  branch_.from = start.from;
  branch_.free_param = prob.free();
  Point first = make_point(y_, t_, 0, false, &spec_);
  tests_ = tests_at(y_, t_, spec_);
  if (!start.start_label.empty()) {
    first.label = start.start_label;
    first.type = start.start_type;
    skip_events_ = true;
  }
  branch_.points.push_back(std::move(first));
}

Point EquilibriumContinuer::make_point(const Vec& y, const Vec& t, int iterations,
                                       bool with_vectors, Spectrum* spectrum_out) const {
  const int n = prob_.n();
  Point pt;
  pt.u = y.head(n);
  pt.p = y[n];
  pt.tangent = t;
  pt.newton_iterations = iterations;
  Spectrum spec = compute_spectrum(prob_.state_jacobian(y), with_vectors);
  pt.eigenvalues = spec.values;
  pt.n_unstable = count_unstable(spec, s_.stability_tolerance);
  pt.stable = pt.n_unstable == 0;
  if (spectrum_out) *spectrum_out = std::move(spec);
  return pt;
}

EquilibriumContinuer::Tests EquilibriumContinuer::tests_at(const Vec& y, const Vec& t,
                                                           const Spectrum& spec) const {
  Tests out;
  out.lp = t[prob_.n()];
  out.bp_sign = s_.detect.BP ? branch_determinant_sign(prob_, y, t) : 1;
  out.n_unstable = count_unstable(spec, s_.stability_tolerance);
  out.n_unstable_complex =
      count_unstable_complex(spec, s_.stability_tolerance, s_.hopf_omega_tolerance);
  return out;
}

void EquilibriumContinuer::add_special(PointType type, const StepPoint& at,
                                       const Interval& bracket, bool converged,
                                       const std::string& note,
                                       std::optional<Complex> hopf_lambda) {
  const int n = prob_.n();
  SpecialPoint sp;
  sp.type = type;
  Spectrum spec;
  sp.point = make_point(at.y, at.t, at.iterations, true, &spec);
  sp.point.arclength = arclength_ + (at.y - y_).norm();
  sp.bracket = bracket;
  sp.located = converged ? Located::converged : Located::guess;
  sp.note = note;
  const Mat J = prob_.state_jacobian(at.y);
  if (type == PointType::HB && hopf_lambda) {
    // The critical pair: the eigenvalue (Im > 0) nearest the tracked one.
    int best = -1;
    double dmin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < spec.values.size(); ++i) {
      if (spec.values[i].imag() <= 0) continue;
      const double d = std::abs(spec.values[i] - *hopf_lambda);
      if (d < dmin) dmin = d, best = i;
    }
    if (best < 0 || spec.values[best].imag() <= s_.hopf_omega_tolerance * spec.scale)
      return;  // the crossing pair is real here: a neutral saddle, not a Hopf point
    sp.omega = spec.values[best].imag();
    sp.critical_vectors = refine_eigenvector(J, Complex(0.0, sp.omega), spec.vectors.col(best));
  } else if (type == PointType::LP) {
    int best = 0;
    for (int i = 1; i < spec.values.size(); ++i)
      if (std::abs(spec.values[i]) < std::abs(spec.values[best])) best = i;
    sp.critical_vectors = refine_eigenvector(J, 0.0, spec.vectors.col(best));
  }
  const auto [label, ordinal] = labels_.next(type);
  sp.label = label;
  sp.ordinal = ordinal;
  if (hook_) hook_(sp);
  sp.point.label = sp.label;
  sp.point.type = type;
  sp.row = branch_.points.size();
  branch_.points.push_back(sp.point);
  branch_.special.push_back(std::move(sp));
  (void)n;
}

bool EquilibriumContinuer::handle_events(const StepPoint& p0, const Tests& t0,
                                         const Spectrum& spec0, const StepPoint& p1,
                                         const Tests& t1, const Spectrum& spec1,
                                         bool& leaves_bounds) {
  const int n = prob_.n();
  const bool at_min_step = ds_ <= 2.0 * s_.ds_min;
  struct Found {
    PointType type;
    LocateResult where;
    std::string note;
    std::optional<Complex> lambda;
  };
  std::vector<Found> found;

  const int dcomplex = t1.n_unstable_complex - t0.n_unstable_complex;
  if (s_.detect.HB && std::abs(dcomplex) > 2 && !at_min_step) return false;  // two pairs: split
  if (s_.detect.HB && dcomplex != 0) {
    const double floor = s_.hopf_omega_tolerance * std::max(spec0.scale, spec1.scale);
    const double re_thr = s_.stability_tolerance * std::max(spec0.scale, spec1.scale);
    std::optional<Complex> z0 = crossing_eigenvalue(spec0, spec1, floor, re_thr);
    if (!z0) {  // no matched crossing: follow the complex eigenvalue nearest the axis
      double best = std::numeric_limits<double>::infinity();
      for (const Complex& z : spec0.values)
        if (z.imag() > floor && std::abs(z.real()) < best) best = std::abs(z.real()), z0 = z;
    }
    if (z0) {
      HopfTracker track(*z0);
      double tau0 = z0->real();
      double tau1 = HopfTracker(*z0)(spec1);
      // A point within the stability tolerance of the axis is counted stable: if a step landed
      // on the crossing, that point is the Hopf point.
      const double thr = s_.stability_tolerance * std::max(spec0.scale, spec1.scale);
      if ((tau0 > 0) == (tau1 > 0)) {
        if (std::abs(tau0) <= thr) tau0 = 0.0;
        else if (std::abs(tau1) <= thr) tau1 = 0.0;
      }
      if (tau0 == 0.0 || tau1 == 0.0 || (tau0 > 0) != (tau1 > 0)) {
        LocateResult r = locate_zero(prob_, s_, p0, p1, tau0, tau1, [&](const StepPoint& q) {
          return track(compute_spectrum(prob_.state_jacobian(q.y)));
        });
        found.push_back({PointType::HB, r, "", track.current()});
      }
    }
    // The count of unstable complex eigenvalues changed but no tracked eigenvalue changed sign:
    // the step was too long to match eigenvalues across it (two pairs close together, as the
    // HGW's torsion and bending pairs at βη = 2). A shorter step resolves it.
    if (found.empty() && !at_min_step) return false;
  }
  if (s_.detect.LP && (t0.lp > 0) != (t1.lp > 0)) {
    LocateResult r = locate_zero(prob_, s_, p0, p1, t0.lp, t1.lp,
                                 [&](const StepPoint& q) { return q.t[n]; });
    found.push_back({PointType::LP, r, "", std::nullopt});
  }
  if (s_.detect.BP && t0.bp_sign != t1.bp_sign) {
    BranchPointTest psi(prob_, p1.y, p1.t);
    const double f0 = psi(p0.y, p0.t), f1 = psi(p1.y, p1.t);
    if ((f0 > 0) != (f1 > 0)) {
      LocateResult r = locate_zero(prob_, s_, p0, p1, f0, f1,
                                   [&](const StepPoint& q) { return psi(q.y, q.t); });
      found.push_back({PointType::BP, r, "", std::nullopt});
    }
  }
  for (double v : s_.at) {
    const double a = p0.y[n] - v, b = p1.y[n] - v;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      LocateResult r = locate_zero(prob_, s_, p0, p1, a, b,
                                   [&](const StepPoint& q) { return q.y[n] - v; });
      found.push_back({PointType::UZ, r, "", std::nullopt});
    }
  }
  leaves_bounds = p1.y[n] > s_.p_max || p1.y[n] < s_.p_min;
  std::optional<LocateResult> end;
  if (leaves_bounds) {
    const double bound = p1.y[n] > s_.p_max ? s_.p_max : s_.p_min;
    end = locate_zero(prob_, s_, p0, p1, p0.y[n] - bound, p1.y[n] - bound,
                      [&](const StepPoint& q) { return q.y[n] - bound; });
    // Special points beyond the bound are not part of the branch.
    std::erase_if(found, [&](const Found& f) { return f.where.point.s > end->point.s; });
  }
  std::sort(found.begin(), found.end(),
            [](const Found& a, const Found& b) { return a.where.point.s < b.where.point.s; });
  for (const Found& f : found)
    add_special(f.type, f.where.point, f.where.bracket_p, f.where.converged, f.note, f.lambda);
  if (end) {
    add_special(PointType::EP, end->point, end->bracket_p, end->converged,
                "left the parameter range");
    branch_.stop_reason = "left the parameter range";
  }
  return true;
}

void EquilibriumContinuer::add_end(const std::string& note) {
  Point& last = branch_.points.back();
  if (!last.label.empty() && last.type == PointType::EP) return;
  SpecialPoint sp;
  sp.type = PointType::EP;
  const auto [label, ordinal] = labels_.next(PointType::EP);
  sp.label = label;
  sp.ordinal = ordinal;
  sp.point = last;
  sp.row = branch_.points.size() - 1;
  sp.bracket = {last.p, last.p};
  sp.note = note;
  if (!last.label.empty()) {  // the last row is another special point: add a separate EP row
    branch_.points.push_back(last);
    sp.row = branch_.points.size() - 1;
  }
  branch_.points.back().label = label;
  branch_.points.back().type = PointType::EP;
  sp.point = branch_.points.back();
  if (hook_) hook_(sp);
  branch_.special.push_back(std::move(sp));
}

void EquilibriumContinuer::stop(const std::string& reason, bool complete) {
  if (finished_) return;
  add_end(reason);
  branch_.complete = complete;
  branch_.stop_reason = reason;
  finished_ = true;
}

bool EquilibriumContinuer::advance() {
  if (finished_) return false;
  const int n = prob_.n();
  while (true) {
    if (ds_ < s_.ds_min * (1.0 - 1e-12)) {
      stop(fmt::format("step size fell below ds_min = {:g} at p = {:.10g}", s_.ds_min, y_[n]),
           false);
      return false;
    }
    Timings& tm = branch_.timings;
    std::optional<StepPoint> cand;
    {
      ScopedTimer timer(tm.corrector);
      cand = point_on_step(prob_, s_, y_, t_, ds_);
    }
    if (!cand || cand->t.dot(t_) < s_.min_tangent_cosine) {
      ds_ *= 0.5;
      continue;
    }
    Spectrum spec1;
    Point pt;
    {
      ScopedTimer timer(tm.spectrum);
      pt = make_point(cand->y, cand->t, cand->iterations, false, &spec1);
    }
    Tests t1;
    {
      ScopedTimer timer(tm.tests);
      t1 = tests_at(cand->y, cand->t, spec1);
    }
    bool leaves = false;
    const StepPoint p0{.y = y_, .t = t_, .s = 0.0, .iterations = 0};
    bool accepted = true;
    if (!skip_events_) {
      ScopedTimer timer(tm.locate);
      accepted = handle_events(p0, tests_, spec_, *cand, t1, spec1, leaves);
    }
    if (!accepted) {
      ds_ *= 0.5;
      continue;
    }
    skip_events_ = false;
    if (leaves) {
      finished_ = true;  // the EP at the bound was added by handle_events
      return false;
    }
    arclength_ += (cand->y - y_).norm();
    pt.arclength = arclength_;
    branch_.points.push_back(std::move(pt));
    y_ = cand->y;
    t_ = cand->t;
    tests_ = t1;
    spec_ = std::move(spec1);
    if (cand->iterations <= 3) ds_ = std::min(1.5 * ds_, s_.ds_max);
    else if (cand->iterations >= 7) ds_ = std::max(0.6 * ds_, s_.ds_min);
    if (static_cast<int>(branch_.points.size()) >= s_.max_points) {
      stop("max_points reached", true);
      return false;
    }
    return true;
  }
}

}  // namespace cont
