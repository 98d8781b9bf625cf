#include "cont/po/periodic_continuer.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "cont/illinois.hpp"
#include "cont/po/mesh_adapt.hpp"

namespace cont::po {
namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
/// Adds to `into`, when it goes out of scope, the wall time of its life and the problem's
/// phase times accrued meanwhile (the problem may serve other branches between two steps).
class BranchClock {
 public:
  BranchClock(const PeriodicProblem& prob, PeriodicTimings& into)
      : prob_(prob), into_(into), before_(prob.timings()), t0_(std::chrono::steady_clock::now()) {}
  ~BranchClock() {
    into_ += prob_.timings() - before_;
    into_.total += since(t0_);
  }
  BranchClock(const BranchClock&) = delete;
  BranchClock& operator=(const BranchClock&) = delete;

 private:
  const PeriodicProblem& prob_;
  PeriodicTimings& into_;
  PeriodicTimings before_;
  std::chrono::steady_clock::time_point t0_;
};
/// max over states of (max − min) over the nodes: the orbit's size.
double amplitude(const Orbit& o) {
  return (o.U.rowwise().maxCoeff() - o.U.rowwise().minCoeff()).maxCoeff();
}
/// ∫ (u − ū)·(v − v̄) dt of two orbits on one mesh: negative when one is (nearly) the other reflected
/// through its mean, i.e. the continuation has passed through zero amplitude.
double deviation_overlap(const Orbit& a, const Orbit& b, const CollocationScheme& cs) {
  Orbit da = a, db = b;
  da.U.colwise() -= Vec(a.U.rowwise().mean());
  db.U.colwise() -= Vec(b.U.rowwise().mean());
  return inner(da, db, cs);
}
/// d(t) = u(t) − u(t + ½) at K equal times: zero on an orbit that is a shorter one traced twice,
/// which is where a period-doubled branch meets its PD point.
Mat half_shift(const Orbit& o, const CollocationScheme& cs) {
  constexpr int K = 256;
  Mat d(o.n(), K);
  for (int k = 0; k < K; ++k) {
    const double t = double(k) / K;
    d.col(k) = evaluate(o, cs, t) - evaluate(o, cs, t + 0.5);
  }
  return d;
}
/// Where a branch passes through zero amplitude between amplitudes h0 (at p0) and −h1 (at p1): near
/// a Hopf or PD point p − p* ∝ amplitude², so p* follows from the parabola through both points.
double zero_amplitude_parameter(double p0, double h0, double p1, double h1) {
  const double d = h0 * h0 - h1 * h1;
  if (std::abs(d) < 1e-3 * (h0 * h0 + h1 * h1)) return p0 + (p1 - p0) * h0 / (h0 + h1);
  return p0 + (p1 - p0) / d * h0 * h0;
}
/// (p, T, max and min of every state over the orbit): where the branch is, for recognising a return.
Vec signature(const Orbit& o) {
  const int n = o.n();
  Vec s(2 + 2 * n);
  s[0] = o.p;
  s[1] = o.T;
  s.segment(2, n) = o.U.rowwise().maxCoeff();
  s.segment(2 + n, n) = o.U.rowwise().minCoeff();
  return s;
}
/// The error figure of a Floquet computation: the distance to 1 of the multiplier nearest it (one is
/// exactly 1). Not f.trivial_error itself: near a Hopf point a second multiplier is close to 1 and
/// may be the one flagged trivial, which is then off by that multiplier's own distance from 1.
double multiplier_error(const FloquetResult& f) {
  double e = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.multipliers.size(); ++i) e = std::min(e, std::abs(f.multipliers[i] - 1.0));
  return e;
}
/// Nearest non-trivial multiplier of `f` to z.
int nearest(const FloquetResult& f, Complex z) {
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.multipliers.size(); ++i) {
    if (i == f.trivial) continue;
    const double e = std::abs(f.multipliers[i] - z);
    if (e < d) d = e, best = i;
  }
  return best;
}
}  // namespace

