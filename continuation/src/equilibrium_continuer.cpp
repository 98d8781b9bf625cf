#include "cont/equilibrium_continuer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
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
    throw StartError(fmt::format("start: Newton did not converge at p = {:.10g} ({}{})", y[n], r.reason,
                                 std::isfinite(r.residual) ? fmt::format("; |f| = {:.3g}", r.residual) : ""));
  const Mat J = prob.state_jacobian(y);
  if (!J.allFinite())
    throw StartError(fmt::format("start: {} at p = {:.10g}", non_finite_entry("the Jacobian", J), y[n]));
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
  if ((start.t[n] < 0) != (s.ds < 0)) start.t = -start.t;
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
  progress_.push_back({y_[prob.n()], y_.head(prob.n()).norm(), 0.0});
}

std::string EquilibriumContinuer::stall_reason(double ds_used) {
  const int n = prob_.n();
  progress_.push_back({y_[n], y_.head(n).norm(), arclength_});
  // Only where the step has room to grow (a fixed step, ds_min = ds_max, is the user's choice).
  steps_at_min_ = ds_used <= 2.0 * s_.ds_min && s_.ds_max > 4.0 * s_.ds_min ? steps_at_min_ + 1 : 0;
  if (s_.min_step_patience > 0 && steps_at_min_ >= s_.min_step_patience)
    return fmt::format("the step stayed at ds_min = {:g} for {} steps at p = {:.10g} without recovering",
                       s_.ds_min, steps_at_min_, y_[n]);
  const int w = s_.stall_window;
  if (w < 2 || static_cast<int>(progress_.size()) <= w) return "";
  const std::size_t last = progress_.size() - 1;
  const Progress& a = progress_[last - static_cast<std::size_t>(w)];
  const Progress& m = progress_[last - static_cast<std::size_t>(w / 2)];
  const Progress& b = progress_[last];
  const double arc = b.s - a.s;
  const double dp = std::abs(b.p - a.p);
  const bool slowing = std::abs(b.p - m.p) < std::abs(m.p - a.p);
  const double u_start = std::max(1.0, progress_.front().u_norm);
  if (arc > 0 && dp <= s_.stall_fraction * arc && slowing && b.u_norm - a.u_norm >= 0.5 * arc &&
      b.u_norm >= 10.0 * u_start)
    return fmt::format("the parameter stalls at p = {:.10g} while |u| grows without bound (|u| = {:.3g}; p moved "
                       "{:.3g} over the last {} steps of arclength {:.3g}): a pole or a vertical asymptote of "
                       "the branch",
                       b.p, b.u_norm, dp, w, arc);
  return "";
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
    // The critical pair (classified as a Hopf pair by locate_hopf): the eigenvalue (Im > 0)
    // nearest the tracked one.
    int best = -1;
    double dmin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < spec.values.size(); ++i) {
      if (spec.values[i].imag() <= 0) continue;
      const double d = std::abs(spec.values[i] - *hopf_lambda);
      if (d < dmin) dmin = d, best = i;
    }
    if (best < 0) return;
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

bool EquilibriumContinuer::satisfies_condition(double tau, double tau0, double tau1,
                                               double floor) const {
  return std::abs(tau) <= s_.located_test_fraction * std::max(std::abs(tau0), std::abs(tau1)) + floor;
}

std::optional<EquilibriumContinuer::HopfFound> EquilibriumContinuer::locate_hopf(
    const StepPoint& p0, const StepPoint& p1, const PairCrossing& c, double threshold) {
  PairTracker track(c.za, c.zb);
  double tau0 = c.sum0, tau1 = c.sum1;
  // An end within the stability tolerance of the axis counts as stable: if a step landed on the
  // crossing, that end is the Hopf point.
  if ((tau0 > 0) == (tau1 > 0)) {
    if (std::abs(tau0) <= threshold) tau0 = 0.0;
    else if (std::abs(tau1) <= threshold) tau1 = 0.0;
  }
  if (!(tau0 == 0.0 || tau1 == 0.0 || (tau0 > 0) != (tau1 > 0))) return std::nullopt;
  const LocateResult r = locate_zero(prob_, s_, p0, p1, tau0, tau1, [&](const StepPoint& q) {
    return track(compute_spectrum(prob_.state_jacobian(q.y)).values);
  });
  // Classify at the located point: the pair nearest the tracked one, complex (Hopf) or real
  // (neutral saddle), judged against its own round-off.
  const Mat J = prob_.state_jacobian(r.point.y);
  const Spectrum spec = compute_spectrum(J, true);
  PairTracker at(track.a(), track.b());
  const double tau = at(spec.values);
  const double eig_round_off = std::numeric_limits<double>::epsilon() * spec.norm;
  if (!satisfies_condition(tau, c.sum0, c.sum1, threshold)) {
    branch_.warnings.push_back(fmt::format(
        "near p = {:.10g} a pair of eigenvalues changed sides of the imaginary axis without "
        "crossing it (mean real part {:.3g} at the located point): no Hopf point reported",
        r.point.y[prob_.n()], tau));
    return std::nullopt;
  }
  const int i = at.index();
  const Complex lambda = spec.values[i];
  if (lambda.imag() <= 0.0) return std::nullopt;  // a real pair ±μ: a neutral saddle
  const double kappa = eigenvalue_condition(J, lambda, spec.vectors.col(i));
  if (!(lambda.imag() > s_.hopf_omega_accuracy_factor * kappa * eig_round_off))
    return std::nullopt;  // ω is round-off: the pair is real (neutral saddle or BT)
  return HopfFound{r, lambda};
}

