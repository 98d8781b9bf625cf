// The trivial Floquet multiplier (exactly 1, eigenvector the flow) is identified where a second
// multiplier is close to 1: a cycle born at a Hopf point, whose amplitude direction has the
// multiplier e^{−2μT} → 1 as μ → 0, with a further state of multiplier e^{μT} on the other side
// of 1 and a strongly damped one (e^−36) that leaves the collapsed pencil without usable
// eigenvectors (the case of the Rössler cycle near its Hopf point).
#include <doctest/doctest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include <cont/po/floquet.hpp>
#include <cont/po/periodic_continuer.hpp>

using namespace cont;
using namespace cont::po;

namespace {

/// In v = Qᵀu: r' = r(μ − r²), θ' = 1 + k(r² − μ) in (x, y), so the circle r = √μ has period
/// 2π for every μ and the radial multiplier e^{−2μ·2π}; the twist k turns a radial perturbation
/// into a phase shift, so the radial eigenvector leans towards the flow (a Hopf point with
/// |Im l1 / Re l1| = k). z' = μz: multiplier e^{μ·2π}. w' = −κw, κ·2π = 36: multiplier e^−36.
/// The states are mixed by a fixed orthogonal Q so that no eigenvector is a coordinate axis.
struct TwistedHopfCycle {
  static constexpr double twist = 10.0;
  static constexpr double kappa = 36.0 / (2.0 * M_PI);
  std::vector<std::string> names{"mu"};
  Mat Q = mixing();
  static Mat mixing() {
    std::mt19937 gen(5);
    std::normal_distribution<double> d;
    Mat X(4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) X(i, j) = d(gen);
    Eigen::HouseholderQR<Mat> qr(X);
    return qr.householderQ();
  }
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const Vec v = Q.transpose() * u;
    const double mu = p[0], x = v[0], y = v[1], r2 = x * x + y * y;
    const double grow = mu - r2, turn = 1.0 + twist * (r2 - mu);
    Vec g(4);
    g[0] = grow * x - turn * y;
    g[1] = turn * x + grow * y;
    g[2] = mu * v[2];
    g[3] = -kappa * v[3];
    f = Q * g;
  }
  /// Exact: a finite-difference Jacobian (error ~√eps) would bound the trivial multiplier's
  /// accuracy at ~1e-8 whatever the mesh.
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const Vec v = Q.transpose() * u;
    const double mu = p[0], x = v[0], y = v[1], r2 = x * x + y * y;
    const double grow = mu - r2, turn = 1.0 + twist * (r2 - mu);
    Mat G = Mat::Zero(4, 4);
    G(0, 0) = grow - 2 * x * x - 2 * twist * x * y;
    G(0, 1) = -2 * x * y - turn - 2 * twist * y * y;
    G(1, 0) = turn + 2 * twist * x * x - 2 * x * y;
    G(1, 1) = grow - 2 * y * y + 2 * twist * x * y;
    G(2, 2) = mu;
    G(3, 3) = -kappa;
    J = Q * G * Q.transpose();
  }
};

/// The closed-form cycle (√μ cos 2πt, √μ sin 2πt, 0, 0) in the model's states, period 2π.
Orbit hopf_cycle(const PeriodicSettings& ps, double mu) {
  Orbit o;
  o.mesh = uniform_mesh(ps.ntst);
  o.m = ps.ncol;
  o.U = Mat::Zero(4, ps.ntst * ps.ncol + 1);
  for (int c = 0; c < o.nodes(); ++c) {
    const int j = std::min(c / o.m, ps.ntst - 1);
    const double t = o.mesh[j] + (c - j * o.m) * o.h(j) / o.m;
    o.U(0, c) = std::sqrt(mu) * std::cos(2 * M_PI * t);
    o.U(1, c) = std::sqrt(mu) * std::sin(2 * M_PI * t);
  }
  o.U = TwistedHopfCycle::mixing() * o.U;
  o.T = 2 * M_PI;
  o.p = mu;
  return o;
}

