// Codimension-2 points that are not there: a sign change of a test function across a pole or a
// jump, and an eigenvalue count that changes where two eigenvalues collide off the imaginary
// axis. Each problem has its curves and codimension-2 points in closed form; everything runs at
// the follower's default settings (only the parameter box is set).
// Tolerances: points on curves to the Newton tolerance (1e-10), checked to 1e-8; l1 from
// finite-difference third derivatives to ~1e-4 of max(1, |l1|); a GH point, a zero of that l1,
// to 1e-5 (the error in l1 over its slope, as in test_codim2_curves.cpp); ZH/HH to 1e-6.
#include <doctest/doctest.h>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/equilibrium_run.hpp>
#include <cont/illinois.hpp>

using namespace cont;

namespace {

/// An oscillator (x, y) with real part a and ω = 1, driven by z through r·z, and z driven by
/// r² = x² + y²: ẋ = a x − y + x (z + c r²), ẏ = x + a y + y (z + c r²), ż = b z + r².
/// Hopf curve a = 0 (origin, ω = 1); the real eigenvalue b crosses 0 at b = 0: zero-Hopf ZH at
/// (0, 0). Eliminating z (z ≈ −r²/b) gives ṙ = a r + (c − 1/b) r³, so l1 = 2(c − 1/b) (the
/// Bautin normalisation of codim2_problems.hpp: ṙ = β2 r³ ↔ l1 = 2β2): a pole at ZH, where l1
/// changes sign, and for c > 0 a true zero, GH, at b = 1/c.
struct ZeroHopfPole {
  double c = 0.0;
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], z = u[2], r2 = x * x + y * y, g = z + c * r2;
    f[0] = p[0] * x - y + x * g;
    f[1] = x + p[0] * y + y * g;
    f[2] = p[1] * z + r2;
  }
};

/// The Bautin normal form ż = (β1 + i) z + β2 z|z|² − z|z|⁴ with two stable modes (−1, −4),
/// all mixed by a fixed orthogonal matrix Q = I − 2hhᵀ: Hopf curve β1 = 0, l1 = 2β2, GH at (0, 0).
struct BautinMixed {
  std::vector<std::string> names{"beta1", "beta2"};
  Vec h;
  BautinMixed() : h(4) {
    h << 0.3, -0.5, 0.7, 0.4;
    h.normalize();
  }
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  Vec reflect(const Vec& v) const { return v - 2.0 * h.dot(v) * h; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const Vec s = reflect(u);
    const double x = s[0], y = s[1], r2 = x * x + y * y, g = p[0] + p[1] * r2 - r2 * r2;
    Vec q(4);
    q << g * x - y, x + g * y, -s[2], -4.0 * s[3];
    f = reflect(q);
  }
};

/// A Hopf curve a = 0 (oscillator with real part a, ω = 1) next to a linear block with
/// eigenvalues 1 ± √b: two real unstable eigenvalues for 0 < b < 1 that collide at b = 0 (λ = 1)
/// and leave as the complex pair 1 ± i√−b. Nothing crosses the axis: no ZH, no HH.
struct CollisionOffAxis {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    f[0] = p[0] * x - y - x * r2;
    f[1] = x + p[0] * y - y * r2;
    f[2] = u[2] + u[3];
    f[3] = p[1] * u[2] + u[3];
  }
};

/// A fold x' = −a − x² (fold curve a = 0, x = 0; equilibria x = ±√−a for a < 0) next to the same block: on the fold curve the
/// real unstable pair 1 ± √b turns complex at b = 0, off the axis: no ZH.
struct FoldCollisionOffAxis {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = -p[0] - u[0] * u[0];
    f[1] = u[1] + u[2];
    f[2] = p[1] * u[1] + u[2];
  }
};

const SpecialPoint& first_of(const EquilibriumRun& r, PointType t) {
  for (const auto& b : r.branches)
    for (const auto* sp : b.special_points(t)) return *sp;
  FAIL("no special point of the requested type");
  throw 0;
}

EquilibriumRun one_parameter(std::shared_ptr<System> sys, const Vec& params, const Vec& guess,
                             double lo, double hi) {
  Settings s;
  s.p_min = lo;
  s.p_max = hi;
  EquilibriumProblem prob(sys, params, 0);
  Labeler labels;
  return run_equilibria(prob, s, labels, start_from_guess(prob, guess, s));
}

CurveSettings box(double a_lo, double a_hi, double b_lo, double b_hi) {
  CurveSettings cs;
  cs.pa_min = a_lo, cs.pa_max = a_hi, cs.pb_min = b_lo, cs.pb_max = b_hi;
  return cs;
}

