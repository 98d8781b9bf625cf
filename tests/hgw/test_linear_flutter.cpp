// models/hgw/linear_flutter: the state-space V-sweep with mode tracking (targets.md rows 16, 17)
// and the Theodorsen k-method (row 6; with C = 1 the quasi-steady Hopf, hgw-model.md §c check).
// Run: build-flutter/tests/test_hgw -ts=hgw-linear-flutter
#include <doctest/doctest.h>

#include <cmath>

#include "models/hgw/linear_flutter.hpp"
#include "tests/approx_rel.hpp"
#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
namespace lf = models::hgw;

namespace {

bool matches(double value, double spec, int decimals) {
  return std::abs(value - spec) <= 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
}

Options hgw222() { return Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2}; }

lf::Sweep hgw_sweep(double zeta) {
  const HgwModel m(hgw222());
  Eigen::VectorXd p = m.default_params();
  hgw_test::set(m, p, "zeta", zeta);
  return lf::state_space_sweep(m, p, lf::linspace(10, 25, 61), lf::newton_equilibria(m, p));
}

}  // namespace

TEST_SUITE("hgw-linear-flutter") {

TEST_CASE("Theodorsen function limits: C(0+) = 1 and C(inf) = 1/2") {
  CHECK(std::abs(lf::theodorsen(1e-6) - 1.0) < 1e-4);
  CHECK(std::abs(lf::theodorsen(200.0) - 0.5) < 1e-3);
  // Tabulated (Bisplinghoff, Ashley & Halfman): C(0.5) = 0.5979 − 0.1507 i, to half a unit of the 4th
  // decimal; scipy's Hankel functions give 0.59793606425 − 0.15070950316 i, matched to 1e-9 relative
  // (std::cyl_bessel_j/neumann). Approx(-0.1507).epsilon(1e-3) was absolute: ±0.8 %.
  CHECK_REL(lf::theodorsen(0.5).real(), 0.5979, aerobif_test::half_unit(0.5979, 4));
  CHECK_REL(lf::theodorsen(0.5).imag(), -0.1507, aerobif_test::half_unit(0.1507, 4));
  CHECK_REL(lf::theodorsen(0.5).real(), 0.5979360642501321, 1e-9);
  CHECK_REL(lf::theodorsen(0.5).imag(), -0.15070950316263532, 1e-9);
}

TEST_CASE("mode matching: greedy assignment on sorted distances keeps crossing modes apart") {
  Eigen::VectorXcd pred(3), next(3);
  pred << std::complex<double>(0, 1), std::complex<double>(0, 2), std::complex<double>(-1, 3);
  next << std::complex<double>(-1, 3.1), std::complex<double>(0, 0.9), std::complex<double>(0.1, 2);
  const auto id = lf::match_modes(pred, next);
  CHECK(id == std::vector<int>{1, 2, 0});
}

TEST_CASE("row 6: Goland k-method with full Theodorsen 136.0 m/s omega 70.1 rad/s k 0.471") {
  for (int n : {2, 3, 6}) {
    CAPTURE(n);
    const HgwModel m(Options{.preset = "goland", .modes_v = n, .modes_w = 0, .modes_phi = n, .quadrature_points = 48});
    const auto s = lf::k_method_sweep(m, m.default_params(), lf::linspace(0.2, 2.0, 91), true);
    REQUIRE(s.flutter.found);
    CHECK(matches(s.flutter.V, 136.0, 1));
    CHECK(matches(s.flutter.omega, 70.1, 1));
    CHECK(matches(s.flutter.k, 0.471, 3));
    CHECK(s.flutter.direction == 1);
    CHECK(s.modes[s.flutter.mode].dominant == "phi");  // the torsion branch flutters
  }
}

TEST_CASE("spec check: Goland k-method with C = 1 equals the state-space Hopf 62.08 m/s of quasi_steady_theodorsen") {
  for (int n : {2, 3}) {
    CAPTURE(n);
    const HgwModel m(Options{.preset = "goland", .modes_v = n, .modes_w = 0, .modes_phi = n, .quadrature_points = 48});
    Eigen::VectorXd p = m.default_params();
    hgw_test::set(m, p, "CD0", 0.0);  // no static drag bending: both analyses linearise about q = 0
    const auto k1 = lf::k_method_sweep(m, p, lf::linspace(0.2, 3.0, 141), false);
    const auto ss = lf::state_space_sweep(m, p, lf::linspace(30, 100, 71), lf::rest_state(m));
    REQUIRE(k1.flutter.found);
    REQUIRE(ss.flutter.found);
    CHECK(ss.flutter.V == doctest::Approx(k1.flutter.V).epsilon(1e-9));
    CHECK(ss.flutter.omega == doctest::Approx(k1.flutter.omega).epsilon(1e-9));
    if (n == 2) CHECK(matches(ss.flutter.V, 62.08, 2));
  }
}

TEST_CASE("row 16: state-space V-sweep of the default aero zeta = 0 flutters at 16.45910 m/s omega 4.59796") {
  const auto s = hgw_sweep(0.0);
  REQUIRE(s.flutter.found);
  CHECK(matches(s.flutter.V, 16.45910, 5));
  CHECK(matches(s.flutter.omega, 4.59796, 5));
  CHECK(matches(s.flutter.participation.v / s.flutter.participation.phi, 0.046, 3));
  // Damping convention: g = 2 Re λ/|λ| vanishes at the refined crossing.
  const auto& md = s.modes[s.flutter.mode];
  CHECK(md.g.front() < 0);
  CHECK(md.g.back() > 0);
  // Agrees with the independent bisection on the rightmost eigenvalue (tests/hgw/test_hopf.cpp).
  const HgwModel m(hgw222());
  const auto h = hgw_test::hopf_in_V(m, m.default_params(), 10, 25);
  CHECK(s.flutter.V == doctest::Approx(h.V).epsilon(1e-9));
}

TEST_CASE("row 17: state-space V-sweep with zeta = 0.003 flutters at 18.18503 m/s omega 4.42662") {
  const auto s = hgw_sweep(0.003);
  REQUIRE(s.flutter.found);
  CHECK(matches(s.flutter.V, 18.18503, 5));
  CHECK(matches(s.flutter.omega, 4.42662, 5));
}

TEST_CASE("mode tracking keeps identities through frequency coalescence: the flutter mode is the torsion one") {
  // Goland k-method with C = 1: bending and torsion frequencies approach as V rises; the tracked
  // torsion branch (dominant phi at the lowest speed) is the one whose g crosses zero.
  const HgwModel m(Options{.preset = "goland", .modes_v = 2, .modes_w = 0, .modes_phi = 2, .quadrature_points = 48});
  Eigen::VectorXd p = m.default_params();
  hgw_test::set(m, p, "CD0", 0.0);
  const auto ss = lf::state_space_sweep(m, p, lf::linspace(20, 100, 161), lf::rest_state(m));
  REQUIRE(ss.flutter.found);
  const auto& fm = ss.modes[ss.flutter.mode];
  CHECK(fm.dominant == "phi");
  // Identity is continuous: no jump in frequency between successive speeds larger than the
  // gap between the two lowest modes at the start.
  const double gap = ss.modes[1].omega.front() - ss.modes[0].omega.front();
  for (const auto& md : ss.modes)
    for (size_t j = 1; j < md.omega.size(); ++j) CHECK(std::abs(md.omega[j] - md.omega[j - 1]) < 0.2 * gap);
  // The two lowest modes move toward each other (coalescence) before flutter.
  size_t jF = 0;
  while (jF + 1 < ss.abscissa.size() && ss.abscissa[jF + 1] <= ss.flutter.V) ++jF;
  const int other = ss.flutter.mode == 0 ? 1 : 0;
  CHECK(std::abs(fm.omega[jF] - ss.modes[other].omega[jF]) < gap);
  // HGW, default aero: the flutter mode is torsion-dominated too (|q_v|/|q_φ| = 0.046).
  const auto s = hgw_sweep(0.0);
  CHECK(s.modes[s.flutter.mode].dominant == "phi");
  CHECK(s.flutter.participation.share_phi > 0.9);
}

}  // TEST_SUITE
