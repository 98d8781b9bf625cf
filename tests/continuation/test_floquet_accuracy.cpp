// Floquet multipliers of very different sizes, each accurate relative to itself (issue 13, item
// 10): the periodic QZ on the collocation chain against products with known eigenvalues, and a
// cycle with a strongly unstable state (multiplier e^36) whose PD must still be found and switched.
#include <doctest/doctest.h>

#include <Eigen/QR>
#include <algorithm>
#include <random>

#include <cont/equilibrium_run.hpp>
#include <cont/po/floquet.hpp>
#include <cont/po/period_doubling.hpp>
#include <cont/po/periodic_continuer.hpp>
#include <cont/po/periodic_schur.hpp>

#include "problems.hpp"

using namespace cont;
using namespace cont::po;

namespace {

Mat random_orthogonal(int n, std::mt19937& gen) {
  std::normal_distribution<double> d;
  Mat X(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) X(i, j) = d(gen);
  Eigen::HouseholderQR<Mat> qr(X);
  return qr.householderQ();
}

/// Relative distance from `exact` to the nearest of `got`.
double relative_miss(const CVec& got, Complex exact) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < got.size(); ++k) best = std::min(best, std::abs(got[k] - exact) / std::abs(exact));
  return best;
}

/// A chain of N condensed blocks A_j u_j + B_j u_{j+1} = 0 whose transition −B_j⁻¹A_j =
/// Q_{j+1} T_j Q_jᵀ (Q_j random orthogonal, Q_N = Q_0): the monodromy is similar to Π T_j, block
/// diagonal with known eigenvalues. A_j, B_j carry a further random orthogonal row mixing W_j.
struct KnownChain {
  std::vector<CondensedInterval> cond;
  std::vector<Complex> exact;
};

KnownChain known_chain(int n, int N, double log10_span) {
  std::mt19937 gen(7);
  std::vector<Mat> Q(N + 1);
  for (int j = 0; j < N; ++j) Q[j] = random_orthogonal(n, gen);
  Q[N] = Q[0];
  // Moduli 10^e with e evenly from −span to +span; the middle one exactly 1 (the trivial
  // multiplier); the first two a complex pair of argument 1; the third negative.
  Vec e(n);
  for (int i = 0; i < n; ++i) e[i] = -log10_span + 2.0 * log10_span * i / (n - 1);
  e[n / 2] = 0.0;
  KnownChain kc;
  kc.cond.resize(N);
  for (int j = 0; j < N; ++j) {
    Mat T = Mat::Zero(n, n);
    for (int i = 0; i < n; ++i) T(i, i) = std::pow(10.0, e[i] / N);
    if (j == 0) T(2, 2) = -T(2, 2);
    const double r = T(0, 0), th = 1.0 / N;
    T.topLeftCorner(2, 2) << r * std::cos(th), -r * std::sin(th), r * std::sin(th), r * std::cos(th);
    const Mat W = random_orthogonal(n, gen);
    kc.cond[j].A = -W * T * Q[j].transpose();
    kc.cond[j].B = W * Q[j + 1].transpose();
  }
  kc.exact.push_back(std::polar(std::pow(10.0, e[0]), 1.0));
  kc.exact.push_back(std::polar(std::pow(10.0, e[0]), -1.0));
  kc.exact.push_back(-std::pow(10.0, e[2]));
  for (int i = 3; i < n; ++i) kc.exact.push_back(std::pow(10.0, e[i]));
  return kc;
}

/// Mission bar for the linear algebra: every multiplier to 1e-8 relative (rounding, eps per
/// factor, accumulates over N = 160 factors to ~1e-13: the bar leaves room for conditioning).
constexpr double kRelativeBar = 1e-8;

}  // namespace

TEST_CASE("Floquet multipliers spanning 1e-20 to 1e20 over 160 blocks are each found to 1e-8 relative") {
  const int n = 9, N = 160;
  const KnownChain kc = known_chain(n, N, 20.0);
  const FloquetResult f = floquet_multipliers(kc.cond, n);
  REQUIRE(f.ok);
  CHECK(f.periodic_schur);
  for (const Complex& mu : kc.exact) CHECK(relative_miss(f.multipliers, mu) < kRelativeBar);
  // The trivial one (exactly 1) is marked, and its error is the accuracy figure.
  CHECK(f.multipliers[f.trivial].real() == doctest::Approx(1.0).epsilon(kRelativeBar));
  CHECK(f.trivial_error < kRelativeBar);
  // Real multipliers come out exactly real, the pair exactly conjugate (the detection relies on it).
  int real = 0;
  for (int i = 0; i < n; ++i) real += f.multipliers[i].imag() == 0.0;
  CHECK(real == n - 2);
}