Curve hopf_curve(std::shared_ptr<System> sys, const Vec& params, const Vec& guess, double lo,
                 double hi, const CurveSettings& cs) {
  const auto run = one_parameter(sys, params, guess, lo, hi);
  const SpecialPoint& hb = first_of(run, PointType::HB);
  HopfCurveProblem P(sys, params, 0, 1);
  Vec z = P.make_start(hb.point.u, hb.point.p, params[1], hb.omega, hb.critical_vectors.col(0));
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  Labeler labels;
  return follow_curve_both_ways(P, z, cs, labels);
}

std::vector<const CurveSpecialPoint*> of_type(const Curve& c, PointType t) {
  std::vector<const CurveSpecialPoint*> out;
  for (const auto& sp : c.special)
    if (sp.type == t) out.push_back(&sp);
  return out;
}

int discontinuities_of(const Curve& c, PointType t) {
  int k = 0;
  for (const auto& d : c.discontinuities) k += d.tested == t;
  return k;
}

bool near(double got, double want, double tol) { return std::abs(got - want) <= tol * std::max(1.0, std::abs(want)); }

}  // namespace

TEST_CASE("Illinois gives the test function at the located point so that a pole is told from a zero") {
  const double root = 0.3;
  const double tol = 1e-12;
  auto run = [&](auto f) { return illinois([&](double s) -> std::optional<double> { return f(s); }, 1.0, f(0.0), f(1.0), tol, 200); };
  const IllinoisResult zero = run([&](double s) { return s - root; });
  const IllinoisResult pole = run([&](double s) { return 1.0 / (s - root); });
  const IllinoisResult jump = run([&](double s) { return s < root ? -1.0 : 1.0 + s; });
  // All three close their bracket on s = 0.3 ("converged" is about the bracket only)...
  for (const IllinoisResult* r : {&zero, &pole, &jump}) {
    CHECK(r->converged);
    CHECK(std::abs(r->s - root) <= 2 * tol);
    CHECK(r->lo <= r->s);
    CHECK(r->s <= r->hi);
  }
  // ...but only the zero has a small |f| there (scale: max |f| at the ends, 0.7, 1/0.3, 2).
  CHECK(std::abs(zero.f_s) <= 2 * tol);
  CHECK(is_zero_at(zero, 0.7, 1e-2));
  CHECK(std::abs(pole.f_s) >= 1e10);
  CHECK_FALSE(is_zero_at(pole, 1.0 / 0.3, 1e-2));
  CHECK(std::abs(jump.f_s) >= 1.0);  // one side of the jump: −1 or 1 + s
  CHECK_FALSE(is_zero_at(jump, 2.0, 1e-2));
  // The values at the bracket's ends are the unweighted ones, of opposite signs.
  CHECK(zero.f_lo * zero.f_hi <= 0.0);
  CHECK(std::abs(pole.f_lo) >= 1e10);
  CHECK(std::abs(pole.f_hi) >= 1e10);
}

TEST_CASE("zero-Hopf point where l1 has a pole and changes sign is a ZH and no GH") {
  auto sys = wrap(ZeroHopfPole{0.0});
  const Vec params{{-1.0, -0.5}};
  const Curve h = hopf_curve(sys, params, Vec::Zero(3), -1.0, 1.0, box(-1, 1, -1, 1));
  for (const auto& pt : h.points) {
    CHECK(std::abs(pt.pa) < 1e-8);
    if (std::abs(pt.pb) >= 0.1) CHECK(near(pt.data.l1, -2.0 / pt.pb, 1e-4));
  }
  CHECK(h.points.front().pb == doctest::Approx(-1.0));
  CHECK(h.points.back().pb == doctest::Approx(1.0));
  CHECK(of_type(h, PointType::GH).empty());
  const auto zh = of_type(h, PointType::ZH);
  REQUIRE(zh.size() == 1);
  CHECK(zh[0]->located == Located::converged);
  CHECK(near(zh[0]->point.pa, 0.0, 1e-6));
  CHECK(near(zh[0]->point.pb, 0.0, 1e-6));
  // The sign change of l1 is kept as a discontinuity of its test function, not a bifurcation.
  CHECK(discontinuities_of(h, PointType::GH) == 1);
}

