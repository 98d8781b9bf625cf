// A generalised Hopf (Bautin) point of a user expression model (exact B and C), against the
// closed form of Guckenheimer & Holmes (1983, eq. 3.4.11): for
//   x' = m x − ωy + f(x, y),  y' = ωx + m y + g(x, y),  m = μ − 0.3 b1²,
// the Hopf curve is μ = 0.3 b1² and the cubic coefficient a of r' = a r³ is linear in b1
// (f_xxx = 6 b1): a = 0 at b1* = −(f_xyy + g_xxy + g_yyy + Q/ω)/6 with Q the quadratic term.
#include <doctest/doctest.h>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/equilibrium_run.hpp>

#include "models/expression/expression_model.hpp"

using namespace cont;

TEST_CASE("GH of a planar system with quadratic and cubic terms matches the closed form to 1e-6") {
  const double a1 = 0.3, a2 = -0.7, a3 = 0.2, b2 = 0.1;
  const double c1 = 0.4, c2 = 0.25, c3 = -0.6, d1 = -0.2, d2 = -0.3, w = 1.3;
  auto model = std::make_shared<const models::ExpressionModel>(
      std::vector<std::string>{"x", "y"},
      std::vector<std::pair<std::string, double>>{
          {"mu", -1.0}, {"b1", -1.0}, {"w", w}, {"a1", a1}, {"a2", a2}, {"a3", a3}, {"b2", b2},
          {"c1", c1}, {"c2", c2}, {"c3", c3}, {"d1", d1}, {"d2", d2}},
      std::vector<std::pair<std::string, std::string>>{
          {"x", "(mu - 0.3*b1^2)*x - w*y + a1*x^2 + a2*x*y + a3*y^2 + b1*x^3 + b2*x*y^2"},
          {"y", "w*x + (mu - 0.3*b1^2)*y + c1*x^2 + c2*x*y + c3*y^2 + d1*x^2*y + d2*y^3"}});
  const double fxx = 2 * a1, fxy = a2, fyy = 2 * a3, fxyy = 2 * b2;
  const double gxx = 2 * c1, gxy = c2, gyy = 2 * c3, gxxy = 2 * d1, gyyy = 6 * d2;
  const double Q = fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy;
  const double b1_gh = -(fxyy + gxxy + gyyy + Q / w) / 6.0;

  auto sys = wrap(model);
  Vec params = model->default_params();
  EquilibriumProblem prob(sys, params, 0);
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  Labeler labels;
  const auto run = run_equilibria(prob, s, labels, start_from_guess(prob, Vec::Zero(2), s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(hbs.size() == 1);
  const SpecialPoint& hb = *hbs[0];

  HopfCurveProblem P(sys, params, 0, 1);
  Vec z = P.make_start(hb.point.u, hb.point.p, params[1], hb.omega, hb.critical_vectors.col(0));
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  CurveSettings cs;
  cs.pa_min = -1, cs.pa_max = 2, cs.pb_min = -2, cs.pb_max = 2;
  const Curve c = follow_curve_both_ways(P, z, cs, labels);
  for (const auto& pt : c.points) CHECK(std::abs(pt.pa - 0.3 * pt.pb * pt.pb) < 1e-8);
  int n_gh = 0;
  for (const auto& sp : c.special) {
    if (sp.type != PointType::GH) continue;
    ++n_gh;
    CHECK(std::abs(sp.point.pb - b1_gh) <= 1e-6 * std::max(1.0, std::abs(b1_gh)));
    CHECK(std::abs(sp.point.pa - 0.3 * b1_gh * b1_gh) <= 1e-6);
    CHECK(sp.located == Located::converged);
  }
  CHECK(n_gh == 1);
  MESSAGE("b1* = " << b1_gh);
}