TEST_CASE("periodic QZ eigenvalues of a product with no grouping equal the known ones") {
  // Every factor kept as its own pencil (no intervals multiplied out): the QZ sweeps alone.
  const int n = 7, N = 40;
  const KnownChain kc = known_chain(n, N, 12.0);
  std::vector<Mat> A, E;
  for (const auto& c : kc.cond) A.push_back(-c.A), E.push_back(c.B);
  const PeriodicEigenvalues pe = periodic_eigenvalues(A, E);
  REQUIRE(pe.ok);
  for (const Complex& mu : kc.exact) CHECK(relative_miss(pe.values, mu) < kRelativeBar);
}

namespace {
/// The unit circle (x, y) with ω = 1 (T = 2π, radial multiplier e^{−2T}); a half-turn subsystem
/// (a, b) — in the frame turning by θ/2 with the orbit's angle θ it is diag(p − 1/4, −1) with a
/// cubic saturation, so its multipliers are −e^{(p − 1/4)T} (crossing −1 at p = 1/4) and −e^{−T},
/// and past p = 1/4 the period-2T orbit has |(a, b)| = √(p − 1/4); z' = κz and w' = −κw with κT =
/// 36: multipliers e^{±36}, a strongly unstable cycle with a very strongly damped direction. The
/// model's states are these six mixed by a fixed orthogonal Q (u = Q v): decoupled states would
/// keep the monodromy block diagonal through any orthogonal reduction, and hide the loss.
struct CircleWithStiffStates {
  std::vector<std::string> names{"p"};
  static constexpr double kappa = 36.0 / (2.0 * M_PI);
  Mat Q = mixing();
  static Mat mixing() {
    std::mt19937 gen(3);
    return random_orthogonal(6, gen);
  }
  int dim() const { return 6; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const Vec v = Q.transpose() * u;
    const double x = v[0], y = v[1], a = v[2], b = v[3], r2 = x * x + y * y, r = std::sqrt(r2);
    Vec g(6);
    g[0] = (1 - r2) * x - y;
    g[1] = x + (1 - r2) * y;
    const double l1 = p[0] - 0.25, l2 = -1.0, c = x / r, s = y / r;
    const double avg = 0.5 * (l1 + l2), dif = 0.5 * (l1 - l2), sat = a * a + b * b;
    g[2] = -0.5 * b + (avg + dif * c) * a + dif * s * b - sat * a;
    g[3] = 0.5 * a + dif * s * a + (avg - dif * c) * b - sat * b;
    g[4] = kappa * v[4];
    g[5] = -kappa * v[5];
    f = Q * g;
  }
};

/// The collocation transition of y' = λy over one interval at m = 4 Gauss points: the diagonal
/// (4,4) Padé approximant of e^x, x = λ·h·T — the exact discrete multiplier is its product.
double pade44(double x) {
  auto P = [](double t) { return 1 + t / 2 + 3 * t * t / 28 + t * t * t / 84 + t * t * t * t / 1680; };
  return P(x) / P(-x);
}

Orbit unit_circle(int N, int m, double p) {
  Orbit o;
  o.mesh = uniform_mesh(N);
  o.m = m;
  o.U = Mat::Zero(6, N * m + 1);
  for (int c = 0; c < o.nodes(); ++c) {
    const int j = std::min(c / m, N - 1);
    const double t = o.mesh[j] + (c - j * m) * o.h(j) / m;
    o.U(0, c) = std::cos(2 * M_PI * t);
    o.U(1, c) = std::sin(2 * M_PI * t);
  }
  o.U = CircleWithStiffStates::mixing() * o.U;  // into the model's states
  o.T = 2 * M_PI;
  o.p = p;
  return o;
}

PeriodicStart circle_start(const PeriodicSettings& ps) {
  PeriodicStart st;
  st.orbit = unit_circle(ps.ntst, ps.ncol, 0.0);
  st.tangent = st.orbit;
  st.tangent.U.setZero();
  st.tangent.T = 0.0;
  st.tangent.p = 1.0;
  st.reference = st.orbit;
  st.from = "start";
  return st;
}
}  // namespace