PeriodicStart start_from_hopf(const PeriodicProblem& prob, const Vec& u, double p, double omega,
                              const CVec& q, const PeriodicSettings& s, const std::string& label) {
  PeriodicStart st;
  Orbit& o = st.orbit;
  o.mesh = uniform_mesh(s.ntst);
  o.m = s.ncol;
  o.U = u.replicate(1, s.ntst * s.ncol + 1);
  o.T = 2.0 * M_PI / omega;
  o.p = p;
  Orbit& t = st.tangent;
  t = o;
  for (int c = 0; c < o.nodes(); ++c) {
    const int j = std::min(c / o.m, s.ntst - 1);
    const double tt = o.mesh[j] + (c - j * o.m) * o.h(j) / o.m;
    t.U.col(c) = q.real() * std::cos(2 * M_PI * tt) - q.imag() * std::sin(2 * M_PI * tt);
  }
  t.T = 0.0;
  t.p = 0.0;
  const double nrm = std::sqrt(prob.norm2(t));
  t.U /= nrm;
  st.reference = t;  // the constant orbit has no derivative: fix the phase against the tangent
  st.from = label;
  st.start_label = label;
  st.start_type = PointType::HB;
  return st;
}

PeriodicContinuer::PeriodicContinuer(const PeriodicProblem& prob, const PeriodicSettings& s,
                                     Labeler& labels, PeriodicStart start, int branch_id)
    : prob_(prob), s_(s), labels_(labels), ds_(std::clamp(std::abs(s.ds), s.ds_min, s.ds_max)) {
  const BranchClock clock(prob_, branch_.timings);
  branch_.id = branch_id;
  branch_.from = start.from;
  branch_.free_param = prob.free();
  cur_.orbit = std::move(start.orbit);
  cur_.tangent = std::move(start.tangent);
  cycle_side_ = start.cycle_side;
  hopf_p_ = cur_.orbit.p;
  hopf_p_uncertainty_ = start.p_uncertainty;
  reference_ = std::move(start.reference);
  period_limit_ = s_.period_limit_factor * cur_.orbit.T;
  signatures_.push_back(signature(cur_.orbit));
  half_shift_ = half_shift(cur_.orbit, prob_.scheme());
  max_half_shift_ = half_shift_.cwiseAbs().maxCoeff();
  // Multipliers of the starting orbit (at a Hopf point: e^{λT} of the equilibrium).
  Orbit unused;
  prob_.tangent_and_floquet(cur_.orbit, reference_, cur_.tangent, unused, cur_.floquet, nullptr,
                            s_.corrector.linear_solver);
  PeriodicPoint first = make_point(cur_);
  first.label = start.start_label;
  first.type = start.start_type;
  branch_.points.push_back(std::move(first));
}

PeriodicPoint PeriodicContinuer::make_point(const Candidate& c) const {
  PeriodicPoint pt;
  pt.orbit = c.orbit;
  pt.floquet = c.floquet;
  pt.n_unstable = c.floquet.ok ? count_unstable_multipliers(c.floquet, s_.floquet_tolerance) : 0;
  pt.stability_known = trusted(c.floquet);
  pt.stable = pt.stability_known && pt.n_unstable == 0;
  pt.newton_iterations = c.iterations;
  pt.arclength = arclength_;
  return pt;
}

std::optional<PeriodicContinuer::Candidate> PeriodicContinuer::point_on_step(const Orbit& o0,
                                                                            const Orbit& t0,
                                                                            const Orbit& ref,
                                                                            double step) const {
  const Orbit pred = axpy(o0, step, t0);
  Candidate c;
  c.orbit = pred;
  Linearization lin;
  const CorrectorResult r = prob_.correct(c.orbit, ref, pred, t0, s_.corrector, &lin);
  if (!r.converged) return std::nullopt;
  if (!prob_.tangent_and_floquet(c.orbit, c.orbit, t0, c.tangent, c.floquet, &lin)) return std::nullopt;
  c.iterations = r.iterations;
  c.s = step;
  return c;
}

void PeriodicContinuer::add_special(PointType type, const Candidate& at, Interval bracket,
                                    bool converged, Complex mu, const std::string& note) {
  PeriodicSpecialPoint sp;
  sp.type = type;
  const auto [label, ordinal] = labels_.next(type);
  sp.label = label;
  sp.ordinal = ordinal;
  sp.point = make_point(at);
  sp.point.arclength = arclength_ + std::sqrt(prob_.norm2(axpy(at.orbit, -1.0, cur_.orbit)));
  sp.point.label = label;
  sp.point.type = type;
  sp.bracket = bracket;
  sp.located = converged ? Located::converged : Located::guess;
  sp.multiplier = mu;
  sp.note = note;
  sp.row = branch_.points.size();
  branch_.points.push_back(sp.point);
  branch_.special.push_back(std::move(sp));
}

