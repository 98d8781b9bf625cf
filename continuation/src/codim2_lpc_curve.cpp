#include "cont/codim2/lpc_curve.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <optional>

#include "cont/codim2/lpc_system.hpp"

namespace cont {

namespace {

using SpMat = LpcSystem::SpMat;
using Triplet = Eigen::Triplet<double>;

double scale_of(const Vec& z) { return std::max(1.0, z.lpNorm<Eigen::Infinity>()); }

/// The square Newton matrix [∂R/∂Z; g_Z; rowᵀ] (two dense rows below the sparse ones).
class NewtonMatrix {
 public:
  bool factorize(const SpMat& JR, const Vec& g_row, const Vec& last_row) {
    const int K = static_cast<int>(JR.rows()), N = static_cast<int>(JR.cols());
    std::vector<Triplet> trip;
    trip.reserve(JR.nonZeros() + 2 * N);
    for (int col = 0; col < N; ++col)
      for (SpMat::InnerIterator it(JR, col); it; ++it) trip.emplace_back(it.row(), col, it.value());
    for (int col = 0; col < N; ++col) {
      trip.emplace_back(K, col, g_row[col]);
      trip.emplace_back(K + 1, col, last_row[col]);
    }
    SpMat M(N, N);
    M.setFromTriplets(trip.begin(), trip.end());
    if (!analysed_) {
      lu_.analyzePattern(M);
      analysed_ = true;
    }
    lu_.factorize(M);
    return lu_.info() == Eigen::Success;
  }
  Vec solve(const Vec& rhs) { return lu_.solve(rhs); }

 private:
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu_;
  bool analysed_ = false;
};

struct Corrected {
  Vec Z;
  int iterations = 0;
  LpcSystem::Test test;
};

class LpcFollower {
 public:
  LpcFollower(LpcSystem& L, const LpcCurveSettings& s) : L_(L), s_(s) {}

  /// Newton on R = 0, g = 0, row·(Z − Z_pred) = target from Z = Z_pred.
  std::optional<Corrected> correct(const Vec& Z_pred, const Vec& row, const po::Orbit& ref) {
    Corrected c;
    c.Z = Z_pred;
    Vec R;
    SpMat JR;
    const int N = L_.size();
    for (c.iterations = 1; c.iterations <= s_.max_newton_iterations; ++c.iterations) {
      L_.residual_jacobian(c.Z, ref, &R, &JR);
      if (!R.allFinite()) return std::nullopt;
      c.test = L_.test(c.Z, ref, true, &JR);
      if (!c.test.ok || !c.test.grad.allFinite()) return std::nullopt;
      if (!newton_.factorize(JR, c.test.grad, row)) return std::nullopt;
      Vec rhs(N);
      rhs.head(R.size()) = -R;
      rhs[N - 2] = -c.test.g;
      rhs[N - 1] = -row.dot(c.Z - Z_pred);
      const Vec dZ = newton_.solve(rhs);
      if (!dZ.allFinite()) return std::nullopt;
      c.Z += dZ;
      if (dZ.lpNorm<Eigen::Infinity>() <= s_.tolerance * scale_of(c.Z)) {
        c.test = L_.test(c.Z, ref, false);
        if (L_.orbit(c.Z).T <= 0) return std::nullopt;
        return c;
      }
    }
    return std::nullopt;
  }

  /// Unit tangent (weighted norm): [∂R/∂Z; g_Z; rowᵀ] t = e_N, oriented like `like`.
  std::optional<Vec> tangent(const Vec& Z, const po::Orbit& ref, const Vec& row, const Vec& like) {
    SpMat JR;
    L_.residual_jacobian(Z, ref, nullptr, &JR);
    const LpcSystem::Test t = L_.test(Z, ref, true, &JR);
    if (!t.ok || !newton_.factorize(JR, t.grad, row)) return std::nullopt;
    Vec e = Vec::Zero(L_.size());
    e[L_.size() - 1] = 1.0;
    Vec tan = newton_.solve(e);
    if (!tan.allFinite()) return std::nullopt;
    const double nrm = std::sqrt(L_.dot(tan, tan));
    if (!(nrm > 0)) return std::nullopt;
    tan /= nrm;
    if (L_.dot(tan, like) < 0) tan = -tan;
    return tan;
  }