bool EquilibriumContinuer::hides_double_crossing(const StepPoint& p0, const StepPoint& p1,
                                                 const Spectrum& spec1,
                                                 const EigenMatch& match) const {
  const CVec& v0 = spec_.values;
  const double h = (p1.y - p0.y).norm();
  const bool have_prev = prev_values_.size() == v0.size() && prev_step_ > 0.0;
  const double thr = s_.stability_tolerance * std::max(spec_.scale, spec1.scale);
  // dJ/ds at both ends, by a forward difference along the tangent; computed only when needed.
  Mat J0, J1, dJ0, dJ1;
  auto slopes_ready = [&] {
    if (dJ0.size()) return;
    const double e0 = std::sqrt(std::numeric_limits<double>::epsilon()) *
                      std::max(1.0, p0.y.lpNorm<Eigen::Infinity>());
    const double e1 = std::sqrt(std::numeric_limits<double>::epsilon()) *
                      std::max(1.0, p1.y.lpNorm<Eigen::Infinity>());
    J0 = prob_.state_jacobian(p0.y);
    J1 = prob_.state_jacobian(p1.y);
    dJ0 = (prob_.state_jacobian(p0.y + e0 * p0.t) - J0) / e0;
    dJ1 = (prob_.state_jacobian(p1.y + e1 * p1.t) - J1) / e1;
  };
  for (int i = 0; i < v0.size(); ++i) {
    if (v0[i].imag() < 0.0) continue;  // one of each conjugate pair
    const double b = v0[i].real(), c = spec1.values[match.to[i]].real();
    if (std::abs(b) <= thr || std::abs(c) <= thr) continue;  // neutral modes: round-off
    if ((b > 0) != (c > 0)) {  // a crossing in the step: does it hide two more?
      slopes_ready();
      if (cubic_near_axis(b, eigenvalue_real_slope(J0, dJ0, v0[i]), h, c,
                          eigenvalue_real_slope(J1, dJ1, spec1.values[match.to[i]])))
        return true;
      continue;
    }
    const double a = have_prev ? prev_values_[i].real() : b;
    if (have_prev && std::abs(a) > thr && (a > 0) == (b > 0) &&
        extremum_near_axis(-prev_step_, a, b, h, c))
      return true;
    // Within its own motion of the axis: ask the eigenvalue's derivatives.
    if (std::min(std::abs(b), std::abs(c)) > std::abs(c - b) + std::abs(b - a)) continue;
    slopes_ready();
    const double d0 = eigenvalue_real_slope(J0, dJ0, v0[i]);
    const double d1 = eigenvalue_real_slope(J1, dJ1, spec1.values[match.to[i]]);
    if (cubic_near_axis(b, d0, h, c, d1)) return true;
  }
  return false;
}