void PeriodicContinuer::add_end(const std::string& note) {
  PeriodicPoint& last = branch_.points.back();
  if (!last.label.empty() && last.type == PointType::EP) return;
  if (!last.label.empty()) branch_.points.push_back(last);
  PeriodicSpecialPoint sp;
  sp.type = PointType::EP;
  const auto [label, ordinal] = labels_.next(PointType::EP);
  sp.label = label;
  sp.ordinal = ordinal;
  branch_.points.back().label = label;
  branch_.points.back().type = PointType::EP;
  sp.point = branch_.points.back();
  sp.row = branch_.points.size() - 1;
  sp.bracket = {sp.point.orbit.p, sp.point.orbit.p};
  sp.note = note;
  branch_.special.push_back(std::move(sp));
}

int PeriodicContinuer::earlier_segment_through(const Vec& sig) const {
  const int m = static_cast<int>(signatures_.size());
  if (m < 2) return -1;
  const Vec step = sig - signatures_.back();
  // Segments ending at least 4 points back: the current step's neighbours lie on it trivially.
  for (int k = 0; k + 1 < m - 4; ++k) {
    const Vec& a = signatures_[k];
    const Vec ab = signatures_[k + 1] - a;
    const double len2 = ab.squaredNorm();
    if (!(len2 > 0) || ab.dot(step) <= 0) continue;
    const double t = (sig - a).dot(ab) / len2;
    if (t < 0.0 || t > 1.0) continue;
    if ((sig - a - t * ab).norm() < 0.05 * std::sqrt(len2)) return k;
  }
  return -1;
}

bool PeriodicContinuer::trusted(const FloquetResult& f) const {
  return f.ok && multiplier_error(f) <= s_.multiplier_error_limit;
}

bool PeriodicContinuer::first_step_on_predicted_side(const Candidate& c) const {
  if (cycle_side_ == 0) return true;
  // Before the first fold the branch moves away from p_H towards the predicted side (dp/ds has
  // that sign) and stays on it; past it dp/ds has turned, and further on p crosses back over p_H.
  if (c.tangent.p * cycle_side_ < 0) return false;
  return (c.orbit.p - hopf_p_) * cycle_side_ >= -hopf_p_uncertainty_;
}

bool PeriodicContinuer::opposite_crossings(const FloquetResult& before, const FloquetResult& f0,
                                           double ratio) const {
  // The multipliers at the two ends of a step cannot tell a swap of two real multipliers (one
  // leaving, one entering) from two that stayed put, so each multiplier of the step's start is
  // followed from the point before (its nearest partner in log μ, where multipliers of very
  // different size are far apart) and extrapolated along the secant over the step.
  const double edge = std::log1p(s_.floquet_tolerance);
  bool leaves = false, enters = false;
  for (int j = 0; j < f0.multipliers.size(); ++j) {
    if (j == f0.trivial || f0.multipliers[j] == Complex(0.0)) continue;
    const Complex l0 = std::log(f0.multipliers[j]);
    double best = std::numeric_limits<double>::infinity(), rm = 0.0;
    for (int k = 0; k < before.multipliers.size(); ++k) {
      if (k == before.trivial || before.multipliers[k] == Complex(0.0)) continue;
      const Complex lk = std::log(before.multipliers[k]);
      if (std::abs(lk - l0) < best) best = std::abs(lk - l0), rm = lk.real();
    }
    if (!std::isfinite(best)) continue;
    const double r0 = l0.real(), r1 = r0 + ratio * (r0 - rm);
    leaves = leaves || (r0 <= edge && r1 > edge);
    enters = enters || (r0 > edge && r1 <= edge);
  }
  return leaves && enters;
}

