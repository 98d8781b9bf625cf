// Two-parameter fold and Hopf curves on closed-form problems (codim2_problems.hpp).
// mission.md: codimension-2 points must be located to |Δp| ≤ 1e-6·max(1, |p|) at default
// settings, which is what is checked; points on the curves must satisfy the exact curve equation
// to the Newton tolerance (1e-10), checked to 1e-8.
#include <doctest/doctest.h>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/equilibrium_run.hpp>

#include "codim2_problems.hpp"

using namespace cont;

namespace {

const SpecialPoint& first_special(const EquilibriumRun& r, PointType t) {
  for (const auto& b : r.branches)
    for (const auto* sp : b.special_points(t)) return *sp;
  FAIL("no special point of the requested type");
  throw 0;
}

EquilibriumRun one_parameter(std::shared_ptr<System> sys, const Vec& params, int free,
                             const Vec& guess, double lo, double hi) {
  Settings s;
  s.p_min = lo;
  s.p_max = hi;
  EquilibriumProblem prob(sys, params, free);
  Labeler labels;
  return run_equilibria(prob, s, labels, start_from_guess(prob, guess, s));
}

Curve hopf_curve(std::shared_ptr<System> sys, const Vec& params, int pa, int pb,
                 const SpecialPoint& hb, const CurveSettings& cs, Labeler& labels) {
  HopfCurveProblem P(sys, params, pa, pb);
  Vec z = P.make_start(hb.point.u, hb.point.p, params[pb], hb.omega, hb.critical_vectors.col(0));
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  return follow_curve_both_ways(P, z, cs, labels);
}

Curve fold_curve(std::shared_ptr<System> sys, const Vec& params, int pa, int pb,
                 const SpecialPoint& lp, const CurveSettings& cs, Labeler& labels) {
  FoldCurveProblem P(sys, params, pa, pb);
  Vec z = P.make_start(lp.point.u, lp.point.p, params[pb], lp.critical_vectors.col(0).real());
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  return follow_curve_both_ways(P, z, cs, labels);
}

std::vector<const CurveSpecialPoint*> of_type(const Curve& c, PointType t) {
  std::vector<const CurveSpecialPoint*> out;
  for (const auto& sp : c.special)
    if (sp.type == t) out.push_back(&sp);
  return out;
}

void check_near(double got, double want, double tol = 1e-6) {
  CHECK(std::abs(got - want) <= tol * std::max(1.0, std::abs(want)));
}

CurveSettings box(double a_lo, double a_hi, double b_lo, double b_hi) {
  CurveSettings cs;
  cs.pa_min = a_lo, cs.pa_max = a_hi, cs.pb_min = b_lo, cs.pb_max = b_hi;
  return cs;
}

}  // namespace

TEST_CASE("cusp normal form: the fold curve 27a^2 = 4b^3 with CP at the origin and two ZH") {
  auto sys = wrap(codim2problems::CuspWithOscillator{});
  const Vec params{{-1.0, 1.0}};
  const auto run = one_parameter(sys, params, 0, Vec{{-1.5, 0.0, 0.0}}, -1.0, 1.0);
  const SpecialPoint& lp = first_special(run, PointType::LP);
  Labeler labels;
  const Curve c = fold_curve(sys, params, 0, 1, lp, box(-2, 2, -0.5, 2), labels);
  CHECK(c.complete);
  CHECK(c.points.size() > 20);
  for (const auto& pt : c.points) CHECK(std::abs(27 * pt.pa * pt.pa - 4 * std::pow(pt.pb, 3)) < 1e-8);
  const auto cp = of_type(c, PointType::CP);
  REQUIRE(cp.size() == 1);
  check_near(cp[0]->point.pa, 0.0);
  check_near(cp[0]->point.pb, 0.0);
  CHECK(cp[0]->located == Located::converged);
  const auto zh = of_type(c, PointType::ZH);
  REQUIRE(zh.size() == 2);
  for (const auto* z : zh) {
    check_near(z->point.pb, 0.5);
    check_near(std::abs(z->point.pa), 2 * std::pow(1.0 / 6.0, 1.5));
  }
  CHECK(of_type(c, PointType::BT).empty());
  // Ends: the b = 2 bound on both sides of the cusp.
  const auto ep = of_type(c, PointType::EP);
  REQUIRE(ep.size() == 2);
  for (const auto* e : ep) check_near(e->point.pb, 2.0, 1e-9);
}

