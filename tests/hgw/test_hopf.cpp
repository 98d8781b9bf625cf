// Flutter (Hopf) points of the HGW model by an independent method, no continuation engine:
// Newton for the equilibrium at each V (slightly bent by drag, or by α0) with the exact
// Jacobian, then bisection on the largest real part over ALL eigenvalues of the Jacobian (the
// weakly drag-damped in-plane pairs near the axis are included, hgw-model.md "Continuation
// settings"), to |ΔV| ≤ 1e-9 m/s. Targets: targets.md rows 6, 7, 9, 9a, 10, 11, 13, 16, 17, 18
// and hgw-model.md §f F4. A Spec value printed with k decimals is matched to within half a unit
// of its last digit. Run: build-hgw/tests/test_hgw -ts=hgw-hopf
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "models/hgw/atmosphere.hpp"
#include "models/hgw/linear_flutter.hpp"
#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::kFt;
using hgw_test::set;

namespace {

bool matches(double value, double spec, int decimals) {
  return std::abs(value - spec) <= 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
}

Options modes(int n, const char* aero, const char* preset = "hgw") {
  return Options{.preset = preset, .modes_v = n, .modes_w = n, .modes_phi = n, .aero = aero};
}

/// Hopf point and its first Lyapunov coefficient (exact B and C of the model, Kuznetsov's
/// normalisation |q| = 1, ⟨p, q⟩ = 1 in SI state units).
struct HopfL1 {
  double V, omega, l1;
};
HopfL1 hopf_l1(const Options& o, std::initializer_list<std::pair<const char*, double>> sets, double V_lo,
               double V_hi) {
  const HgwModel m(o);
  Eigen::VectorXd p = m.default_params();
  for (const auto& [k, v] : sets) set(m, p, k, v);
  const auto h = hgw_test::hopf_in_V(m, p, V_lo, V_hi);
  set(m, p, "V", h.V);
  return {h.V, h.omega, hgw_test::first_lyapunov(m, p, h.x)};
}

/// l1 agrees with a Spec value given to 3 significant digits (half a unit of the 3rd digit).
bool l1_matches(double l1, double spec) {
  return std::abs(l1 - spec) <= 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(spec))) - 2) * (1 + 1e-9);
}

hgw_test::HopfPoint hopf(const Options& o, std::initializer_list<std::pair<const char*, double>> sets,
                         double V_lo, double V_hi, hgw_test::Track track = hgw_test::Track::all) {
  const HgwModel m(o);
  Eigen::VectorXd p = m.default_params();
  for (const auto& [k, v] : sets) set(m, p, k, v);
  return hgw_test::hopf_in_V(m, p, V_lo, V_hi, track);
}

/// Classical k-method with Theodorsen's frequency-domain loads: the library's
/// models::hgw::k_method_sweep (models/hgw/linear_flutter.hpp), written independently of the
/// model's time-domain aerodynamics (only M₀, K and the span integrals of the modes are used).
struct KMethod {
  double V, omega, k;
};
KMethod k_method(const HgwModel& m, const Eigen::VectorXd& p, bool full_theodorsen, double k_lo, double k_hi) {
  const auto s = models::hgw::k_method_sweep(m, p, models::hgw::linspace(k_lo, k_hi, 61), full_theodorsen);
  if (!s.flutter.found) throw std::runtime_error("k-method: no flutter in the k range");
  return {s.flutter.V, s.flutter.omega, s.flutter.k};
}

}  // namespace

