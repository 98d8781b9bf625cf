// The HGW flutter boundary as a two-parameter Hopf curve V(βη), against targets.md row 9
// (relative_wind, ζ = 0, α0 = 0: 55.714 ft/s at βη = 2 … 55.726 ft/s at βη = 144, 3 decimals)
// and against an independent one-parameter continuation in V at the curve's end βη = 2
// (agreement to the mission tolerance 1e-6 relative).
#include <doctest/doctest.h>

#include <chrono>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/equilibrium_run.hpp>

#include "models/hgw/hgw_model.hpp"

using namespace cont;

namespace {
constexpr double kFt = 0.3048;

const SpecialPoint* first_hopf(const std::shared_ptr<System>& sys, const Vec& p, int iV,
                               EquilibriumRun& keep) {
  EquilibriumProblem prob(sys, p, iV);
  Settings s;
  s.p_min = p[iV];
  s.p_max = 25.0;
  s.ds = 0.1;
  s.ds_max = 0.75;
  Labeler labels;
  keep = run_equilibria(prob, s, labels, start_from_guess(prob, Vec::Zero(sys->dim()), s));
  const auto hbs = keep.branches[0].special_points(PointType::HB);
  return hbs.empty() ? nullptr : hbs[0];
}
}  // namespace

TEST_CASE("HGW Hopf curve in V and beta_eta reproduces row 9 and the one-parameter Hopf point") {
  models::hgw::Options opt;
  opt.modes_v = opt.modes_w = opt.modes_phi = 2;
  opt.aero = "relative_wind";
  auto wing = std::make_shared<const models::hgw::HgwModel>(opt);
  auto sys = wrap(wing);
  Vec p = wing->default_params();
  const int iV = wing->param_index("V"), iB = wing->param_index("beta_eta");
  p[wing->param_index("zeta")] = 0.0;
  p[iB] = 144.0;
  p[iV] = 10.0;
  EquilibriumRun run144;
  const SpecialPoint* hb = first_hopf(sys, p, iV, run144);
  REQUIRE(hb != nullptr);

  HopfCurveProblem P(sys, p, iV, iB);
  Vec z = P.make_start(hb->point.u, hb->point.p, 144.0, hb->omega, hb->critical_vectors.col(0));
  REQUIRE(P.correct_at_fixed_pb(z, 1e-12, 20));
  CurveSettings cs;
  cs.pa_min = 5.0, cs.pa_max = 30.0, cs.pb_min = 2.0, cs.pb_max = 144.0;
  cs.ds = 1.0;
  cs.ds_max = 10.0;
  Labeler labels;
  const auto t0 = std::chrono::steady_clock::now();
  const Curve c = follow_curve_both_ways(P, z, cs, labels);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(c.stop_reason);
  CHECK(c.complete);
  REQUIRE(c.points.size() > 5);
  const CurvePoint& lo = c.points.front().pb < c.points.back().pb ? c.points.front() : c.points.back();
  const CurvePoint& hi = c.points.front().pb < c.points.back().pb ? c.points.back() : c.points.front();
  CHECK(lo.pb == doctest::Approx(2.0).epsilon(1e-9));
  CHECK(hi.pb == doctest::Approx(144.0).epsilon(1e-9));
  CHECK(std::round(lo.pa / kFt * 1000) / 1000 == doctest::Approx(55.714));
  CHECK(std::round(hi.pa / kFt * 1000) / 1000 == doctest::Approx(55.726));
  for (const auto& pt : c.points) CHECK(pt.data.l1 < 0);  // supercritical everywhere (row 8)
  MESSAGE("Hopf curve: " << c.points.size() << " points in " << secs << " s; V(2) = "
                         << lo.pa / kFt << " ft/s, V(144) = " << hi.pa / kFt << " ft/s; specials "
                         << c.special.size());
  for (const auto& sp : c.special) MESSAGE(sp.label << " at V = " << sp.point.pa << " beta_eta = " << sp.point.pb);

  // Independent check at βη = 2: one-parameter continuation in V.
  p[iB] = 2.0;
  p[iV] = 10.0;
  EquilibriumRun run2;
  const SpecialPoint* hb2 = first_hopf(sys, p, iV, run2);
  REQUIRE(hb2 != nullptr);
  CHECK(std::abs(hb2->point.p - lo.pa) <= 1e-6 * hb2->point.p);
  CHECK(std::abs(hb2->omega - lo.data.omega) <= 1e-6 * hb2->omega);
}