bool EquilibriumContinuer::handle_events(const StepPoint& p0, const Tests& t0,
                                         const Spectrum& spec0, const StepPoint& p1,
                                         const Tests& t1, const Spectrum& spec1,
                                         const EigenMatch& match, bool& leaves_bounds) {
  const int n = prob_.n();
  const bool at_min_step = ds_ <= 2.0 * s_.ds_min;
  struct Found {
    PointType type;
    LocateResult where;
    std::string note;
    std::optional<Complex> lambda;
  };
  std::vector<Found> found;

  const bool lp_change = s_.detect.LP && (t0.lp > 0) != (t1.lp > 0);
  const bool bp_change = s_.detect.BP && t0.bp_sign != t1.bp_sign;
  if (s_.detect.HB) {
    const double thr = s_.stability_tolerance * std::max(spec0.scale, spec1.scale);
    // Every pair whose mean real part changes sides; a saddle that stays a saddle is a neutral
    // saddle, never a Hopf point.
    std::vector<PairCrossing> crossings = pair_crossings(spec0.values, spec1.values, match, thr);
    // Parity check of the tracking: the raw sign changes of the pair sums must flip the sign of
    // the bialternate product as often as it flips; otherwise eigenvalues were mismatched.
    const std::size_t raw = pair_crossings(spec0.values, spec1.values, match, 0.0).size();
    const int h0 = bialternate_sign(spec0.values, 0.0), h1 = bialternate_sign(spec1.values, 0.0);
    const bool parity_ok = h0 == 0 || h1 == 0 || ((h0 != h1) == (raw % 2 == 1));
    std::erase_if(crossings, [](const PairCrossing& c) { return c.saddle_throughout; });
    const bool ambiguous = std::any_of(crossings.begin(), crossings.end(),
                                       [](const PairCrossing& c) { return c.ambiguous; });
    if (!at_min_step && (!parity_ok || ambiguous || crossings.size() > 1)) return false;
    // A pair's worth of stability changed with no pair crossing and no fold or branch point:
    // the step is too long to match eigenvalues across it.
    if (!at_min_step && crossings.empty() && std::abs(t1.n_unstable - t0.n_unstable) >= 2 &&
        !lp_change && !bp_change)
      return false;
    if (!at_min_step && crossings.size() <= 1 && guard_halvings_ < s_.extremum_guard_halvings &&
        hides_double_crossing(p0, p1, spec1, match)) {
      ++guard_halvings_;
      return false;
    }
    for (const PairCrossing& c : crossings)
      if (auto h = locate_hopf(p0, p1, c, thr))
        found.push_back({PointType::HB, h->where, "", h->lambda});
  }
  auto unmet = [&](PointType type, double p, double tau) {
    branch_.warnings.push_back(fmt::format(
        "near p = {:.10g} the {} test function changed sign without vanishing ({:.3g} at the "
        "located point): a jump, not reported as a {}",
        p, to_string(type), tau, to_string(type)));
  };
  if (lp_change) {
    LocateResult r = locate_zero(prob_, s_, p0, p1, t0.lp, t1.lp,
                                 [&](const StepPoint& q) { return q.t[n]; });
    if (satisfies_condition(r.point.t[n], t0.lp, t1.lp, 0.0))
      found.push_back({PointType::LP, r, "", std::nullopt});
    else
      unmet(PointType::LP, r.point.y[n], r.point.t[n]);
  }
  if (bp_change) {
    BranchPointTest psi(prob_, p1.y, p1.t);
    const double f0 = psi(p0.y, p0.t), f1 = psi(p1.y, p1.t);
    if ((f0 > 0) != (f1 > 0)) {
      LocateResult r = locate_zero(prob_, s_, p0, p1, f0, f1,
                                   [&](const StepPoint& q) { return psi(q.y, q.t); });
      const double f = psi(r.point.y, r.point.t);
      if (satisfies_condition(f, f0, f1, 0.0))
        found.push_back({PointType::BP, r, "", std::nullopt});
      else
        unmet(PointType::BP, r.point.y[n], f);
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
    EigenMatch match;
    {
      ScopedTimer timer(tm.tests);
      match = match_eigenvalues(spec_.values, spec1.values, s_.eigen_match_margin);
    }
    if (!skip_events_) {
      ScopedTimer timer(tm.locate);
      accepted = handle_events(p0, tests_, spec_, *cand, t1, spec1, match, leaves);
    }
    if (!accepted) {
      ds_ *= 0.5;
      continue;
    }
    skip_events_ = false;
    guard_halvings_ = 0;
    if (leaves) {
      finished_ = true;  // the EP at the bound was added by handle_events
      return false;
    }
    const double h = (cand->y - y_).norm();
    arclength_ += h;
    pt.arclength = arclength_;
    branch_.points.push_back(std::move(pt));
    // The guard's third point: this point's eigenvalues in the order of the candidate's.
    prev_values_.resize(spec_.values.size());
    for (int i = 0; i < spec_.values.size(); ++i) prev_values_[match.to[i]] = spec_.values[i];
    prev_step_ = h;
    y_ = cand->y;
    t_ = cand->t;
    tests_ = t1;
    spec_ = std::move(spec1);
    const double ds_used = ds_;
    if (cand->iterations <= 3) ds_ = std::min(1.5 * ds_, s_.ds_max);
    else if (cand->iterations >= 7) ds_ = std::max(0.6 * ds_, s_.ds_min);
    if (const std::string why = stall_reason(ds_used); !why.empty()) {
      stop(why, false);  // not an end of the branch: a warning, the run is partial
      return false;
    }
    if (static_cast<int>(branch_.points.size()) >= s_.max_points) {
      stop("max_points reached", true);
      return false;
    }
    return true;
  }
}

}  // namespace cont