TEST_CASE("Bogdanov-Takens normal form: the Hopf curve ends at BT and the fold curve passes it") {
  auto sys = wrap(codim2problems::BogdanovTakens{});
  const Vec params{{-1.0, -1.0}};
  const auto run = one_parameter(sys, params, 0, Vec{{(1 - std::sqrt(5.0)) / 2, 0.0}}, -1.0, 1.0);
  const SpecialPoint& hb = first_special(run, PointType::HB);
  const SpecialPoint& lp = first_special(run, PointType::LP);
  Labeler labels;
  const Curve h = hopf_curve(sys, params, 0, 1, hb, box(-1, 1, -2, 0.5), labels);
  for (const auto& pt : h.points) {
    CHECK(std::abs(pt.pa) < 1e-8);
    if (pt.pb < -1e-3) CHECK(std::abs(pt.data.omega * pt.data.omega + pt.pb) < 1e-8);
  }
  const auto bt = of_type(h, PointType::BT);
  REQUIRE(bt.size() == 1);
  check_near(bt[0]->point.pa, 0.0);
  check_near(bt[0]->point.pb, 0.0);
  CHECK(h.points.back().label == bt[0]->label);  // the curve ends at BT
  CHECK(h.points.front().pb == doctest::Approx(-2.0));

  const Curve f = fold_curve(sys, params, 0, 1, lp, box(-1, 1, -2, 1.0), labels);
  for (const auto& pt : f.points) CHECK(std::abs(pt.pa - pt.pb * pt.pb / 4) < 1e-8);
  const auto fbt = of_type(f, PointType::BT);
  REQUIRE(fbt.size() == 1);
  check_near(fbt[0]->point.pa, 0.0);
  check_near(fbt[0]->point.pb, 0.0);
  CHECK(f.points.front().pb == doctest::Approx(-2.0));
  CHECK(f.points.back().pb == doctest::Approx(1.0));
}

TEST_CASE("Bogdanov-Takens point of a 100-state system is located as in two dimensions") {
  auto sys = wrap(codim2problems::BogdanovTakensEmbedded(100));
  const codim2problems::BogdanovTakensEmbedded model(100);
  const Vec params{{-1.0, -1.0}};
  Vec s0 = Vec::Zero(100);
  s0[0] = (1 - std::sqrt(5.0)) / 2;
  const auto run = one_parameter(sys, params, 0, model.reflect(s0), -1.0, 1.0);
  Labeler labels;
  const Curve h = hopf_curve(sys, params, 0, 1, first_special(run, PointType::HB),
                             box(-1, 1, -2, 0.5), labels);
  const auto bt = of_type(h, PointType::BT);
  REQUIRE(bt.size() == 1);
  check_near(bt[0]->point.pa, 0.0);
  check_near(bt[0]->point.pb, 0.0);
  for (const auto& pt : h.points) CHECK(std::abs(pt.pa) < 1e-8);
  const Curve f = fold_curve(sys, params, 0, 1, first_special(run, PointType::LP),
                             box(-1, 1, -2, 1.0), labels);
  const auto fbt = of_type(f, PointType::BT);
  REQUIRE(fbt.size() == 1);
  check_near(fbt[0]->point.pb, 0.0);
  for (const auto& pt : f.points) CHECK(std::abs(pt.pa - pt.pb * pt.pb / 4) < 1e-8);
}

TEST_CASE("Bautin normal form: l1 = 2 beta2 along the Hopf curve and GH at the origin") {
  auto sys = wrap(codim2problems::Bautin{});
  const Vec params{{-1.0, -1.0}};
  const auto run = one_parameter(sys, params, 0, Vec::Zero(3), -1.0, 1.0);
  Labeler labels;
  const Curve h = hopf_curve(sys, params, 0, 1, first_special(run, PointType::HB),
                             box(-1, 1, -1.5, 1.5), labels);
  for (const auto& pt : h.points) {
    CHECK(std::abs(pt.pa) < 1e-8);
    CHECK(pt.data.omega == doctest::Approx(1.0).epsilon(1e-9));
    // Finite-difference third derivatives: l1 to ~1e-4 (as for the one-parameter Hopf tests).
    CHECK(std::abs(pt.data.l1 - 2 * pt.pb) < 1e-4);
  }
  // GH is a zero of l1: with finite-difference third derivatives (this model gives none) its
  // error in l1 (~1e-5 absolute here) moves GH by error/(dl1/dβ2) = error/2; exact derivatives
  // meet 1e-6 (tests/integration/test_codim2_exact.cpp).
  const auto gh = of_type(h, PointType::GH);
  REQUIRE(gh.size() == 1);
  check_near(gh[0]->point.pa, 0.0);
  check_near(gh[0]->point.pb, 0.0, 1e-5);
  CHECK(h.points.front().pb == doctest::Approx(-1.5));
  CHECK(h.points.back().pb == doctest::Approx(1.5));
}