std::optional<double> PeriodicContinuer::homoclinic_limit() const {
  // Over this many steps T must grow and p converge monotonically: a single shortened step near a
  // fold also shows a small Δp, a sustained geometric convergence while T grows does not.
  constexpr std::size_t kWindow = 4;
  const auto& P = branch_.points;
  const std::size_t m = P.size();
  if (m < kWindow + 2) return std::nullopt;
  double t_min = std::numeric_limits<double>::infinity();
  double p_lo = t_min, p_hi = -t_min;
  for (const PeriodicPoint& pt : P) {
    t_min = std::min(t_min, pt.orbit.T);
    p_lo = std::min(p_lo, pt.orbit.p);
    p_hi = std::max(p_hi, pt.orbit.p);
  }
  if (!(P.back().orbit.T >= s_.homoclinic_period_factor * t_min)) return std::nullopt;
  // A change of p at round-off level has no sign.
  const double roundoff = 16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(p_lo), std::abs(p_hi));
  auto dp = [&](std::size_t k) { return P[k].orbit.p - P[k - 1].orbit.p; };
  const double dir = dp(m - 1) != 0.0 ? dp(m - 1) : dp(m - 2);
  for (std::size_t k = m - kWindow; k < m; ++k) {
    if (!(P[k].orbit.T > P[k - 1].orbit.T)) return std::nullopt;
    if (std::abs(dp(k)) > std::abs(dp(k - 1))) return std::nullopt;
    if (std::abs(dp(k)) > roundoff && dp(k) * dir < 0) return std::nullopt;
  }
  const double last = std::abs(dp(m - 1)), prev = std::abs(dp(m - 2));
  const double q = prev > 0 ? last / prev : 0.0;
  const double remaining = q < 1.0 ? last * q / (1.0 - q) : std::numeric_limits<double>::infinity();
  if (!(remaining <= s_.homoclinic_p_resolution * (p_hi - p_lo))) return std::nullopt;
  return P.back().orbit.p + std::copysign(remaining, dir);
}

void PeriodicContinuer::note_untrusted(const Candidate& c) {
  if (trusted(c.floquet)) return;
  const double p = c.orbit.p;
  untrusted_lo_ = untrusted_ == 0 ? p : std::min(untrusted_lo_, p);
  untrusted_hi_ = untrusted_ == 0 ? p : std::max(untrusted_hi_, p);
  if (c.floquet.ok) untrusted_error_ = std::max(untrusted_error_, multiplier_error(c.floquet));
  ++untrusted_;
}

void PeriodicContinuer::finish(const std::string& reason, bool complete) {
  if (finished_) return;
  if (!reason.empty()) {
    add_end(reason);
    branch_.complete = complete;
    branch_.stop_reason = reason;
  }
  if (untrusted_ > 0)
    branch_.warnings.push_back(fmt::format(
        "the Floquet multipliers are inaccurate at {} point{} in p in [{:.10g}, {:.10g}] (none is within {:.3g} of "
        "the trivial multiplier 1, above multiplier_error_limit = {:g}): their stability is unknown (null), and "
        "period doublings, tori and branch points of cycles are not detected there ({} change{} of the unstable "
        "count not located); folds of cycles (dp/ds = 0) still are",
        untrusted_, untrusted_ == 1 ? "" : "s", untrusted_lo_, untrusted_hi_, untrusted_error_,
        s_.multiplier_error_limit, skipped_crossings_, skipped_crossings_ == 1 ? "" : "s"));
  finished_ = true;
}

void PeriodicContinuer::stop(const std::string& reason, bool complete) { finish(reason, complete); }

