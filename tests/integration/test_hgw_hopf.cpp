// The HGW flutter (Hopf) points by continuation, against targets.md (Spec column, SI).
// Equilibria are continued in V from rest with default engine settings: the Hopf point must be
// found although drag-damped in-plane modes sit at Re λ ≈ −3.5e-4, nearer the axis than the
// crossing pair just past it (hgw-model.md, "Continuation settings"). Located to 1e-6
// relative by the mission tolerance; the Spec values are given to 7 significant digits, so
// rows are checked to 5e-7 relative (half a unit of the last digit) where they have 7 digits.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "models/hgw/hgw_model.hpp"

using namespace cont;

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
  CHECK(h.V == doctest::Approx(16.98519).epsilon(5e-7));
  CHECK(h.omega == doctest::Approx(4.54438).epsilon(5e-6));
  CHECK(h.l1 == doctest::Approx(-6.28e-3).epsilon(5e-3));  // Spec gives 3 digits
}

TEST_CASE("row 9a: relative_wind with CD0 = 0 gives the closed-form pure-torsion flutter point") {
  // V_F = (π/2L)·√(D_ξ / (ρ b C_Lα (I_ξ/(m e) + b(½ + a)))), ω_F² = ρ V_F² b C_Lα/(m e).
  const double L = 30.48, Dxi = 9.871e5, rho = 1.225, b = 0.9144, CLa = 2 * M_PI, Ixi = 111.955;
  const double m = 538.57, e = 0.792 - 0.6096, a = 0.6096 / b - 1.0;
  const double VF = M_PI / (2 * L) * std::sqrt(Dxi / (rho * b * CLa * (Ixi / (m * e) + b * (0.5 + a))));
  const double wF = std::sqrt(rho * VF * VF * b * CLa / (m * e));
  CHECK(VF == doctest::Approx(16.97921).epsilon(5e-7));
  const Hopf h = first_hopf(modes(2, "relative_wind"), {{"zeta", 0.0}, {"CD0", 0.0}}, 6.096, 24.384);
  CHECK(h.V == doctest::Approx(VF).epsilon(1e-8));
  CHECK(h.omega == doctest::Approx(wF).epsilon(1e-8));
}

TEST_CASE("row 16: default aero - zeta = 0: Hopf 16.45910 m/s - omega 4.59796 - l1 -2.05e-2") {
  const Hopf h = first_hopf(modes(2), {{"zeta", 0.0}}, 6.096, 24.384);
  CHECK(h.V == doctest::Approx(16.45910).epsilon(5e-7));
  CHECK(h.omega == doctest::Approx(4.59796).epsilon(5e-6));
  CHECK(h.l1 == doctest::Approx(-2.05e-2).epsilon(5e-3));
}

TEST_CASE("row 17: default aero - zeta = 0.003 (the paper's case files): Hopf 18.18503 m/s") {
  const Hopf h = first_hopf(modes(2), {{"zeta", 0.003}}, 6.096, 24.384);
  CHECK(h.V == doctest::Approx(18.18503).epsilon(5e-7));
  CHECK(h.omega == doctest::Approx(4.42662).epsilon(5e-6));
  CHECK(h.l1 == doctest::Approx(-2.92e-2).epsilon(5e-3));
  CHECK(h.count == 1);
}

TEST_CASE("row 18: alpha0 = 2.8 deg - zeta = 0.003: criticality depends on the mode count") {
  const Hopf h2 = first_hopf(modes(2), {{"zeta", 0.003}, {"alpha0_deg", 2.8}}, 6.096, 24.384);
  CHECK(h2.V / 0.3048 == doctest::Approx(55.03).epsilon(1e-4));
  CHECK(h2.l1 > 0);
  const Hopf h3 = first_hopf(modes(3), {{"zeta", 0.003}, {"alpha0_deg", 2.8}}, 6.096, 24.384);
  CHECK(h3.V / 0.3048 == doctest::Approx(54.31).epsilon(1e-4));
  CHECK(h3.l1 < 0);
}
