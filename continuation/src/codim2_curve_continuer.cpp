#include "cont/codim2/curve_continuer.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <optional>

#include <fmt/format.h>

#include "cont/illinois.hpp"

namespace cont {

namespace {

double scale_of(const Vec& z) { return std::max(1.0, z.lpNorm<Eigen::Infinity>()); }

/// Newton on G(z) = 0 and d·(z − z_pred) = 0 from z = z_pred.
std::optional<int> correct_on_plane(const CurveProblem& P, Vec& z, const Vec& d, const Vec& z_pred,
                                    const CurveSettings& s) {
  const int N = P.size();
  Vec G;
  Mat Gz, M(N, N);
  Vec rhs(N);
  for (int it = 1; it <= s.max_newton_iterations; ++it) {
    P.residual(z, G);
    if (!G.allFinite()) return std::nullopt;
    P.jacobian(z, Gz);
    M.topRows(N - 1) = Gz;
    M.row(N - 1) = d.transpose();
    rhs.head(N - 1) = -G;
    rhs[N - 1] = -d.dot(z - z_pred);
    const Vec dz = Eigen::PartialPivLU<Mat>(M).solve(rhs);
    if (!dz.allFinite()) return std::nullopt;
    z += dz;
    if (dz.lpNorm<Eigen::Infinity>() <= s.tolerance * scale_of(z)) return it;
  }
  return std::nullopt;
}

/// Unit tangent: [G_z; t_refᵀ] t = e_N, oriented like t_ref.
std::optional<Vec> tangent(const CurveProblem& P, const Vec& z, const Vec& t_ref) {
  const int N = P.size();
  Mat Gz;
  P.jacobian(z, Gz);
  Mat M(N, N);
  M.topRows(N - 1) = Gz;
  M.row(N - 1) = t_ref.transpose();
  Vec e = Vec::Zero(N);
  e[N - 1] = 1.0;
  Vec t = Eigen::PartialPivLU<Mat>(M).solve(e);
  if (!t.allFinite() || t.norm() == 0.0) return std::nullopt;
  t.normalize();
  if (t.dot(t_ref) < 0) t = -t;
  return t;
}

/// Null vector of G_z at z (the first tangent), from a QR factorisation of G_zᵀ.
Vec null_vector(const CurveProblem& P, const Vec& z) {
  Mat Gz;
  P.jacobian(z, Gz);
  const int N = P.size();
  Eigen::HouseholderQR<Mat> qr(Gz.transpose());
  Mat Q = qr.householderQ() * Mat::Identity(N, N);
  return Q.col(N - 1);
}

bool fired(const CurveTest& a, const CurveTest& b) {
  if (a.counted) return a.count != b.count;
  return (a.value > 0) != (b.value > 0) || a.value == 0.0 || b.value == 0.0;
}

struct Event {
  std::size_t test = 0;
  double s = 0.0;
  Vec z;
  CurvePointData data;
  Interval bracket;
  bool converged = false;
  bool holds = true;  ///< the test's defining condition holds at z (else: a pole, jump or collision)
  std::string note;
};

/// Whether a located sign change is a zero of the test function (not a pole or jump); `why` gets
/// the numbers when it is not.
bool zero_holds(const IllinoisResult& r, PointType type, double f0, double f1, double fraction,
                std::string& why) {
  const double scale = std::max(std::abs(f0), std::abs(f1));
  if (is_zero_at(r, scale, fraction)) return true;
  why = fmt::format("the {} test function changed sign without a zero: |f| = {:.3g} at the located point, "
                    "against {:.3g} at the step's ends (a pole or a jump), not a {}",
                    to_string(type), std::abs(r.f_s), scale, to_string(type));
  return false;
}

/// Whether a located spectral event meets its defining condition (an eigenvalue on the axis).
bool axis_holds(const CurvePointData& d, std::size_t i, double fraction, std::string& why) {
  if (i >= d.tests.size()) return false;
  const double defect = d.tests[i].defect;
  if (std::isnan(defect)) return true;  // no defect given: the count alone decides
  if (defect <= fraction) return true;
  const PointType t = d.tests[i].type;
  why = std::isinf(defect)
            ? fmt::format("an eigenvalue count changed but no {} eigenvalue lies on the axis (none is complex): "
                          "eigenvalues collided off the axis, not a {}", t == PointType::HH ? "second complex" : "",
                          to_string(t))
            : fmt::format("an eigenvalue count changed but the nearest eigenvalue is {:.3g} of the spectrum's scale "
                          "from the axis: eigenvalues collided off the axis, not a {}",
                          defect, to_string(t));
  return false;
}

class Follower {
 public:
  Follower(CurveProblem& P, const CurveSettings& s, Labeler& labels, const CurveObserver& obs)
      : P_(P), s_(s), labels_(labels), obs_(obs) {}