/// The multipliers as the periodic continuer gets them: Newton on the collocation equations at
/// fixed μ, then tangent_and_floquet from the last Newton linearisation (the flow passed in).
FloquetResult multipliers_at(double mu) {
  const PeriodicSettings ps;  // default mesh and corrector
  Vec params(1);
  params << mu;
  PeriodicProblem prob(wrap(TwistedHopfCycle{}), params, 0, ps.ncol);
  Orbit o = hopf_cycle(ps, mu);
  const Orbit reference = o;
  Orbit along_p = o;  // the corrector's plane normal: μ is held fixed
  along_p.U.setZero();
  along_p.T = 0.0;
  along_p.p = 1.0;
  Linearization lin;
  const CorrectorResult r = prob.correct(o, reference, reference, along_p, ps.corrector, &lin);
  REQUIRE(r.converged);
  Orbit tangent;
  FloquetResult f;
  REQUIRE(prob.tangent_and_floquet(o, reference, along_p, tangent, f, &lin));
  REQUIRE(f.ok);
  return f;
}

/// Relative distance from `exact` to the nearest non-trivial multiplier.
double relative_miss(const FloquetResult& f, double exact) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < f.multipliers.size(); ++k)
    if (k != f.trivial) best = std::min(best, std::abs(f.multipliers[k] - exact) / std::abs(exact));
  return best;
}

/// The collocation transition of w' = −κw over one interval at m = 4 Gauss points is the diagonal
/// (4,4) Padé approximant of e^x, x = −κhT: the exact discrete multiplier of the damped state is
/// its product (e^−36 itself is missed by ~6e-7 relative at 40 intervals).
double damped_multiplier(const PeriodicSettings& ps) {
  auto P = [](double t) { return 1 + t / 2 + 3 * t * t / 28 + t * t * t / 84 + t * t * t * t / 1680; };
  const double x = -36.0 / ps.ntst;
  return std::pow(P(x) / P(-x), ps.ntst);
}

/// The trivial multiplier's error is bounded by how far the linearisation point (the last Newton
/// iterate) is from the collocation solution — one Newton step, below the corrector's tolerance
/// 1e-9 (here the closed-form circle, off by the discretisation error: ~5e-10 at μ = 1e-2) — plus
/// the linearised collocation's own error at the mesh points (order 2m = 8: ~1e-14 when linearised
/// at the solution itself) and rounding. 1e-8 is above all of them, and far below the other
/// multipliers' distance to 1 (≥ 2πμ ≥ 6e-4), which is the error when the wrong one is flagged.
constexpr double kTrivialBar = 1e-8;
/// The non-trivial multipliers against their closed forms, relative: the same discretisation
/// error, with room for the mission's multiplier tolerance.
constexpr double kMultiplierBar = 1e-6;

}  // namespace

TEST_CASE("near a Hopf point the trivial multiplier is the one of the flow and the amplitude multiplier is exp of minus 4 pi mu") {
  for (double mu : {1e-2, 1e-3, 1e-4}) {
    CAPTURE(mu);
    const FloquetResult f = multipliers_at(mu);
    CHECK(f.trivial_error < kTrivialBar);
    CHECK(f.multipliers[f.trivial].imag() == 0.0);
    CHECK(relative_miss(f, std::exp(-4 * M_PI * mu)) < kMultiplierBar);
    CHECK(relative_miss(f, std::exp(2 * M_PI * mu)) < kMultiplierBar);
    CHECK(relative_miss(f, damped_multiplier(PeriodicSettings{})) < kMultiplierBar);
    // One multiplier, e^{2πμ}, is outside the unit circle: the count does not include the trivial one.
    CHECK(count_unstable_multipliers(f, 0.5 * (std::exp(2 * M_PI * mu) - 1.0)) == 1);
  }
}