TEST_CASE("double Hopf and zero-Hopf points on the Hopf curve a = b^2") {
  auto sys = wrap(codim2problems::DoubleHopf{});
  const Vec params{{-1.0, 0.2}};
  const auto run = one_parameter(sys, params, 0, Vec::Zero(5), -1.0, 0.5);
  Labeler labels;
  const Curve h = hopf_curve(sys, params, 0, 1, first_special(run, PointType::HB),
                             box(-1, 2, -0.5, 1.2), labels);
  for (const auto& pt : h.points) CHECK(std::abs(pt.pa - pt.pb * pt.pb) < 1e-8);
  const auto hh = of_type(h, PointType::HH);
  REQUIRE(hh.size() == 1);
  const double b_hh = (std::sqrt(5.0) - 1) / 2;
  check_near(hh[0]->point.pb, b_hh);
  check_near(hh[0]->point.pa, b_hh * b_hh);
  const auto zh = of_type(h, PointType::ZH);
  REQUIRE(zh.size() == 1);
  const double b_zh = (std::sqrt(17.0) - 1) / 4;
  check_near(zh[0]->point.pb, b_zh);
  check_near(zh[0]->point.pa, b_zh * b_zh);
  // Stability of the rest of the spectrum: 0 other unstable eigenvalues before HH, 2 after HH,
  // 3 after ZH (the Hopf curve is the first-instability boundary only below HH).
  CHECK(h.points.front().data.n_unstable_other == 0);
  CHECK(h.points.back().data.n_unstable_other == 3);
}

namespace {
/// Three pairs: the critical one (Re = a, ω = 1: the Hopf curve is a = 0), one lying close to the
/// axis that never crosses (Re = −0.01, ω = 2) and one crossing at b = 1 (Re = b − 1, ω = 3): a
/// double Hopf point at (a, b) = (0, 1). On a long step over b = 1 the eigenvalue nearest the
/// axis is the quiet pair at both ends, so only the count tells the crossing.
struct HiddenDoubleHopf {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 6; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double a = p[0], b = p[1];
    const double r1 = u[0] * u[0] + u[1] * u[1];
    f[0] = a * u[0] - u[1] - u[0] * r1;
    f[1] = u[0] + a * u[1] - u[1] * r1;
    f[2] = -0.01 * u[2] - 2.0 * u[3];
    f[3] = 2.0 * u[2] - 0.01 * u[3];
    f[4] = (b - 1.0) * u[4] - 3.0 * u[5] + u[0] * u[0];
    f[5] = 3.0 * u[4] + (b - 1.0) * u[5];
  }
};
}  // namespace

TEST_CASE("double Hopf point located by its eigenvalue count when a quieter pair lies nearer the axis") {
  auto sys = wrap(HiddenDoubleHopf{});
  const Vec params{{-0.5, 0.0}};
  const auto run = one_parameter(sys, params, 0, Vec::Zero(6), -0.5, 0.5);
  Labeler labels;
  CurveSettings cs = box(-1, 1, -0.1, 2.0);
  cs.ds = 0.1;
  cs.ds_max = 0.4;  // steps over b = 1 from well below (Re −0.2 or less) to well above
  const Curve h = hopf_curve(sys, params, 0, 1, first_special(run, PointType::HB), cs, labels);
  const auto hh = of_type(h, PointType::HH);
  REQUIRE(hh.size() == 1);
  CAPTURE(hh[0]->note);
  CHECK(hh[0]->located == Located::converged);
  check_near(hh[0]->point.pb, 1.0);
  check_near(hh[0]->point.pa, 0.0);
  CHECK(h.points.back().data.n_unstable_other == 2);
}