TEST_CASE("Hopf curve with a pole of l1 at ZH and a zero of l1 at GH reports both correctly") {
  // c = 2: l1 = 2(2 − 1/b): a pole at b = 0 (ZH) and a zero at b = 1/2 (GH).
  auto sys = wrap(ZeroHopfPole{2.0});
  const Vec params{{-1.0, -0.5}};
  const Curve h = hopf_curve(sys, params, Vec::Zero(3), -1.0, 1.0, box(-1, 1, -1, 1));
  for (const auto& pt : h.points)
    if (std::abs(pt.pb) >= 0.1) CHECK(near(pt.data.l1, 2.0 * (2.0 - 1.0 / pt.pb), 1e-4));
  const auto gh = of_type(h, PointType::GH);
  REQUIRE(gh.size() == 1);
  CAPTURE(gh[0]->note);
  CHECK(gh[0]->located == Located::converged);
  CHECK(near(gh[0]->point.pa, 0.0, 1e-6));
  CHECK(near(gh[0]->point.pb, 0.5, 1e-5));
  CHECK(std::abs(gh[0]->point.data.l1) < 1e-4);
  const auto zh = of_type(h, PointType::ZH);
  REQUIRE(zh.size() == 1);
  CHECK(near(zh[0]->point.pb, 0.0, 1e-6));
}

TEST_CASE("Bautin normal form mixed with two stable modes: GH at the origin found and converged") {
  auto sys = wrap(BautinMixed{});
  const Vec params{{-1.0, -1.0}};
  const Curve h = hopf_curve(sys, params, Vec::Zero(4), -1.0, 1.0, box(-1, 1, -1.5, 1.5));
  for (const auto& pt : h.points) {
    CHECK(std::abs(pt.pa) < 1e-8);
    CHECK(near(pt.data.l1, 2.0 * pt.pb, 1e-4));
  }
  const auto gh = of_type(h, PointType::GH);
  REQUIRE(gh.size() == 1);
  CAPTURE(gh[0]->note);
  CHECK(gh[0]->located == Located::converged);
  CHECK(near(gh[0]->point.pa, 0.0, 1e-6));
  CHECK(near(gh[0]->point.pb, 0.0, 1e-5));
  CHECK(h.discontinuities.empty());
}

TEST_CASE("real unstable pair turning complex off the axis on a Hopf curve is neither ZH nor HH") {
  auto sys = wrap(CollisionOffAxis{});
  const Vec params{{-1.0, 0.3}};
  const Curve h = hopf_curve(sys, params, Vec::Zero(4), -1.0, 1.0, box(-1, 1, -0.5, 0.5));
  for (const auto& pt : h.points) CHECK(std::abs(pt.pa) < 1e-8);
  CHECK(h.points.front().pb == doctest::Approx(-0.5));
  CHECK(h.points.back().pb == doctest::Approx(0.5));
  CHECK(of_type(h, PointType::ZH).empty());
  CHECK(of_type(h, PointType::HH).empty());
  // Both counts changed at the collision b = 0: kept as notes.
  CHECK(discontinuities_of(h, PointType::ZH) == 1);
  CHECK(discontinuities_of(h, PointType::HH) == 1);
  for (const auto& d : h.discontinuities) CHECK(std::abs(d.pb) < 1e-6);
  // Two unstable eigenvalues besides the critical pair all along.
  for (const auto& pt : h.points) CHECK(pt.data.n_unstable_other == 2);
}

TEST_CASE("real unstable pair turning complex off the axis on a fold curve is no ZH") {
  auto sys = wrap(FoldCollisionOffAxis{});
  const Vec params{{-0.5, 0.3}};
  const auto run = one_parameter(sys, params, Vec{{std::sqrt(0.5), 0.0, 0.0}}, -1.0, 1.0);
  const SpecialPoint& lp = first_of(run, PointType::LP);
  FoldCurveProblem P(sys, params, 0, 1);
  Vec z = P.make_start(lp.point.u, lp.point.p, params[1], lp.critical_vectors.col(0).real());
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  Labeler labels;
  const Curve f = follow_curve_both_ways(P, z, box(-1, 1, -0.5, 0.5), labels);
  for (const auto& pt : f.points) CHECK(std::abs(pt.pa) < 1e-8);
  CHECK(f.points.front().pb == doctest::Approx(-0.5));
  CHECK(f.points.back().pb == doctest::Approx(0.5));
  CHECK(of_type(f, PointType::ZH).empty());
  CHECK(of_type(f, PointType::BT).empty());
  CHECK(of_type(f, PointType::CP).empty());
  CHECK(discontinuities_of(f, PointType::ZH) == 1);
}