TEST_SUITE("hgw-hopf") {

TEST_CASE("row 7: relative_wind zeta = 0: Hopf 16.98519 m/s (55.7257 ft/s) omega 4.54438 - 3+3+3: 55.7262 ft/s") {
  const auto h = hopf(modes(2, "relative_wind"), {}, 10, 25);
  CHECK(matches(h.V, 16.98519, 5));
  CHECK(matches(h.V / kFt, 55.7257, 4));
  CHECK(matches(h.omega, 4.54438, 5));
  CHECK(matches(hopf(modes(3, "relative_wind"), {}, 10, 25).V / kFt, 55.7262, 4));
}

TEST_CASE("row 9a: CD0 = 0 flutter is the closed-form pure first-torsion mode for relative_wind and qs0") {
  // V_F = (π/2L)√(D_ξ/(ρbC_Lα(I_ξ/(me) + b(½ + a)))), ω_F² = ρV_F²bC_Lα/(me). With CD0 = 0 the
  // in-plane modes are exactly neutral, so they are left out of the stability test (Track).
  const double L = 30.48, Dxi = 9.871e5, rho = 1.225, b = 0.9144, CLa = 2 * std::numbers::pi, Ixi = 111.955;
  const double m = 538.57, e = 0.792 - 0.6096, a = 0.6096 / b - 1.0;
  const double VF = std::numbers::pi / (2 * L) * std::sqrt(Dxi / (rho * b * CLa * (Ixi / (m * e) + b * (0.5 + a))));
  const double wF = std::sqrt(rho * VF * VF * b * CLa / (m * e));
  CHECK(matches(VF, 16.97921, 5));
  CHECK(matches(VF / kFt, 55.7061, 4));
  for (const char* aero : {"relative_wind", "qs0"}) {
    CAPTURE(aero);
    const auto h = hopf(modes(2, aero), {{"CD0", 0.0}}, 10, 25, hgw_test::Track::not_in_plane);
    CHECK(h.V == doctest::Approx(VF).epsilon(1e-9));  // bisection tolerance 1e-9 m/s
    CHECK(h.omega == doctest::Approx(wF).epsilon(1e-9));
    const HgwModel mm(modes(2, aero));
    const auto part = mm.participation(h.q);
    CHECK(part.v < 1e-9 * part.phi);  // pure torsion: v = w = 0
    CHECK(part.w < 1e-9 * part.phi);
  }
}

TEST_CASE("row 9: relative_wind alpha0 = 0 Hopf vs beta_eta: 55.714 ft/s (2) to 55.726 ft/s (144) - exactly independent with CD0 = 0") {
  CHECK(matches(hopf(modes(2, "relative_wind"), {{"beta_eta", 2.0}}, 10, 25).V / kFt, 55.714, 3));
  CHECK(matches(hopf(modes(2, "relative_wind"), {{"beta_eta", 144.0}}, 10, 25).V / kFt, 55.726, 3));
  const double V2 = hopf(modes(2, "relative_wind"), {{"beta_eta", 2.0}, {"CD0", 0.0}}, 10, 25, hgw_test::Track::not_in_plane).V;
  const double V144 = hopf(modes(2, "relative_wind"), {{"beta_eta", 144.0}, {"CD0", 0.0}}, 10, 25, hgw_test::Track::not_in_plane).V;
  CHECK(V2 == doctest::Approx(V144).epsilon(1e-9));
}

TEST_CASE("row 10: relative_wind AR 40 (L = 40 b): Hopf 46.431 ft/s omega 3.787 rad/s") {
  // The default 3+3+3 modes give 46.43067 ft/s; 2+2+2 gives 46.43048 (which would print 46.430).
  const auto h = hopf(Options{.aero = "relative_wind"}, {{"L", 40 * 0.9144}}, 8, 25);
  CHECK(matches(h.V / kFt, 46.431, 3));
  CHECK(matches(h.omega, 3.787, 3));
}

TEST_CASE("row 11: relative_wind HGW 20 ft: Hopf 84.877 m/s (278.47 ft/s) omega 22.72 rad/s") {
  for (int n : {2, 3}) {
    const auto h = hopf(modes(n, "relative_wind", "hgw20"), {}, 50, 120);
    CAPTURE(n);
    CHECK(matches(h.V, 84.877, 3));
    CHECK(matches(h.V / kFt, 278.47, 2));
    CHECK(matches(h.omega, 22.72, 2));
  }
}

TEST_CASE("row 16: default aero zeta = 0: Hopf 16.45910 m/s omega 4.59796 - out-of-plane participation 0.046") {
  const auto h = hopf(modes(2, "quasi_steady_theodorsen"), {}, 10, 25);
  CHECK(matches(h.V, 16.45910, 5));
  CHECK(matches(h.V / kFt, 53.9997, 4));
  CHECK(matches(h.omega, 4.59796, 5));
  const auto part = HgwModel(modes(2, "quasi_steady_theodorsen")).participation(h.q);
  CHECK(matches(part.v / part.phi, 0.046, 3));
  // Unlike relative_wind, whose flutter mode is torsion with |q_v|/|q_φ| ≈ 4e-4.
  const auto hr = hopf(modes(2, "relative_wind"), {}, 10, 25);
  const auto pr = HgwModel(modes(2, "relative_wind")).participation(hr.q);
  CHECK(pr.v / pr.phi < 1e-3);
}

TEST_CASE("row 17: default aero zeta = 0.003: Hopf 18.18503 m/s (59.6622 ft/s) omega 4.42662") {
  const auto h = hopf(modes(2, "quasi_steady_theodorsen"), {{"zeta", 0.003}}, 10, 25);
  CHECK(matches(h.V, 18.18503, 5));
  CHECK(matches(h.V / kFt, 59.6622, 4));
  CHECK(matches(h.omega, 4.42662, 5));
}

TEST_CASE("rows 13 and 18: alpha0 = 2.8 deg Hopf speeds depend on the mode count (2+2+2 vs 3+3+3)") {
  // Row 13 (relative_wind, ζ = 0): 53.315 / 52.49 ft/s; row 18 (default, ζ = 0.003): 55.03 / 54.31.
  CHECK(matches(hopf(modes(2, "relative_wind"), {{"alpha0_deg", 2.8}}, 10, 25).V / kFt, 53.315, 3));
  CHECK(matches(hopf(modes(3, "relative_wind"), {{"alpha0_deg", 2.8}}, 10, 25).V / kFt, 52.49, 2));
  CHECK(matches(hopf(modes(2, "quasi_steady_theodorsen"), {{"alpha0_deg", 2.8}, {"zeta", 0.003}}, 10, 25).V / kFt, 55.03, 2));
  CHECK(matches(hopf(modes(3, "quasi_steady_theodorsen"), {{"alpha0_deg", 2.8}, {"zeta", 0.003}}, 10, 25).V / kFt, 54.31, 2));
}

TEST_CASE("F4: relative_wind at rho = 1.0066 gives 61.47 ft/s and with zeta = 0.005 gives 63.70 ft/s") {
  CHECK(matches(hopf(modes(2, "relative_wind"), {{"rho", 1.0066}}, 10, 25).V / kFt, 61.47, 2));
  CHECK(matches(hopf(modes(2, "relative_wind"), {{"zeta", 0.005}}, 10, 25).V / kFt, 63.70, 2));
  // The ISA option at 2 km is the same as a fixed ρ = isa_density(2000 m).
  Options isa = modes(2, "relative_wind");
  isa.atmosphere = "isa";
  const double V_isa = hopf(isa, {{"altitude", 2000.0}, {"rho", 99.0}}, 10, 25).V;
  const double V_fix = hopf(modes(2, "relative_wind"), {{"rho", models::hgw::isa_density(2000.0)}}, 10, 25).V;
  CHECK(V_isa == doctest::Approx(V_fix).epsilon(1e-12));
}

TEST_CASE("row 6 and spec check: Goland k-method 136.0 m/s omega 70.1 k 0.471 - with C = 1 it equals the time-domain Hopf 62.08 m/s") {
  for (int n : {2, 3, 6}) {
    CAPTURE(n);
    const HgwModel m(Options{.preset = "goland", .modes_v = n, .modes_w = 1, .modes_phi = n, .quadrature_points = 48});
    Eigen::VectorXd p = m.default_params();
    const KMethod full = k_method(m, p, true, 0.3, 1.5);
    CHECK(matches(full.V, 136.0, 1));
    CHECK(matches(full.omega, 70.1, 1));
    CHECK(matches(full.k, 0.471, 3));
    const KMethod qs = k_method(m, p, false, 0.3, 2.0);
    // The time-domain linearisation of quasi_steady_theodorsen is Theodorsen with C = 1: the same
    // flutter point as the independent k-method, to the bisection tolerances (1e-9 m/s; k to 1e-10).
    set(m, p, "CD0", 0.0);  // no static drag bending: both analyses linearise about q = 0
    const auto h = hgw_test::hopf_in_V(m, p, 30, 100, hgw_test::Track::not_in_plane);
    CHECK(h.V == doctest::Approx(qs.V).epsilon(1e-9));
    CHECK(h.omega == doctest::Approx(qs.omega).epsilon(1e-9));
    if (n == 2) CHECK(matches(h.V, 62.08, 2));
  }
}

TEST_CASE("rows 8 16 17: first Lyapunov coefficients at alpha0 = 0 are negative (supercritical)") {
  // Spec: relative_wind −6.28e-3 (row 8), default −2.05e-2 (row 16), default ζ = 0.003 −2.92e-2
  // (row 17), all for 2+2+2 modes. Exact B and C: the error of l1 is set by the Hopf location
  // (|ΔV| ≤ 1e-9 m/s), ≪ the 3 digits compared.
  const auto r8 = hopf_l1(modes(2, "relative_wind"), {}, 10, 25);
  CHECK(l1_matches(r8.l1, -6.28e-3));
  const auto r16 = hopf_l1(modes(2, "quasi_steady_theodorsen"), {}, 10, 25);
  CHECK(l1_matches(r16.l1, -2.05e-2));
  const auto r17 = hopf_l1(modes(2, "quasi_steady_theodorsen"), {{"zeta", 0.003}}, 10, 25);
  CHECK(l1_matches(r17.l1, -2.92e-2));
}

TEST_CASE("rows 13 18: at alpha0 = 2.8 deg the criticality flips between 2+2+2 (subcritical) and 3+3+3") {
  const auto a = hopf_l1(modes(2, "relative_wind"), {{"alpha0_deg", 2.8}}, 10, 25);
  CHECK(l1_matches(a.l1, 1.44e-3));  // row 13: l1 = +1.44e-3
  CHECK(hopf_l1(modes(3, "relative_wind"), {{"alpha0_deg", 2.8}}, 10, 25).l1 < 0);
  CHECK(hopf_l1(modes(2, "quasi_steady_theodorsen"), {{"alpha0_deg", 2.8}, {"zeta", 0.003}}, 10, 25).l1 > 0);
  CHECK(hopf_l1(modes(3, "quasi_steady_theodorsen"), {{"alpha0_deg", 2.8}, {"zeta", 0.003}}, 10, 25).l1 < 0);
}

TEST_CASE("row 19: beta_eta = 4 alpha0 = 2.8 deg zeta = 0.003: AR 33 64.42 ft/s l1 -3.6e-2 and AR 40 56.13 ft/s l1 -5.4e-2") {
  const auto ar33 = hopf_l1(modes(2, "quasi_steady_theodorsen"), {{"alpha0_deg", 2.8}, {"zeta", 0.003}, {"beta_eta", 4.0}}, 10, 25);
  CHECK(matches(ar33.V / kFt, 64.42, 2));
  CHECK(std::abs(ar33.l1 - -3.6e-2) <= 0.05e-2);  // Spec gives 2 digits
  const auto ar40 = hopf_l1(modes(2, "quasi_steady_theodorsen"),
                            {{"alpha0_deg", 2.8}, {"zeta", 0.003}, {"beta_eta", 4.0}, {"L", 40 * 0.9144}}, 8, 25);
  CHECK(matches(ar40.V / kFt, 56.13, 2));
  CHECK(std::abs(ar40.l1 - -5.4e-2) <= 0.05e-2);
}

}  // TEST_SUITE