  Curve run(const Vec& z0, int direction) {
    curve_.type = P_.curve_type();
    z_ = z0;
    P_.accept(z_);
    data_ = P_.evaluate(z_);
    t_ = null_vector(P_, z_);
    // Orientation: towards increasing p_b where it moves, else increasing p_a.
    const auto [a0, b0] = P_.parameters(z_);
    const auto [a1, b1] = P_.parameters(z_ + 1e-6 * t_);
    const double db = b1 - b0, da = a1 - a0;
    const double lead = std::abs(db) > 1e-3 * std::abs(da) ? db : da;
    if (lead * direction < 0) t_ = -t_;
    z_start_ = z_;
    t_start_ = t_;
    push(z_, data_, "");
    ds_ = s_.ds;
    while (advance()) {
      if (obs_.on_point) obs_.on_point(curve_);
      if (obs_.interrupted && obs_.interrupted()) {
        finish("interrupted", false);
        break;
      }
    }
    return std::move(curve_);
  }

 private:
  bool advance() {
    if (static_cast<int>(curve_.points.size()) >= s_.max_points) return finish("max_points reached", true);
    for (;;) {
      if (ds_ < s_.ds_min) return finish("step size fell below ds_min", false);
      const Vec z_pred = z_ + ds_ * t_;
      Vec z1 = z_pred;
      const auto it = correct_on_plane(P_, z1, t_, z_pred, s_);
      if (!it) {
        ds_ *= 0.5;
        continue;
      }
      const auto t1 = tangent(P_, z1, t_);
      if (!t1 || t1->dot(t_) < s_.min_tangent_cosine) {
        ds_ *= 0.5;
        continue;
      }
      CurvePointData d1 = P_.evaluate(z1);
      if (!handle_step(z1, *t1, d1)) return false;
      if (retry_shorter_) {
        retry_shorter_ = false;
        ds_ *= 0.5;
        continue;
      }
      if (*it <= 3) ds_ = std::min(ds_ * 1.5, s_.ds_max);
      else if (*it >= 7) ds_ = std::max(ds_ * 0.5, s_.ds_min);
      return true;
    }
  }

