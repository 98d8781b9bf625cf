// Fold-of-cycles (LPC) curves in two parameters, on the Bautin normal form whose LPC curve is
// known exactly: β1 = −β2²/4, radius² β2/2, period 2π. Mission tolerance for points on periodic
// branches: 1e-5·max(1, |p|); collocation at NTST 20 × NCOL 4 resolves a circle far better.
#include <doctest/doctest.h>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/codim2/lpc_curve.hpp>
#include <cont/codim2/lpc_from_gh.hpp>
#include <cont/codim2/lpc_sweep.hpp>
#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "codim2_problems.hpp"

using namespace cont;
using namespace cont::po;

TEST_CASE("Bautin normal form: the LPC curve beta1 = -beta2^2/4 from a one-parameter LPC") {
  auto sys = wrap(codim2problems::Bautin{});
  const Vec params{{-1.0, 1.0}};
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  EquilibriumProblem eq(sys, params, 0);
  Labeler labels;
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, Vec::Zero(3), s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(hbs.size() == 1);
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  ps.p_min = -1.0;
  ps.p_max = 1.0;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  PeriodicContinuer lco(prob, ps, labels,
                        start_from_hopf(prob, hbs[0]->point.u, hbs[0]->point.p, hbs[0]->omega,
                                        hbs[0]->critical_vectors.col(0), ps, hbs[0]->label),
                        2);
  while (lco.advance()) {
  }
  const PeriodicSpecialPoint* lpc = nullptr;
  for (const auto& sp : lco.branch().special)
    if (sp.type == PointType::LPC) lpc = &sp;
  REQUIRE(lpc != nullptr);

  LpcCurveSettings cs;
  cs.pa_min = -2.0, cs.pa_max = 1.0, cs.pb_min = 0.05, cs.pb_max = 2.0;
  const LpcCurve c = follow_lpc_curve(sys, params, 0, 1, lpc->point.orbit, cs, labels);
  INFO(c.stop_reason);
  CHECK(c.complete);
  REQUIRE(c.points.size() > 10);
  for (const auto& pt : c.points) {
    CHECK(std::abs(pt.pa + pt.pb * pt.pb / 4) <= 1e-6);
    CHECK(pt.period == doctest::Approx(2 * M_PI).epsilon(1e-7));
    CHECK(pt.max[0] == doctest::Approx(std::sqrt(pt.pb / 2)).epsilon(1e-5));
  }
  // Ends: the p_b bounds, both labelled EP.
  REQUIRE(c.ends.size() == 2);
  CHECK(c.points.front().pb == doctest::Approx(0.05).epsilon(1e-9));
  CHECK(c.points.back().pb == doctest::Approx(2.0).epsilon(1e-9));
}

TEST_CASE("Bautin normal form: switching at GH onto the LPC curve that ends back at GH") {
  auto sys = wrap(codim2problems::Bautin{});
  const Vec params{{-1.0, -1.0}};
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  EquilibriumProblem eq(sys, params, 0);
  Labeler labels;
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, Vec::Zero(3), s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(hbs.size() == 1);
  HopfCurveProblem P(sys, params, 0, 1);
  Vec z = P.make_start(hbs[0]->point.u, hbs[0]->point.p, params[1], hbs[0]->omega,
                       hbs[0]->critical_vectors.col(0));
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  CurveSettings hs;
  hs.pa_min = -1, hs.pa_max = 1, hs.pb_min = -1, hs.pb_max = 1;
  const Curve hopf = follow_curve_both_ways(P, z, hs, labels);
  const CurveSpecialPoint* gh = nullptr;
  for (const auto& sp : hopf.special)
    if (sp.type == PointType::GH) gh = &sp;
  REQUIRE(gh != nullptr);

  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.01;
  ps.p_min = -1.0;
  ps.p_max = 1.0;
  double pb_value = 0.0;
  std::string why;
  const auto lpc = lpc_near_generalised_hopf(sys, params, 0, 1, hopf, *gh, ps, pb_value, &why);
  INFO(why);
  REQUIRE(lpc.has_value());
  CHECK(pb_value > 0.0);  // the subcritical side
  CHECK(std::abs(lpc->p + pb_value * pb_value / 4) < 1e-6);

  Vec params2 = params;
  params2[1] = pb_value;
  LpcCurveSettings cs;
  cs.pa_min = -2.0, cs.pa_max = 1.0, cs.pb_min = -1.0, cs.pb_max = 1.0;
  const LpcCurve c = follow_lpc_curve(sys, params2, 0, 1, *lpc, cs, labels);
  INFO(c.stop_reason);
  REQUIRE(c.points.size() > 5);
  for (const auto& pt : c.points) CHECK(std::abs(pt.pa + pt.pb * pt.pb / 4) <= 1e-6);
  // One end shrinks onto the equilibrium at GH (β = 0), the other is the p_b = 1 bound.
  const auto& lo = c.points.front().pb < c.points.back().pb ? c.points.front() : c.points.back();
  CHECK(lo.pb < 1e-3);  // the last point before the cycle vanishes: within one step of GH
  CHECK(c.stop_reason.find("generalised Hopf") != std::string::npos);

  // The same through the sweep's entry point, as a Curve of type LPC.
  std::vector<std::string> notes;
  const auto curves = lpc_curves_from_gh(sys, params, 0, 1, {hopf}, ps, cs, labels,
                                         [&](const std::string& s) { notes.push_back(s); });
  REQUIRE(curves.size() == 1);
  CHECK(notes.empty());
  CHECK(curves[0].type == PointType::LPC);
  CHECK(curves[0].from == std::vector<std::string>{gh->label});
  CHECK(curves[0].special.size() == 2);  // the two ends
  for (const auto& pt : curves[0].points) {
    CHECK(std::abs(pt.pa + pt.pb * pt.pb / 4) <= 1e-6);
    CHECK(pt.data.period == doctest::Approx(2 * M_PI).epsilon(1e-7));
  }
}
