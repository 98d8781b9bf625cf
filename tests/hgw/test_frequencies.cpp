// Linear in-vacuo frequencies of the HGW model, targets.md rows 1–5 (hgw-model.md §e "Derived
// frequencies"): eigenvalues of the linearised structure, K φ = ω² M₀ φ (no air).
// A Spec value printed with k decimals is matched to within half a unit of its last digit.
// Run: build-hgw/tests/test_hgw -ts=hgw-frequencies
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "models/hgw/beam_modes.hpp"
#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {

/// |value − spec| ≤ half a unit in the last printed digit of spec (`decimals` after the point).
bool matches(double value, double spec, int decimals) {
  return std::abs(value - spec) <= 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
}

/// The in-vacuo frequencies split by field: modes whose squared participation is mostly w are
/// in-plane, the others are out-of-plane/torsion (w has no linear coupling to v or φ); `v` and
/// `phi` list the v–φ modes again by their dominant field (meaningful when uncoupled, e = 0).
struct Split {
  std::vector<double> vphi, w, v, phi;
};
Split split_modes(const HgwModel& m, const Eigen::VectorXd& p) {
  const auto lm = m.in_vacuo_modes(p);
  Split s;
  for (int k = 0; k < lm.omega.size(); ++k) {
    const auto part = m.participation(lm.shapes.col(k).cast<std::complex<double>>());
    (part.share_w > 0.5 ? s.w : s.vphi).push_back(lm.omega[k]);
    if (part.share_w <= 0.5) (part.share_v > part.share_phi ? s.v : s.phi).push_back(lm.omega[k]);
  }
  return s;
}

/// Uncoupled (e = 0) first bending and torsion frequencies of the model, and their closed forms
/// λ₁²√(D_ζ/(mL⁴)) and (π/2L)√(D_ξ/I_ξ) (the assumed modes are the exact uncoupled eigenfunctions).
struct Uncoupled {
  double bend, tors, bend_exact, tors_exact;
};
Uncoupled uncoupled(const std::string& preset) {
  HgwModel m(Options{.preset = preset});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "x_cg", p[m.param_index("x_ea")]);  // e = 0 decouples bending and torsion
  const Split s = split_modes(m, p);
  const double L = p[m.param_index("L")];
  const double l1 = models::hgw::clamped_free_root(1);
  return {s.v[0], s.phi[0],
          l1 * l1 * std::sqrt(p[m.param_index("D_zeta")] / (p[m.param_index("m")] * std::pow(L, 4))),
          std::numbers::pi / (2 * L) * std::sqrt(p[m.param_index("D_xi")] / p[m.param_index("I_xi")])};
}

}  // namespace

TEST_SUITE("hgw-frequencies") {

TEST_CASE("row 1: HGW 100 ft uncoupled first bending / torsion = 0.510 / 4.84 rad/s") {
  const Uncoupled u = uncoupled("hgw");
  // The quadrature of the exact eigenfunctions reproduces the closed forms to round-off.
  CHECK(u.bend == doctest::Approx(u.bend_exact).epsilon(1e-12));
  CHECK(u.tors == doctest::Approx(u.tors_exact).epsilon(1e-12));
  CHECK(matches(u.bend, 0.510, 3));
  CHECK(matches(u.tors, 4.84, 2));
}

TEST_CASE("row 2: HGW 100 ft coupled in-vacuo out-of-plane/torsion frequencies 0.509 / 3.17 / 5.30 rad/s") {
  HgwModel m(Options{});
  const Split s = split_modes(m, m.default_params());
  REQUIRE(s.vphi.size() >= 3);
  CHECK(matches(s.vphi[0], 0.509, 3));
  CHECK(matches(s.vphi[1], 3.17, 2));
  CHECK(matches(s.vphi[2], 5.30, 2));
}

TEST_CASE("row 3: HGW 100 ft first in-plane frequency = 0.510 sqrt(beta_eta) (6.12 at 144 and 1.02 at 4)") {
  HgwModel m(Options{});
  Eigen::VectorXd p = m.default_params();
  const double w1 = split_modes(m, p).w[0];
  CHECK(matches(w1, 6.12, 2));
  const Uncoupled u = uncoupled("hgw");
  CHECK(w1 == doctest::Approx(u.bend_exact * 12.0).epsilon(1e-12));  // exact √β_η scaling
  set(m, p, "beta_eta", 4.0);
  CHECK(matches(split_modes(m, p).w[0], 1.02, 2));
}

TEST_CASE("row 4: HGW 20 ft uncoupled bending / torsion = 12.75 / 24.2 rad/s - coupled 12.4 / 26.8") {
  const Uncoupled u = uncoupled("hgw20");
  // Spec erratum: the exact value is 12.7447 (= 3.51602 × 134.701 / 37.1612, the closed form,
  // reproduced to 1e-12), which rounds to 12.74; the Spec's "12.75" is a double rounding
  // (12.7447 → 12.745 → 12.75). Checked to ±0.006 and the closed form checked exactly.
  CHECK(u.bend == doctest::Approx(u.bend_exact).epsilon(1e-12));
  CHECK(u.bend == doctest::Approx(12.7447).epsilon(1e-5));
  CHECK(std::abs(u.bend - 12.75) < 0.006);
  CHECK(matches(u.tors, 24.2, 1));
  HgwModel m(Options{.preset = "hgw20"});
  const Split s = split_modes(m, m.default_params());
  CHECK(matches(s.vphi[0], 12.4, 1));
  CHECK(matches(s.vphi[1], 26.8, 1));
}

TEST_CASE("row 5: Goland wing uncoupled bending / torsion = 49.5 / 87.1 rad/s - coupled 48.2 / 95.7") {
  const Uncoupled u = uncoupled("goland");
  CHECK(matches(u.bend, 49.5, 1));
  CHECK(matches(u.tors, 87.1, 1));
  HgwModel m(Options{.preset = "goland"});
  const Split s = split_modes(m, m.default_params());
  CHECK(matches(s.vphi[0], 48.2, 1));
  CHECK(matches(s.vphi[1], 95.7, 1));
}

TEST_CASE("linearised rhs at rest with rho = 0 has eigenvalues +-i omega of the in-vacuo modes") {
  // Ties the state-space Jacobian to (M₀, K): J = [[0, I], [−M₀⁻¹K, 0]] at x = 0 in vacuo.
  HgwModel m(Options{});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "rho", 0.0);
  const Eigen::VectorXcd ev = hgw_test::spectrum(m, p, Eigen::VectorXd::Zero(m.dim()));
  const auto lm = m.in_vacuo_modes(p);
  for (int k = 0; k < lm.omega.size(); ++k) {
    double best = 1e300;
    for (int i = 0; i < ev.size(); ++i) best = std::min(best, std::abs(ev[i] - std::complex<double>(0, lm.omega[k])));
    CHECK(best < 1e-9 * lm.omega[k]);
  }
  for (int i = 0; i < ev.size(); ++i) CHECK(std::abs(ev[i].real()) < 1e-9 * std::abs(ev[i]));
}

}  // TEST_SUITE