  /// Events, bounds, closure; false when the curve ends in this step.
  bool handle_step(const Vec& z1, const Vec& t1, const CurvePointData& d1) {
    const Vec dz = z1 - z_;
    const double h = dz.norm();
    const Vec dir = dz / h;
    // Parameter bounds first: events past the bound are not on the curve the user asked for.
    const auto [a1, b1] = P_.parameters(z1);
    const bool leaves = a1 < s_.pa_min || a1 > s_.pa_max || b1 < s_.pb_min || b1 > s_.pb_max;
    double s_bound = h;
    Vec z_bound = z1;
    if (leaves) {
      const auto [a0, b0] = P_.parameters(z_);
      auto excess = [&](double a, double b) {
        return std::max({s_.pa_min - a, a - s_.pa_max, s_.pb_min - b, b - s_.pb_max});
      };
      const IllinoisResult r = illinois(
          [&](double s) -> std::optional<double> {
            Vec z = z_ + s * dir;
            const Vec zp = z;
            if (!correct_on_plane(P_, z, dir, zp, s_)) return std::nullopt;
            z_bound = z;
            const auto [a, b] = P_.parameters(z);
            return excess(a, b);
          },
          h, excess(a0, b0), excess(a1, b1), 1e-12 * scale_of(z1), s_.max_locate_iterations);
      // Where the curve turns sharply the points on planes across a long chord may not exist, and
      // the bound is then not found: a shorter step reaches it (the curve used to end short of it).
      if (!r.converged && h > 4.0 * s_.ds_min) {
        retry_shorter_ = true;
        return true;
      }
      s_bound = r.s;
      Vec z = z_ + r.s * dir;
      const Vec zp = z;
      if (correct_on_plane(P_, z, dir, zp, s_)) z_bound = z;
    }
    std::vector<Event> events;
    for (std::size_t i = 0; i < data_.tests.size() && i < d1.tests.size(); ++i) {
      if (data_.tests[i].type != d1.tests[i].type || !fired(data_.tests[i], d1.tests[i])) continue;
      Event e = locate(i, dir, h, data_.tests[i].value, d1.tests[i].value);
      if (e.s <= s_bound) events.push_back(std::move(e));
    }
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.s < b.s; });
    for (const Event& e : events) {
      const CurveTest& test = data_.tests[e.test];
      if (!e.holds) {
        add_discontinuity(test.type, e.z, e.note, e.s);
        continue;
      }
      add_special(test.type, e.z, e.data, e.bracket, e.converged, e.note, e.s);
      if (test.terminal) {
        return finish(std::string(to_string(test.type)) + " reached: the curve ends here", true, false);
      }
    }
    if (leaves) {
      push_end(z_bound, P_.evaluate(z_bound), "left the parameter bounds", s_bound);
      return finish("left the parameter bounds", true, false);
    }
    // Closed curve: back near the start, moving the same way.
    arclength_ += h;
    const double d_start = (z1 - z_start_).norm();
    if (curve_.points.size() > 3 && arclength_ > 4.0 * h && d_start < 1.5 * h &&
        t1.dot(t_start_) > 0.9) {
      curve_.closed = true;
      push(z1, d1, "");
      return finish("returned to its start: a closed curve", true);
    }
    z_ = z1;
    t_ = t1;
    data_ = d1;
    P_.accept(z_);
    push(z_, data_, "");
    return true;
  }

  /// Locates test i's event in the step: on its test function's sign change (Illinois), or on
  /// its count (bisection), then checks the defining condition at the located point.
  Event locate(std::size_t i, const Vec& dir, double h, double f0, double f1) {
    const bool sign_changed = (f0 > 0) != (f1 > 0) || f0 == 0.0 || f1 == 0.0;
    if (!data_.tests[i].counted) {
      return locate_zero(i, dir, h, f0, f1);
    }
    // A counted test: its proxy (the real part nearest the axis) may jump where the nearest
    // eigenvalue changes, so a sign change of it may not be the crossing; the count changes
    // exactly there.
    if (sign_changed) {
      Event e = locate_zero(i, dir, h, f0, f1);
      if (e.holds) return e;
    }
    return locate_count(i, dir, h);
  }

  /// The point on the plane through z_ + s·dir and test i's data there, or nullopt.
  std::optional<std::pair<Vec, CurvePointData>> point_at(std::size_t i, const Vec& dir, double s) const {
    Vec z = z_ + s * dir;
    const Vec zp = z;
    if (!correct_on_plane(P_, z, dir, zp, s_)) return std::nullopt;
    CurvePointData d = P_.evaluate(z);
    if (i >= d.tests.size() || d.tests[i].type != data_.tests[i].type) return std::nullopt;
    return std::pair{std::move(z), std::move(d)};
  }