 private:
  LpcSystem& L_;
  const LpcCurveSettings& s_;
  NewtonMatrix newton_;
};

Vec unit(int size, int k) {
  Vec e = Vec::Zero(size);
  e[k] = 1.0;
  return e;
}

LpcCurvePoint make_point(const LpcSystem& L, const Vec& Z, double arclength) {
  LpcCurvePoint pt;
  const po::Orbit o = L.orbit(Z);
  pt.pa = L.pa(Z);
  pt.pb = L.pb(Z);
  pt.period = o.T;
  const Mat S = po::sample(o, L.scheme(), 4);
  pt.min = S.rowwise().minCoeff();
  pt.max = S.rowwise().maxCoeff();
  pt.arclength = arclength;
  return pt;
}

/// ∫ (u − ū)·(v − v̄) dt of the orbits of two points: negative when one is (nearly) the other
/// reflected through its mean.
double deviation_overlap(const LpcSystem& L, const Vec& Za, const Vec& Zb) {
  po::Orbit a = L.orbit(Za), b = L.orbit(Zb);
  const Vec ma = a.U.rowwise().mean(), mb = b.U.rowwise().mean();
  a.U.colwise() -= ma;
  b.U.colwise() -= mb;
  return po::inner(a, b, L.scheme());
}

double amplitude(const LpcCurvePoint& pt) { return (pt.max - pt.min).maxCoeff(); }

/// One direction from the corrected start Z0.
LpcCurve half(LpcSystem& L, const Vec& Z0, int direction, const LpcCurveSettings& s,
              const LpcCurveObserver& obs) {
  LpcCurve curve;
  LpcFollower F(L, s);
  const int N = L.size(), ipa = N - 2, ipb = N - 1;
  po::Orbit ref = L.orbit(Z0);
  Vec Z = Z0;
  {
    const LpcSystem::Test t0 = L.test(Z, ref, false);
    L.set_borders(t0.v, t0.w);
  }
  // First tangent: the direction in which p_b grows (the row pins dp_b = 1 before normalising).
  auto t = F.tangent(Z, ref, unit(N, ipb), unit(N, ipb));
  if (!t) {
    curve.complete = false;
    curve.stop_reason = "singular system at the start";
    return curve;
  }
  if (direction < 0) *t = -*t;
  const double T0 = L.orbit(Z0).T;
  double arclength = 0.0, ds = s.ds;
  curve.points.push_back(make_point(L, Z, 0.0));
  curve.points.back().orbit = L.orbit(Z);
  auto out_of_bounds = [&](const Vec& z) {
    return L.pa(z) < s.pa_min || L.pa(z) > s.pa_max || L.pb(z) < s.pb_min || L.pb(z) > s.pb_max;
  };
  while (static_cast<int>(curve.points.size()) < s.max_points) {
    if (obs.interrupted && obs.interrupted()) {
      curve.complete = false;
      curve.stop_reason = "interrupted";
      return curve;
    }
    if (ds < s.ds_min) {
      const double a = L.pa(Z), b = L.pb(Z);
      for (const auto& [ga, gb] : s.generalised_hopf_points)
        if (std::abs(a - ga) <= s.gh_distance * std::max(1.0, std::abs(ga)) &&
            std::abs(b - gb) <= s.gh_distance * std::max(1.0, std::abs(gb))) {
          curve.points.back().orbit = L.orbit(Z);
          curve.stop_reason = "the cycle shrinks onto an equilibrium (generalised Hopf point)";
          return curve;
        }
      curve.complete = false;
      curve.stop_reason = "step size fell below ds_min";
      return curve;
    }
    const Vec Zp = Z + ds * *t;
    const Vec row = L.dot_row(*t);
    auto c = F.correct(Zp, row, ref);
    if (!c) {
      ds *= 0.5;
      continue;
    }
    const auto t1 = F.tangent(c->Z, ref, row, *t);
    if (!t1 || L.dot(*t1, *t) < s.min_tangent_cosine) {
      ds *= 0.5;
      continue;
    }
    if (out_of_bounds(c->Z)) {
      // End on the bound that was crossed: pin that parameter to it.
      const bool a_out = L.pa(c->Z) < s.pa_min || L.pa(c->Z) > s.pa_max;
      const int k = a_out ? ipa : ipb;
      const double bound = a_out ? std::clamp(L.pa(c->Z), s.pa_min, s.pa_max)
                                 : std::clamp(L.pb(c->Z), s.pb_min, s.pb_max);
      const double frac = (bound - Z[k]) / (c->Z[k] - Z[k]);
      Vec Zb = Z + frac * (c->Z - Z);
      Vec pin = unit(N, k);
      const Vec target = Zb;  // pin·(Z − target) = 0 keeps Z[k] = bound
      auto cb = F.correct(target, pin, ref);
      if (cb) Zb = cb->Z;
      arclength += std::sqrt(L.dot(Zb - Z, Zb - Z));
      curve.points.push_back(make_point(L, Zb, arclength));
      curve.points.back().orbit = L.orbit(Zb);
      curve.stop_reason = "left the parameter bounds";
      return curve;
    }
    // Through zero amplitude the curve continues into the same cycles shifted by half a period
    // (u − ū changes sign): it has passed the GH point where it is born. End before it.
    if (deviation_overlap(L, Z, c->Z) < 0) {
      curve.points.back().orbit = L.orbit(Z);
      curve.stop_reason = "the cycle shrinks onto an equilibrium (generalised Hopf point)";
      return curve;
    }
    arclength += std::sqrt(L.dot(c->Z - Z, c->Z - Z));
    Z = c->Z;
    t = t1;
    ref = L.orbit(Z);
    L.set_borders(c->test.v, c->test.w);
    curve.points.push_back(make_point(L, Z, arclength));
    if (obs.on_point) obs.on_point(curve);
    const double amp = amplitude(curve.points.back());
    if (amp < s.min_amplitude * std::max(1.0, curve.points.back().max.cwiseAbs().maxCoeff())) {
      curve.points.back().orbit = L.orbit(Z);
      curve.stop_reason = "the cycle shrinks onto an equilibrium (generalised Hopf point)";
      return curve;
    }
    if (L.orbit(Z).T > s.period_limit_factor * T0) {
      curve.points.back().orbit = L.orbit(Z);
      curve.stop_reason = "the period grows without bound (homoclinic approach)";
      return curve;
    }
    if (c->iterations <= 3) ds = std::min(1.5 * ds, s.ds_max);
    else if (c->iterations >= 7) ds *= 0.5;
  }
  curve.points.back().orbit = L.orbit(Z);
  curve.stop_reason = "max_points reached";
  return curve;
}

}  // namespace

LpcCurve follow_lpc_curve(std::shared_ptr<const System> sys, const Vec& params, int pa, int pb,
                          const po::Orbit& lpc, const LpcCurveSettings& s, Labeler& labels,
                          const LpcCurveObserver& observer) {
  LpcCurve out;
  LpcSystem L(sys, params, pa, pb, lpc);
  const int N = L.size();
  po::Orbit ref = lpc;
  Vec Z0 = L.unknowns(lpc, params[pb]);
  L.init_borders(Z0, ref);
  {
    // Correct the one-parameter LPC onto the defining system at its own p_b.
    LpcFollower F(L, s);
    auto c = F.correct(Z0, unit(N, N - 1), ref);
    if (!c) {
      out.complete = false;
      out.stop_reason = "Newton failed at the start (is the point a fold of cycles?)";
      return out;
    }
    Z0 = c->Z;
  }
  LpcCurve fwd = half(L, Z0, +1, s, observer);
  L.init_borders(Z0, L.orbit(Z0));
  LpcCurve bwd = half(L, Z0, -1, s, observer);
  const double total = bwd.points.empty() ? 0.0 : bwd.points.back().arclength;
  for (std::size_t k = bwd.points.size(); k-- > 1;) {
    LpcCurvePoint pt = std::move(bwd.points[k]);
    pt.arclength = total - pt.arclength;
    out.points.push_back(std::move(pt));
  }
  for (LpcCurvePoint& pt : fwd.points) {
    pt.arclength += total;
    out.points.push_back(std::move(pt));
  }
  out.complete = fwd.complete && bwd.complete;
  out.stop_reason = bwd.stop_reason + " / " + fwd.stop_reason;
  if (!out.points.empty()) {
    for (const auto& [row, note] : {std::pair<std::size_t, std::string>{0, bwd.stop_reason},
                                    {out.points.size() - 1, fwd.stop_reason}}) {
      LpcCurve::End e;
      std::tie(e.label, std::ignore) = labels.next(PointType::EP);
      e.row = row;
      e.note = note;
      out.points[row].label = e.label;
      out.ends.push_back(e);
    }
  }
  return out;
}

}  // namespace cont
