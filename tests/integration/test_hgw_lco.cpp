// The HGW limit-cycle branches against targets.md (Spec column; 2+2+2 modes as there).
// Periodic points are located to the mission tolerance 1e-5 relative; every Spec value is checked to
// half a unit of its last digit (aerobif_test::half_unit), the rounding of the reference: speeds in
// ft/s to 4 digits (7e-5 relative), the period 1.471 s (3.4e-4), amplitudes to 3 digits (1.1e-3 to
// 4.5e-3). Approx(...).epsilon(e) of the amplitudes was absolute (q_v1 to ±5.6 %, v_mid ±5 %).
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "models/hgw/hgw_model.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;
using namespace cont::po;
using aerobif_test::half_unit;

namespace {
constexpr double ft = 0.3048;

struct LcoRun {
  PeriodicBranch branch;
  std::shared_ptr<const models::hgw::HgwModel> wing;
  Vec params;
  const PeriodicSpecialPoint* first(PointType t) const {
    for (const auto& sp : branch.special)
      if (sp.type == t) return &sp;
    return nullptr;
  }
  /// max − min over the orbit of a monitor (index) or of a state.
  double peak_to_peak_state(const Orbit& o, int i) const {
    const CollocationScheme cs(o.m);
    const Mat S = sample(o, cs, 8);
    return S.row(i).maxCoeff() - S.row(i).minCoeff();
  }
  double peak_to_peak_monitor(const Orbit& o, int k) const {
    const CollocationScheme cs(o.m);
    const Mat S = sample(o, cs, 8);
    Vec p = params, mon(4);
    p[wing->param_index("V")] = o.p;
    double lo = 1e300, hi = -1e300;
    for (int c = 0; c < S.cols(); ++c) {
      wing->monitors(S.col(c), p, mon);
      lo = std::min(lo, mon[k]);
      hi = std::max(hi, mon[k]);
    }
    return hi - lo;
  }
};

LcoRun lco(const std::string& aero, double zeta, std::vector<double> at) {
  models::hgw::Options opt;
  opt.modes_v = opt.modes_w = opt.modes_phi = 2;
  opt.aero = aero;
  LcoRun r;
  r.wing = std::make_shared<const models::hgw::HgwModel>(opt);
  auto sys = wrap(r.wing);
  r.params = r.wing->default_params();
  const int iV = r.wing->param_index("V");
  r.params[r.wing->param_index("zeta")] = zeta;
  r.params[iV] = 20 * ft;
  Settings s;
  s.p_min = 20 * ft;
  s.p_max = 80 * ft;
  s.ds = 0.01 * (s.p_max - s.p_min);
  s.ds_max = 0.05 * (s.p_max - s.p_min);
  EquilibriumProblem eq(sys, r.params, iV);
  Labeler labels;
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, Vec::Zero(r.wing->dim()), s));
  const SpecialPoint& hb = *run.branches[0].special_points(PointType::HB).at(0);
  PeriodicSettings ps;
  ps.ntst = 60;
  ps.ds = s.ds;
  ps.ds_max = s.ds_max;
  ps.p_min = s.p_min;
  ps.p_max = s.p_max;
  ps.max_points = 400;
  ps.at = std::move(at);
  PeriodicProblem prob(sys, r.params, iV, ps.ncol);
  PeriodicContinuer pc(prob, ps, labels,
                       start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label),
                       2);
  while (pc.advance()) {
  }
  r.branch = std::move(pc).take_branch();
  return r;
}
}  // namespace

TEST_CASE("row 17: default aero with zeta 0.003 - stable LCO up to a torus point at 71.46 ft/s") {
  const LcoRun r = lco("quasi_steady_theodorsen", 0.003, {70 * ft});
  const PeriodicSpecialPoint* ns = r.first(PointType::NS);
  REQUIRE(ns != nullptr);
  CHECK_REL(ns->point.orbit.p / ft, 71.46, half_unit(71.46, 2));
  CHECK(ns->located == Located::converged);
  // Stable from the Hopf point up to the torus point.
  for (std::size_t i = 1; i < ns->row; ++i) CHECK(r.branch.points[i].stable);
  const PeriodicSpecialPoint* uz = r.first(PointType::UZ);
  REQUIRE(uz != nullptr);
  const Orbit& o = uz->point.orbit;
  CHECK(uz->point.stable);
  MESSAGE(fmt::format("70 ft/s: T {:.7g} s, peak-to-peak q_v1 {:.6g} q_phi1 {:.6g} v_mid {:.6g} m", o.T,
                      r.peak_to_peak_state(o, 0), r.peak_to_peak_state(o, 4), r.peak_to_peak_monitor(o, 0)));
  CHECK_REL(o.T, 1.471, half_unit(1.471, 3));
  CHECK_REL(r.peak_to_peak_state(o, 0), 0.0356, half_unit(0.0356, 4));  // q_v1
  CHECK_REL(r.peak_to_peak_state(o, 4), 0.461, half_unit(0.461, 3));    // q_phi1
  CHECK_REL(r.peak_to_peak_monitor(o, 0), 0.110, half_unit(0.110, 3));  // v_mid
  // The trivial multiplier stays within 1e-6 of 1 along the branch (mission target).
  for (const auto& pt : r.branch.points) CHECK(pt.floquet.trivial_error < 1e-6);
}

TEST_CASE("row 12: relative_wind with zeta 0 - torus at 58.07 ft/s and fold of cycles at 66.69 ft/s") {
  const double VH = 16.98519;
  const LcoRun r = lco("relative_wind", 0.0, {1.02 * VH});
  const PeriodicSpecialPoint* ns = r.first(PointType::NS);
  const PeriodicSpecialPoint* lpc = r.first(PointType::LPC);
  REQUIRE(ns != nullptr);
  REQUIRE(lpc != nullptr);
  CHECK_REL(ns->point.orbit.p / ft, 58.07, half_unit(58.07, 2));
  CHECK_REL(lpc->point.orbit.p / ft, 66.69, half_unit(66.69, 2));
  const PeriodicSpecialPoint* uz = r.first(PointType::UZ);
  REQUIRE(uz != nullptr);
  MESSAGE(fmt::format("1.02 V_H: T {:.8g} s, peak-to-peak q_phi1 {:.6g} q_v1 {:.4g}", uz->point.orbit.T,
                      r.peak_to_peak_state(uz->point.orbit, 4), r.peak_to_peak_state(uz->point.orbit, 0)));
  CHECK_REL(uz->point.orbit.T, 1.38147, half_unit(1.38147, 5));
  CHECK_REL(r.peak_to_peak_state(uz->point.orbit, 4), 0.26, half_unit(0.26, 2));  // "≈ 0.26" (targets row 12)
  CHECK(r.peak_to_peak_state(uz->point.orbit, 0) < 1e-3);  // nearly pure torsion (q_v1 ≈ 4e-4)
}