  /// Illinois on test i's value; the located point must be a zero (not a pole or jump) and, for
  /// counted tests, meet the spectral condition.
  Event locate_zero(std::size_t i, const Vec& dir, double h, double f0, double f1) {
    Event e;
    e.test = i;
    Vec z_last = z_;
    CurvePointData d_last;
    auto at = [&](double s) -> std::optional<double> {
      auto p = point_at(i, dir, s);
      if (!p) return std::nullopt;
      z_last = std::move(p->first);
      d_last = std::move(p->second);
      return d_last.tests[i].value;
    };
    const double tol = s_.locate_tolerance * scale_of(z_);
    const IllinoisResult r = illinois(at, h, f0, f1, tol, s_.max_locate_iterations);
    e.s = r.s;
    at(r.s);
    e.z = z_last;
    e.data = d_last.tests.empty() ? P_.evaluate(z_last) : d_last;
    e.bracket = {arclength_ + r.lo, arclength_ + r.hi};
    e.converged = r.converged;
    if (!r.converged) e.note = "location did not converge: best guess";
    const PointType type = data_.tests[i].type;
    std::string why;
    e.holds = data_.tests[i].counted ? axis_holds(e.data, i, s_.axis_fraction, why)
                                     : zero_holds(r, type, f0, f1, s_.zero_fraction, why);
    if (!e.holds) e.note = why;
    return e;
  }

  /// Bisection on test i's count, which changes exactly where an eigenvalue crosses the axis
  /// (or where two collide off it: checked at the located point).
  Event locate_count(std::size_t i, const Vec& dir, double h) {
    Event e;
    e.test = i;
    const double tol = s_.locate_tolerance * scale_of(z_);
    const int c0 = data_.tests[i].count;
    double lo = 0.0, hi = h;
    std::optional<std::pair<Vec, CurvePointData>> at_hi;
    int iterations = 0;
    bool ok = true;
    while (hi - lo > tol && iterations++ < 4 * s_.max_locate_iterations) {
      const double mid = 0.5 * (lo + hi);
      auto p = point_at(i, dir, mid);
      if (!p) {
        ok = false;
        break;
      }
      if (p->second.tests[i].count == c0) {
        lo = mid;
      } else {
        hi = mid;
        at_hi = std::move(p);
      }
    }
    e.s = hi;
    if (!at_hi) at_hi = point_at(i, dir, hi);
    if (at_hi) {
      e.z = at_hi->first;
      e.data = at_hi->second;
    } else {
      ok = false;
      e.z = z_ + hi * dir;
      e.data = P_.evaluate(e.z);
    }
    e.bracket = {arclength_ + lo, arclength_ + hi};
    e.converged = ok && hi - lo <= tol;
    e.note = e.converged ? "located by bisection on the eigenvalue count (its nearest-to-axis proxy did not change sign there)"
                         : "count changed: bisection on the count did not converge";
    std::string why;
    e.holds = axis_holds(e.data, i, s_.axis_fraction, why);
    if (!e.holds) e.note = why;
    return e;
  }

  void push(const Vec& z, const CurvePointData& d, const std::string& label, double extra = 0.0) {
    CurvePoint pt;
    std::tie(pt.pa, pt.pb) = P_.parameters(z);
    pt.u = P_.state(z);
    pt.data = d;
    pt.arclength = arclength_ + extra;
    pt.label = label;
    curve_.points.push_back(std::move(pt));
  }

  void add_special(PointType type, const Vec& z, const CurvePointData& d, const Interval& bracket,
                   bool converged, const std::string& note, double s) {
    CurveSpecialPoint sp;
    sp.type = type;
    std::tie(sp.label, std::ignore) = labels_.next(type);
    push(z, d, sp.label, s);
    sp.row = curve_.points.size() - 1;
    sp.point = curve_.points.back();
    sp.bracket = bracket;
    sp.located = converged ? Located::converged : Located::guess;
    sp.note = note;
    curve_.special.push_back(std::move(sp));
  }