TEST_CASE("collocation multipliers e^36 and e^-36 with a multiplier near -1 are each accurate") {
  const PeriodicSettings ps;  // default mesh
  Vec params(1);
  params << 0.25;
  PeriodicProblem prob(wrap(CircleWithStiffStates{}), params, 0, ps.ncol);
  const Orbit o = unit_circle(ps.ntst, ps.ncol, 0.25);
  Orbit tangent = o, t;
  tangent.U.setZero();
  tangent.T = 0.0;
  tangent.p = 1.0;
  FloquetResult f;
  REQUIRE(prob.tangent_and_floquet(o, o, tangent, t, f));
  REQUIRE(f.ok);
  // The decoupled linear states: the discrete multipliers are known exactly (Padé products).
  const double h = 36.0 / ps.ntst;  // κ·T/N
  const double up = std::pow(pade44(h), ps.ntst), down = std::pow(pade44(-h), ps.ntst);
  CHECK(relative_miss(f.multipliers, up) < kRelativeBar);
  CHECK(relative_miss(f.multipliers, down) < kRelativeBar);
  // The rest to the collocation's own accuracy (order 2m at the mesh points: ~1e-10 here; 1e-7
  // is the mission's multiplier tolerance with room): −1 at p = 1/4, −e^{−T}, e^{−2T}, 1.
  constexpr double kDiscretisation = 1e-7;
  const double T = 2 * M_PI;
  CHECK(relative_miss(f.multipliers, -1.0) < kDiscretisation);
  CHECK(relative_miss(f.multipliers, -std::exp(-T)) < kDiscretisation);
  CHECK(relative_miss(f.multipliers, std::exp(-2 * T)) < kDiscretisation);
  CHECK(f.trivial_error < kDiscretisation);
}

namespace {
PeriodicBranch follow_stiff_cycle(Labeler& labels) {
  PeriodicSettings ps;  // defaults, but for the parameter range
  ps.p_min = 0.0;
  ps.p_max = 0.5;
  Vec params(1);
  params << 0.0;
  PeriodicProblem prob(wrap(CircleWithStiffStates{}), params, 0, ps.ncol);
  PeriodicContinuer run(prob, ps, labels, circle_start(ps), 1);
  while (run.advance()) {
  }
  return std::move(run).take_branch();
}
}  // namespace

TEST_CASE("a PD at p = 0.25 is found on a cycle with a multiplier e^36 at default settings") {
  Labeler labels;
  const PeriodicBranch br = follow_stiff_cycle(labels);
  std::vector<const PeriodicSpecialPoint*> pd;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PD) pd.push_back(&sp);
  REQUIRE(pd.size() == 1);
  // Mission tolerance on periodic branches: |Δp| ≤ 1e-5·max(1, |p|).
  CHECK(pd[0]->point.orbit.p == doctest::Approx(0.25).epsilon(1e-5));
  CHECK(pd[0]->multiplier.real() == doctest::Approx(-1.0).epsilon(1e-5));
  for (const auto& pt : br.points) CHECK(pt.floquet.trivial_error < 1e-6);
}

TEST_CASE("PD switching next to a multiplier e^36 gives the doubled orbit of transverse radius the root of p - 0.25") {
  Labeler labels;
  const PeriodicBranch br = follow_stiff_cycle(labels);
  const PeriodicSpecialPoint* pd = nullptr;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PD) pd = &sp;
  REQUIRE(pd != nullptr);
  PeriodicSettings ps;
  ps.p_min = 0.0;
  ps.p_max = 0.5;
  Vec params(1);
  params << 0.0;
  PeriodicProblem prob(wrap(CircleWithStiffStates{}), params, 0, ps.ncol);
  PeriodicContinuer run(prob, ps, labels, start_from_period_doubling(prob, pd->point.orbit, pd->label), 2);
  while (run.advance()) {
  }
  const PeriodicBranch& d = run.branch();
  REQUIRE(d.points.size() > 3);
  CHECK(d.points.back().orbit.p == doctest::Approx(0.5).epsilon(1e-9));
  for (std::size_t i = 1; i < d.points.size(); ++i) {
    const Orbit& o = d.points[i].orbit;
    CHECK(o.T == doctest::Approx(4 * M_PI).epsilon(1e-8));  // twice the period 2π
    const Vec v = CircleWithStiffStates::mixing().transpose() * o.U.col(0);
    // Superconvergent collocation at mesh points: the radius to 1e-6 absolute (it goes to 0 at
    // the PD point, where no relative claim can hold).
    CHECK(std::hypot(v[2], v[3]) == doctest::Approx(std::sqrt(o.p - 0.25)).epsilon(1e-6));
    CHECK(std::abs(v[4]) < 1e-8);  // z stays 0: the e^36 direction was not excited
  }
}
