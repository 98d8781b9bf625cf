// The HGW flutter (Hopf) points by continuation, against targets.md (Spec column, SI).
// Equilibria are continued in V from rest with default engine settings: the Hopf point must be
// found although drag-damped in-plane modes sit at Re λ ≈ −3.5e-4, nearer the axis than the
// crossing pair just past it (hgw-model.md, "Continuation settings"). Located to 1e-6
// relative by the mission tolerance; each Spec value is checked to half a unit of its last digit
// (aerobif_test::half_unit), the rounding of the reference: V to 7 digits (2.7e-7 to 3.0e-7 relative),
// omega to 6 (1.1e-6), l1 to 3 (8e-4 to 2.4e-3). l1 comes from the model's exact derivatives, so its
// own error is far below the third digit.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "models/hgw/hgw_model.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;
using aerobif_test::half_unit;

namespace {
struct Hopf {
  double V, omega, l1;
  std::size_t count;
};

Hopf first_hopf(models::hgw::Options opt, std::vector<std::pair<std::string, double>> set,
                double v_lo, double v_hi) {
  auto wing = std::make_shared<const models::hgw::HgwModel>(opt);
  Vec p = wing->default_params();
  for (const auto& [k, v] : set) p[wing->param_index(k)] = v;
  const int iV = wing->param_index("V");
  p[iV] = v_lo;
  EquilibriumProblem prob(wrap(wing), p, iV);
  Settings s;
  s.p_min = v_lo;
  s.p_max = v_hi;
  s.ds = 0.01 * (v_hi - v_lo);
  s.ds_max = 0.05 * (v_hi - v_lo);
  Labeler labels;
  const auto run = run_equilibria(prob, s, labels, start_from_guess(prob, Vec::Zero(wing->dim()), s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(!hbs.empty());
  return {hbs[0]->point.p, hbs[0]->omega, hbs[0]->first_lyapunov, hbs.size()};
}

models::hgw::Options modes(int n, std::string aero = "quasi_steady_theodorsen") {
  models::hgw::Options o;
  o.modes_v = o.modes_w = o.modes_phi = n;
  o.aero = std::move(aero);
  return o;
}
}  // namespace

TEST_CASE("row 7-8: relative_wind - zeta = 0 - alpha0 = 0: Hopf 16.98519 m/s - omega 4.54438 - l1 -6.28e-3") {
  const Hopf h = first_hopf(modes(2, "relative_wind"), {{"zeta", 0.0}}, 6.096, 24.384);
  MESSAGE(fmt::format("V {:.9g} omega {:.9g} l1 {:.6g}", h.V, h.omega, h.l1));
  CHECK_REL(h.V, 16.98519, half_unit(16.98519, 5));
  CHECK_REL(h.omega, 4.54438, half_unit(4.54438, 5));
  CHECK_REL(h.l1, -6.28e-3, half_unit(6.28e-3, 5));  // Spec gives 3 digits (Approx allowed ±80 %)
}

TEST_CASE("row 9a: relative_wind with CD0 = 0 gives the closed-form pure-torsion flutter point") {
  // V_F = (π/2L)·√(D_ξ / (ρ b C_Lα (I_ξ/(m e) + b(½ + a)))), ω_F² = ρ V_F² b C_Lα/(m e).
  const double L = 30.48, Dxi = 9.871e5, rho = 1.225, b = 0.9144, CLa = 2 * M_PI, Ixi = 111.955;
  const double m = 538.57, e = 0.792 - 0.6096, a = 0.6096 / b - 1.0;
  const double VF = M_PI / (2 * L) * std::sqrt(Dxi / (rho * b * CLa * (Ixi / (m * e) + b * (0.5 + a))));
  const double wF = std::sqrt(rho * VF * VF * b * CLa / (m * e));
  CHECK_REL(VF, 16.97921, half_unit(16.97921, 5));
  const Hopf h = first_hopf(modes(2, "relative_wind"), {{"zeta", 0.0}, {"CD0", 0.0}}, 6.096, 24.384);
  MESSAGE(fmt::format("V {:.12g} (closed form {:.12g}) omega {:.12g} ({:.12g})", h.V, VF, h.omega, wF));
  CHECK_REL(h.V, VF, 1e-8);  // the closed form is exact: the location tolerance of the continuation
  CHECK_REL(h.omega, wF, 1e-8);
}

TEST_CASE("row 16: default aero - zeta = 0: Hopf 16.45910 m/s - omega 4.59796 - l1 -2.05e-2") {
  const Hopf h = first_hopf(modes(2), {{"zeta", 0.0}}, 6.096, 24.384);
  MESSAGE(fmt::format("V {:.9g} omega {:.9g} l1 {:.6g}", h.V, h.omega, h.l1));
  CHECK_REL(h.V, 16.45910, half_unit(16.45910, 5));
  CHECK_REL(h.omega, 4.59796, half_unit(4.59796, 5));
  CHECK_REL(h.l1, -2.05e-2, half_unit(2.05e-2, 4));  // Approx allowed ±25 %
}

TEST_CASE("row 17: default aero - zeta = 0.003 (the paper's case files): Hopf 18.18503 m/s") {
  const Hopf h = first_hopf(modes(2), {{"zeta", 0.003}}, 6.096, 24.384);
  MESSAGE(fmt::format("V {:.9g} omega {:.9g} l1 {:.6g}", h.V, h.omega, h.l1));
  CHECK_REL(h.V, 18.18503, half_unit(18.18503, 5));
  CHECK_REL(h.omega, 4.42662, half_unit(4.42662, 5));
  CHECK_REL(h.l1, -2.92e-2, half_unit(2.92e-2, 4));  // Approx allowed ±17 %
  CHECK(h.count == 1);
}

TEST_CASE("row 18: alpha0 = 2.8 deg - zeta = 0.003: criticality depends on the mode count") {
  const Hopf h2 = first_hopf(modes(2), {{"zeta", 0.003}, {"alpha0_deg", 2.8}}, 6.096, 24.384);
  CHECK_REL(h2.V / 0.3048, 55.03, half_unit(55.03, 2));
  CHECK(h2.l1 > 0);
  const Hopf h3 = first_hopf(modes(3), {{"zeta", 0.003}, {"alpha0_deg", 2.8}}, 6.096, 24.384);
  CHECK_REL(h3.V / 0.3048, 54.31, half_unit(54.31, 2));
  CHECK(h3.l1 < 0);
}