void PeriodicContinuer::handle_events(const Candidate& c0, const Candidate& c1, const Orbit& ref,
                                      bool& leaves) {
  struct Found {
    PointType type;
    Candidate at;
    Interval bracket;
    bool converged;
    Complex mu;
    std::string note;
  };
  std::vector<Found> found;
  const double tol = s_.locate_tolerance *
                     std::max(1.0, c1.orbit.U.lpNorm<Eigen::Infinity>() + std::abs(c1.orbit.T) + std::abs(c1.orbit.p));
  // Locates a zero of tau over the step and checks it is one: |tau| at the located point within
  // located_residual_fraction of its size at the step's ends, or within `accuracy` (what tau can
  // be computed to). A sign change without a zero (a jump) is a warning, not a special point.
  auto locate = [&](auto&& tau, double f0, double f1, double accuracy, PointType type) {
    std::map<double, std::pair<Candidate, double>> cache;
    auto f = [&](double s) -> std::optional<double> {
      auto c = point_on_step(c0.orbit, c0.tangent, ref, s);
      if (!c) return std::nullopt;
      const double v = tau(*c);
      cache[s] = {*c, v};
      return v;
    };
    const IllinoisResult r = illinois(f, c1.s, f0, f1, tol, s_.max_locate_iterations);
    const bool inner = r.s != 0.0 && r.s != c1.s && cache.count(r.s);
    Candidate at = r.s == 0.0 ? c0 : inner ? cache[r.s].first : c1;
    const double residual = r.s == 0.0 ? f0 : inner ? cache[r.s].second : f1;
    auto p_of = [&](double s) { return s == 0.0 ? c0.orbit.p : cache.count(s) ? cache[s].first.orbit.p : c1.orbit.p; };
    Interval br{std::min(p_of(r.lo), p_of(r.hi)), std::max(p_of(r.lo), p_of(r.hi))};
    const double size = std::max(std::abs(f0), std::abs(f1));
    const bool zero = std::abs(residual) <= std::max(s_.located_residual_fraction * size, accuracy);
    if (!zero)
      branch_.warnings.push_back(fmt::format(
          "the {} test function changes sign between p = {:.10g} and {:.10g} without a zero there (|test| = {:.3g} at "
          "the located point, {:.3g} at the step's ends): a jump, not reported as {}",
          to_string(type), br.lo, br.hi, std::abs(residual), size, to_string(type)));
    return std::make_tuple(at, br, r.converged, zero);
  };

  bool lpc = false;
  if ((c0.tangent.p > 0) != (c1.tangent.p > 0)) {
    auto [at, br, ok, zero] =
        locate([](const Candidate& c) { return c.tangent.p; }, c0.tangent.p, c1.tangent.p, 0.0, PointType::LPC);
    const int k = nearest(at.floquet, 1.0);
    if (zero) found.push_back({PointType::LPC, at, br, ok, k >= 0 ? at.floquet.multipliers[k] : Complex(1.0), ""});
    lpc = true;
  }
  const double ftol = s_.floquet_tolerance;
  // Multipliers are trusted only where the trivial one is accurate: near a homoclinic orbit
  // they span 1e±30 and a count change there is round-off, not a bifurcation (counted, and said
  // in the branch's warnings).
  const bool may_shorten = c1.s > 4.0 * s_.ds_min;
  if (c0.floquet.ok && c1.floquet.ok && !(trusted(c0.floquet) && trusted(c1.floquet))) {
    if (count_unstable_multipliers(c0.floquet, ftol) != count_unstable_multipliers(c1.floquet, ftol))
      ++skipped_crossings_;
  } else if (c0.floquet.ok && c1.floquet.ok) {
    const int n0 = count_unstable_multipliers(c0.floquet, ftol), n1 = count_unstable_multipliers(c1.floquet, ftol);
    // More than one crossing in the step (the count changes by more than a pair, or multipliers
    // cross both ways and the count hides it): a shorter step separates them.
    const bool hidden = n0 == n1 && previous_floquet_.ok && previous_step_ > 0 &&
                        opposite_crossings(previous_floquet_, c0.floquet, c1.s / previous_step_);
    if (may_shorten && (std::abs(n1 - n0) > 2 || hidden)) {
      shorter_step_ = true;
      return;
    }
    if (n0 != n1) {
      // The crossing multiplier: at the end where it is outside the unit circle, the
      // non-trivial multiplier outside and nearest to the circle. Its class (real > 0, real < 0,
      // complex) names the point; the QZ algorithm returns real eigenvalues with Im = 0 exactly.
      // Preferred: a multiplier outside whose nearest partner at the other end is inside (the one
      // that crossed), since with others already outside (2 -> 3) the one nearest the circle may
      // be one of those, of another class.
      const Candidate& outside = n1 > n0 ? c1 : c0;
      const Candidate& inside = n1 > n0 ? c0 : c1;
      auto partner_inside = [&](Complex w) {
        double dk = std::numeric_limits<double>::infinity(), mag = 0.0;
        for (int j = 0; j < inside.floquet.multipliers.size(); ++j) {
          if (j == inside.floquet.trivial) continue;
          const double d = std::abs(inside.floquet.multipliers[j] - w);
          if (d < dk) dk = d, mag = std::abs(inside.floquet.multipliers[j]);
        }
        return mag <= 1.0 + ftol;
      };
      int best = -1, best_any = -1;
      double closest = std::numeric_limits<double>::infinity(), closest_any = closest;
      for (int i = 0; i < outside.floquet.multipliers.size(); ++i) {
        if (i == outside.floquet.trivial) continue;
        const Complex w = outside.floquet.multipliers[i];
        const double d = std::abs(w) - 1.0;
        if (!(d > ftol)) continue;
        if (d < closest_any) closest_any = d, best_any = i;
        if (d < closest && partner_inside(w)) closest = d, best = i;
      }
      if (best < 0) best = best_any;
      if (best >= 0) {
        const Complex z = outside.floquet.multipliers[best];
        PointType type = PointType::NS;
        if (z.imag() == 0.0) type = z.real() < 0 ? PointType::PD : PointType::BP;
        // Two real multipliers crossing (the count changes by 2, not by a complex pair): two events.
        if (type != PointType::NS && std::abs(n1 - n0) == 2 && may_shorten) {
          shorter_step_ = true;
          return;
        }
        auto in_class = [type](Complex w) {
          if (type == PointType::NS) return w.imag() != 0.0;
          return w.imag() == 0.0 && (type == PointType::PD ? w.real() < 0 : w.real() > 0);
        };
        Complex track = z;
        auto tau = [&](const Candidate& c) {
          int k = -1;
          double dk = std::numeric_limits<double>::infinity();
          for (int i = 0; i < c.floquet.multipliers.size(); ++i) {
            const Complex w = c.floquet.multipliers[i];
            if (i == c.floquet.trivial || !in_class(w)) continue;
            if (std::abs(w - track) < dk) dk = std::abs(w - track), k = i;
          }
          if (k < 0) return std::numeric_limits<double>::quiet_NaN();
          track = c.floquet.multipliers[k];
          return std::abs(track) - 1.0;
        };
        double f0 = tau(c0);
        track = z;
        double f1 = tau(c1);
        track = z;
        // Within the Floquet tolerance of the circle counts as on it: a step that landed on
        // the crossing has found the point.
        if ((f0 > 0) == (f1 > 0)) {
          if (std::abs(f0) <= ftol) f0 = 0.0;
          else if (std::abs(f1) <= ftol) f1 = 0.0;
        }
        const bool brackets = std::isfinite(f0) && std::isfinite(f1) &&
                              (f0 == 0.0 || f1 == 0.0 || (f0 > 0) != (f1 > 0));
        if (brackets && !(type == PointType::BP && lpc)) {
          // What |μ| − 1 can be computed to: the Floquet tolerance, or the multipliers' own error
          // (that of the trivial one) if larger.
          const double accuracy = std::max({ftol, multiplier_error(c0.floquet), multiplier_error(c1.floquet)});
          auto [at, br, ok, zero] = locate(tau, f0, f1, accuracy, type);
          // The critical multiplier is the one at the located point (where the last evaluation
          // was, or an end of the step that lay on the circle already).
          (void)tau(at);
          if (zero) found.push_back({type, at, br, ok, track, ""});
        } else if (!brackets && may_shorten) {
          // The count changed but no multiplier of the crossing's class changes side over the
          // step (a complex pair met on the real axis and split within it, say): a shorter step
          // separates the two events. The HGW Fig. 7b branch lost a PD this way.
          shorter_step_ = true;
          return;
        }
      } else if (may_shorten) {
        shorter_step_ = true;
        return;
      }
    }
  }
  for (double v : s_.at) {
    const double a = c0.orbit.p - v, b = c1.orbit.p - v;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      auto [at, br, ok, zero] = locate([v](const Candidate& c) { return c.orbit.p - v; }, a, b, 0.0, PointType::UZ);
      if (zero) found.push_back({PointType::UZ, at, br, ok, Complex(), ""});
    }
  }
  leaves = c1.orbit.p > s_.p_max || c1.orbit.p < s_.p_min;
  std::optional<Found> end;
  if (leaves) {
    const double bound = c1.orbit.p > s_.p_max ? s_.p_max : s_.p_min;
    auto [at, br, ok, zero] = locate([&](const Candidate& c) { return c.orbit.p - bound; },
                                     c0.orbit.p - bound, c1.orbit.p - bound, 0.0, PointType::EP);
    (void)zero;  // p is continuous along the branch: the bound is crossed, zero or not
    end = Found{PointType::EP, at, br, ok, Complex(), "left the parameter range"};
    std::erase_if(found, [&](const Found& f) { return f.at.s > end->at.s; });
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.at.s < b.at.s; });
  for (const Found& f : found) add_special(f.type, f.at, f.bracket, f.converged, f.mu, f.note);
  if (end) {
    add_special(PointType::EP, end->at, end->bracket, end->converged, Complex(), end->note);
    branch_.stop_reason = end->note;
  }
}