  void add_discontinuity(PointType tested, const Vec& z, const std::string& note, double s) {
    CurveDiscontinuity c;
    c.tested = tested;
    std::tie(c.pa, c.pb) = P_.parameters(z);
    c.arclength = arclength_ + s;
    c.note = note;
    curve_.discontinuities.push_back(std::move(c));
  }

  void push_end(const Vec& z, const CurvePointData& d, const std::string& note, double s) {
    add_special(PointType::EP, z, d, {arclength_ + s, arclength_ + s}, true, note, s);
  }

  /// Ends the curve; `end_point`: label the last accepted point EP.
  bool finish(const std::string& reason, bool complete, bool end_point = true) {
    curve_.complete = complete;
    curve_.stop_reason = reason;
    if (end_point && !curve_.points.empty()) {
      CurveSpecialPoint sp;
      sp.type = PointType::EP;
      std::tie(sp.label, std::ignore) = labels_.next(PointType::EP);
      curve_.points.back().label = sp.label;
      sp.row = curve_.points.size() - 1;
      sp.point = curve_.points.back();
      sp.note = reason;
      curve_.special.push_back(std::move(sp));
    }
    return false;
  }

  CurveProblem& P_;
  const CurveSettings& s_;
  Labeler& labels_;
  const CurveObserver& obs_;
  Curve curve_;
  Vec z_, t_, z_start_, t_start_;
  CurvePointData data_;
  double ds_ = 0.0;
  bool retry_shorter_ = false;  ///< set by handle_step: redo this step at half the length
  double arclength_ = 0.0;
};

}  // namespace

Curve follow_curve(CurveProblem& problem, const Vec& z0, int direction, const CurveSettings& s,
                   Labeler& labels, const CurveObserver& observer) {
  return Follower(problem, s, labels, observer).run(z0, direction >= 0 ? 1 : -1);
}

Curve follow_curve_both_ways(CurveProblem& problem, const Vec& z0, const CurveSettings& s,
                             Labeler& labels, const CurveObserver& observer) {
  Curve fwd = follow_curve(problem, z0, +1, s, labels, observer);
  if (fwd.closed) return fwd;
  Curve bwd = follow_curve(problem, z0, -1, s, labels, observer);
  Curve out;
  out.type = fwd.type;
  out.closed = false;
  out.complete = fwd.complete && bwd.complete;
  out.stop_reason = bwd.stop_reason + " / " + fwd.stop_reason;
  // Backward half reversed (its start dropped: it is the forward half's first point).
  const double total_bwd = bwd.points.empty() ? 0.0 : bwd.points.back().arclength;
  std::vector<std::size_t> new_row_bwd(bwd.points.size());
  for (std::size_t k = bwd.points.size(); k-- > 1;) {
    CurvePoint pt = bwd.points[k];
    pt.arclength = total_bwd - pt.arclength;
    new_row_bwd[k] = out.points.size();
    out.points.push_back(std::move(pt));
  }
  const std::size_t offset = out.points.size();
  for (CurvePoint pt : fwd.points) {
    pt.arclength += total_bwd;
    out.points.push_back(std::move(pt));
  }
  for (CurveSpecialPoint sp : bwd.special) {
    if (sp.row == 0) continue;
    sp.row = new_row_bwd[sp.row];
    sp.point = out.points[sp.row];
    out.special.push_back(std::move(sp));
  }
  for (CurveSpecialPoint sp : fwd.special) {
    sp.row += offset;
    sp.point = out.points[sp.row];
    out.special.push_back(std::move(sp));
  }
  std::sort(out.special.begin(), out.special.end(),
            [](const CurveSpecialPoint& a, const CurveSpecialPoint& b) { return a.row < b.row; });
  for (CurveDiscontinuity c : bwd.discontinuities) {
    c.arclength = total_bwd - c.arclength;
    out.discontinuities.push_back(std::move(c));
  }
  for (CurveDiscontinuity c : fwd.discontinuities) {
    c.arclength += total_bwd;
    out.discontinuities.push_back(std::move(c));
  }
  return out;
}

}  // namespace cont