bool PeriodicContinuer::advance() {
  if (finished_) return false;
  PeriodicTimings& tm = branch_.timings;
  const BranchClock clock(prob_, tm);
  while (true) {
    if (ds_ < s_.ds_min * (1.0 - 1e-12)) {
      // From a Hopf point, try the other side of the family before giving up.
      if (branch_.points.size() == 1 && first_step_tries_ == 0) {
        ++first_step_tries_;
        cur_.tangent.U = -cur_.tangent.U;
        cur_.tangent.T = -cur_.tangent.T;
        cur_.tangent.p = -cur_.tangent.p;
        ds_ = 0.1 * std::clamp(std::abs(s_.ds), s_.ds_min, s_.ds_max);
        continue;
      }
      // Cycles that shrink onto an equilibrium end at a Hopf point: a regular end, not a failure.
      if (max_amplitude_ > 0 && amplitude(cur_.orbit) < 1e-2 * max_amplitude_) {
        stop(fmt::format("the orbit shrank onto an equilibrium (a Hopf point near p = {:.10g})", cur_.orbit.p), true);
        return false;
      }
      stop(fmt::format("step size fell below ds_min = {:g} at p = {:.10g}", s_.ds_min, cur_.orbit.p), false);
      return false;
    }
    auto cand = point_on_step(cur_.orbit, cur_.tangent, reference_, ds_);
    if (!cand || prob_.dot(cand->tangent, cur_.tangent) < s_.min_tangent_cosine) {
      ds_ *= 0.5;
      continue;
    }
    // The first step is exempt from event detection (the start's multipliers are the equilibrium's):
    // if its orbit is not where l1 puts the small cycles, it has jumped over a fold of cycles, and
    // the fold and the bistable interval before it would be lost. A shorter first step keeps them.
    if (branch_.points.size() == 1 && !first_step_on_predicted_side(*cand)) {
      if (0.5 * ds_ >= s_.ds_min) {
        ds_ *= 0.5;
        continue;
      }
      if (!first_step_warned_)
        branch_.warnings.push_back(fmt::format(
            "the first orbit from {} lies on the side of p opposite to the one its first Lyapunov coefficient "
            "predicts, even at the shortest step: l1's sign (or the equilibrium's stability change) is doubtful",
            branch_.from));
      first_step_warned_ = true;
    }
    // A branch joining two Hopf points (or returning to its own) reaches zero amplitude there, and the
    // collocation system stays regular through it: the continuation would go on into the same
    // cycles shifted by half a period and repeat the branch, with a false fold at the Hopf point.
    // (Either end of the step may be the small one: a point that lands next to the Hopf point, at
    // a hundredth of the amplitude, is followed by a candidate already grown on the other side.)
    if (branch_.points.size() > 1 &&
        std::min(amplitude(cand->orbit), amplitude(cur_.orbit)) < 0.1 * max_amplitude_ &&
        deviation_overlap(cur_.orbit, cand->orbit, prob_.scheme()) < 0) {
      const double a0 = amplitude(cur_.orbit), a1 = amplitude(cand->orbit);
      const double p_zero = zero_amplitude_parameter(cur_.orbit.p, a0, cand->orbit.p, a1);
      stop(fmt::format("the orbit shrank onto an equilibrium (a Hopf point near p = {:.10g})", p_zero), true);
      return false;
    }
    // The same for a period-doubled branch that comes back to a PD point: past it the doubled orbit
    // goes on shifted by half its period, round the same loop again.
    const Mat d_cand = half_shift(cand->orbit, prob_.scheme());
    const double h_cand = d_cand.cwiseAbs().maxCoeff();
    if (branch_.points.size() > 1 && h_cand < 0.1 * max_half_shift_ &&
        (d_cand.array() * half_shift_.array()).sum() < 0) {
      const double h0 = half_shift_.cwiseAbs().maxCoeff();
      const double p_zero = zero_amplitude_parameter(cur_.orbit.p, h0, cand->orbit.p, h_cand);
      stop(fmt::format("the orbit became a shorter one traced twice (a period-doubling point near p = {:.10g})", p_zero),
           true);
      return false;
    }
    // A closed family (or one that has joined one) comes back onto its own earlier points: the
    // signature lies on an old step's chord, moving the same way. Followed again it would only
    // repeat its special points.
    const Vec sig = signature(cand->orbit);
    if (const int k = earlier_segment_through(sig); k >= 0) {
      stop(fmt::format("returned to its own points {} to {} at p = {:.10g}: a closed family of cycles, not followed again",
                       k, k + 1, cand->orbit.p),
           true);
      return false;
    }
    bool leaves = false;
    if (s_.detect && branch_.points.size() > 1) {
      const auto t1 = std::chrono::steady_clock::now();
      handle_events(cur_, *cand, reference_, leaves);
      tm.locate += since(t1);
      if (shorter_step_) {
        shorter_step_ = false;
        ds_ *= 0.5;
        continue;
      }
    } else {
      leaves = cand->orbit.p > s_.p_max || cand->orbit.p < s_.p_min;
      // A first step that jumps out of the range from a start inside it (a saved or simulated
      // orbit near a bound, a large first ds) is shortened: the bound is then crossed by a later
      // step, where the end is located. Otherwise the branch would end at its start.
      const bool inside = cur_.orbit.p < s_.p_max && cur_.orbit.p > s_.p_min;
      if (leaves && branch_.points.size() == 1 && inside && 0.5 * ds_ >= s_.ds_min) {
        ds_ *= 0.5;
        continue;
      }
      if (leaves) {
        stop("left the parameter range", true);
        return false;
      }
    }
    if (leaves) {
      finish("", true);
      return false;
    }
    arclength_ += std::sqrt(prob_.norm2(axpy(cand->orbit, -1.0, cur_.orbit)));
    previous_floquet_ = cur_.floquet;
    previous_step_ = cand->s;
    cur_ = std::move(*cand);
    reference_ = cur_.orbit;
    branch_.points.push_back(make_point(cur_));
    note_untrusted(cur_);
    max_amplitude_ = std::max(max_amplitude_, amplitude(cur_.orbit));
    signatures_.push_back(sig);
    half_shift_ = d_cand;
    max_half_shift_ = std::max(max_half_shift_, h_cand);
    ++steps_;
    if (s_.adapt_every > 0 && steps_ % s_.adapt_every == 0) {
      const auto t2 = std::chrono::steady_clock::now();
      const Vec mesh = adapted_mesh(cur_.orbit, cur_.orbit.intervals());
      cur_.tangent = remesh(cur_.tangent, prob_.scheme(), mesh);
      cur_.orbit = remesh(cur_.orbit, prob_.scheme(), mesh);
      reference_ = cur_.orbit;
      tm.mesh += since(t2);
    }
    if (cur_.iterations <= 3) ds_ = std::min(1.5 * ds_, s_.ds_max);
    else if (cur_.iterations >= 7) ds_ = std::max(0.6 * ds_, s_.ds_min);
    if (const auto p_end = homoclinic_limit()) {
      stop(fmt::format("homoclinic approach: the period grew to {:.6g} while p converged to about {:.10g}",
                       cur_.orbit.T, *p_end),
           true);
      return false;
    }
    if (cur_.orbit.T > period_limit_) {
      stop(fmt::format("the period grew to {:.6g} (more than {:g} times its start): approaching a "
                       "homoclinic orbit?",
                       cur_.orbit.T, s_.period_limit_factor),
           true);
      return false;
    }
    if (static_cast<int>(branch_.points.size()) >= s_.max_points) {
      stop("max_points reached", false);  // not an end of the branch: it goes on
      return false;
    }
    return true;
  }
}

}  // namespace cont::po
