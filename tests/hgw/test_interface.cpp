// The public interface of models::hgw::HgwModel: names, units, presets, option and parameter
// validation, trim and ISA options, damping matrix, caching and copies.
// Run: build-hgw/tests/test_hgw -ts=hgw-interface
#include <doctest/doctest.h>

#include <numbers>
#include <stdexcept>
#include <string>

#include "models/hgw/atmosphere.hpp"
#include "models/hgw/beam_modes.hpp"
#include "tests/approx_rel.hpp"
#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {
/// The message of the std::invalid_argument thrown by constructing with o ("" if none).
std::string option_error(const Options& o) {
  try {
    HgwModel m(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace

TEST_SUITE("hgw-interface") {

TEST_CASE("parameter names and units are those of the spec table in order") {
  HgwModel m(Options{});
  const std::vector<std::string> names{"V", "beta_eta", "L", "alpha0_deg", "rho", "altitude", "b",
                                       "m", "D_zeta", "D_xi", "I_xi", "I_eta", "I_zeta", "x_ea",
                                       "x_cg", "CLa", "alpha_s_deg", "CD0", "CD2", "zeta", "W_eff"};
  CHECK(m.param_names() == names);
  REQUIRE(m.param_units().size() == names.size());
  CHECK(m.param_units()[0] == "m/s");
  CHECK(m.param_units()[3] == "deg");
  CHECK(m.param_units()[4] == "kg/m^3");
  CHECK(m.param_units()[8] == "N*m^2");
  CHECK(m.param_units()[20] == "N");
  CHECK(m.param_index("W_eff") == 20);
  CHECK(m.param_index("nope") == -1);
  CHECK(m.default_params().size() == 21);
}

TEST_CASE("state and monitor names follow the field order v then w then phi then rates") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 1, .modes_phi = 3});
  CHECK(m.dim() == 12);
  const std::vector<std::string> s{"q_v1", "q_v2", "q_w1", "q_phi1", "q_phi2", "q_phi3",
                                   "dq_v1", "dq_v2", "dq_w1", "dq_phi1", "dq_phi2", "dq_phi3"};
  CHECK(m.state_names() == s);
  CHECK(m.state_units()[0] == "m");
  CHECK(m.state_units()[3] == "rad");
  CHECK(m.state_units()[6] == "m/s");
  CHECK(m.state_units()[9] == "rad/s");
  CHECK(m.monitor_names() == std::vector<std::string>{"v_mid", "v_tip", "w_tip", "phi_tip_deg"});
}

TEST_CASE("monitors are v(L/2) v(L) w(L) in m and phi(L) in deg") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12), out(4);
  x << 0.5, 0.1, 0.2, -0.05, 0.01, 0.002, 0, 0, 0, 0, 0, 0;
  m.monitors(x, m.default_params(), out);
  using models::hgw::clamped_free_mode;
  using models::hgw::torsion_mode;
  CHECK(out[0] == doctest::Approx(0.5 * clamped_free_mode(1, 0.5) + 0.1 * clamped_free_mode(2, 0.5)));
  CHECK(out[1] == doctest::Approx(0.5 * clamped_free_mode(1, 1.0) + 0.1 * clamped_free_mode(2, 1.0)));
  CHECK(out[2] == doctest::Approx(0.2 * clamped_free_mode(1, 1.0) - 0.05 * clamped_free_mode(2, 1.0)));
  CHECK(out[3] == doctest::Approx((0.01 - 0.002) * 180 / std::numbers::pi));  // Φ₁(1) = 1, Φ₂(1) = −1
}

TEST_CASE("presets: hgw L = 100 ft - hgw20 L = 20 ft - goland (Goland 1945)") {
  const Eigen::VectorXd h = HgwModel(Options{}).default_params();
  CHECK(h[2] == doctest::Approx(30.48));
  CHECK(h[1] == 144.0);
  CHECK(h[7] == 538.57);
  CHECK(h[15] == doctest::Approx(2 * std::numbers::pi));
  CHECK(HgwModel(Options{.preset = "hgw20"}).default_params()[2] == doctest::Approx(6.096));
  const Eigen::VectorXd g = HgwModel(Options{.preset = "goland"}).default_params();
  CHECK(g[7] == 35.71);
  CHECK(g[10] == 8.64);
  CHECK_REL(g[14] - g[13], 0.18288, 1e-12);  // e = 0.1 c, to round-off
  for (const char* pre : {"hgw", "hgw20", "goland"}) {
    HgwModel m(Options{.preset = pre});
    CHECK(m.check_params(m.default_params()) == "");
  }
}

TEST_CASE("bad options throw invalid_argument naming model.options.<name>") {
  CHECK(starts_with(option_error(Options{.preset = "boeing"}), "model.options.preset: "));
  CHECK(starts_with(option_error(Options{.modes_v = -1}), "model.options.modes_v: "));
  CHECK(starts_with(option_error(Options{.modes_w = -2}), "model.options.modes_w: "));
  CHECK(starts_with(option_error(Options{.modes_phi = 41}), "model.options.modes_phi: "));
  CHECK(starts_with(option_error(Options{.modes_v = 0, .modes_w = 0, .modes_phi = 0}), "model.options."));
  CHECK(starts_with(option_error(Options{.quadrature_points = 3}), "model.options.quadrature_points: "));
  CHECK(starts_with(option_error(Options{.aero = "theodorsen"}), "model.options.aero: "));
  CHECK(starts_with(option_error(Options{.atmosphere = "mars"}), "model.options.atmosphere: "));
  CHECK(option_error(Options{.modes_v = 2, .modes_w = 0, .modes_phi = 2}) == "");  // a field may be empty
}

TEST_CASE("check_params names the offending parameter") {
  HgwModel m(Options{});
  const Eigen::VectorXd p0 = m.default_params();
  auto with = [&](const char* name, double v) {
    Eigen::VectorXd p = p0;
    set(m, p, name, v);
    return m.check_params(p);
  };
  CHECK(with("V", 0.0) == "V: must be > 0");
  CHECK(with("V", -3.0) == "V: must be > 0");
  CHECK(starts_with(with("L", 0.0), "L: "));
  CHECK(starts_with(with("rho", -1.0), "rho: "));
  CHECK(with("rho", 0.0) == "");  // in vacuo is allowed
  CHECK(starts_with(with("I_xi", 10.0), "I_xi: "));  // < m e² = 17.9: indefinite section mass
  CHECK(starts_with(with("zeta", 1.5), "zeta: "));
  CHECK(starts_with(with("x_ea", 2.0), "x_ea: "));
  CHECK(starts_with(with("alpha_s_deg", 0.0), "alpha_s_deg: "));
  CHECK(with("altitude", 50000.0) == "");  // ignored with atmosphere = "fixed"
  CHECK(starts_with(with("CD0", std::nan("")), "CD0: "));
  CHECK(starts_with(m.check_params(Eigen::VectorXd::Ones(3)), "p: "));
  HgwModel isa(Options{.atmosphere = "isa"});
  Eigen::VectorXd p = p0;
  set(isa, p, "altitude", 12000.0);
  CHECK(starts_with(isa.check_params(p), "altitude: "));
  HgwModel trim(Options{.trim = true});
  p = p0;
  set(trim, p, "rho", 0.0);
  CHECK(starts_with(trim.check_params(p), "rho: "));
}

TEST_CASE("trim mode sets alpha0 = W_eff / (rho V^2 b CLa L) and ignores alpha0_deg") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2, .trim = true});
  HgwModel fixed(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "V", 20.0);
  set(m, p, "W_eff", 16416.0 * 9.80665 * 0.01);
  set(m, p, "alpha0_deg", 7.0);
  const double a0 = 16416.0 * 9.80665 * 0.01 / (1.225 * 400.0 * 0.9144 * 2 * std::numbers::pi * 30.48);
  CHECK(m.alpha0_rad(p) == doctest::Approx(a0).epsilon(1e-14));
  Eigen::VectorXd pf = p;
  set(fixed, pf, "alpha0_deg", a0 * 180 / std::numbers::pi);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(12, -0.1, 0.1), f(12), ff(12);
  m.rhs(x, p, f);
  fixed.rhs(x, pf, ff);
  CHECK((f - ff).norm() < 1e-12 * ff.norm());
}

TEST_CASE("atmosphere isa takes rho from the altitude") {
  HgwModel m(Options{.atmosphere = "isa"});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "altitude", 2000.0);
  set(m, p, "rho", 5.0);  // ignored
  CHECK(m.density(p) == models::hgw::isa_density(2000.0));
  CHECK(HgwModel(Options{}).density(p) == 5.0);
}

TEST_CASE("modal damping C is diag(2 zeta omega) in the mass-normalised in-vacuo modes") {
  HgwModel m(Options{});
  Eigen::VectorXd p = m.default_params();
  CHECK(m.damping_matrix(p).norm() == 0.0);
  set(m, p, "zeta", 0.02);
  const Eigen::MatrixXd C = m.damping_matrix(p);
  const auto lm = m.in_vacuo_modes(p);
  const Eigen::MatrixXd modal = lm.shapes.transpose() * C * lm.shapes;
  const Eigen::MatrixXd expect = (2 * 0.02 * lm.omega).asDiagonal();
  CHECK((modal - expect).norm() < 1e-10 * expect.norm());
  CHECK((C - C.transpose()).norm() < 1e-12 * C.norm());
  // A mode-shaped velocity is damped at its own rate: C φ_k = 2ζω_k M₀ φ_k.
  const Eigen::VectorXd phi = lm.shapes.col(3);
  CHECK((C * phi - 2 * 0.02 * lm.omega[3] * m.structural_mass(p) * phi).norm() < 1e-9 * (C * phi).norm());
}

TEST_CASE("in vacuo with damping every mode decays at zeta omega") {
  // Re λ = −ζω_k for each in-vacuo mode of the linearised rhs at rest (ρ = 0).
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "rho", 0.0);
  set(m, p, "zeta", 0.01);
  const Eigen::VectorXcd ev = hgw_test::spectrum(m, p, Eigen::VectorXd::Zero(18));
  const auto lm = m.in_vacuo_modes(p);
  for (int k = 0; k < 9; ++k) {
    const std::complex<double> expect(-0.01 * lm.omega[k], lm.omega[k] * std::sqrt(1 - 1e-4));
    double best = 1e300;
    for (int i = 0; i < 18; ++i) best = std::min(best, std::abs(ev[i] - expect));
    CHECK(best < 1e-9 * lm.omega[k]);
  }
}

TEST_CASE("added mass of the default variant is the projected pi rho b^2 matrix and M(0) includes it") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  const Eigen::VectorXd p = m.default_params();
  const Eigen::MatrixXd Ma = m.added_mass(p);
  const double b = 0.9144, a = 0.6096 / b - 1, c = std::numbers::pi * 1.225 * b * b * 30.48;
  // ∫X_iX_j = δ_ij, ∫Φ_iΦ_j = δ_ij/2 (to quadrature round-off).
  CHECK(Ma(0, 0) == doctest::Approx(c).epsilon(1e-12));
  CHECK(Ma(4, 4) == doctest::Approx(0.5 * c * b * b * (0.125 + a * a)).epsilon(1e-12));
  CHECK(Ma(2, 2) == 0.0);  // nothing on w
  CHECK((Ma - Ma.transpose()).norm() == 0.0);
  CHECK((m.mass_matrix(Eigen::VectorXd::Zero(12), p) - m.structural_mass(p) - Ma).norm() < 1e-12 * Ma.norm());
  CHECK(HgwModel(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2, .aero = "relative_wind"}).added_mass(p).norm() == 0.0);
}

TEST_CASE("rest is an equilibrium at alpha0 = 0 without drag - drag bends the wing aft") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd p = m.default_params(), f(12), mon(4);
  set(m, p, "V", 15.0);
  set(m, p, "CD0", 0.0);
  m.rhs(Eigen::VectorXd::Zero(12), p, f);
  CHECK(f.norm() == 0.0);
  set(m, p, "CD0", 0.01);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  CHECK(hgw_test::equilibrium(m, p, x) < 1e-10);
  m.monitors(x, p, mon);
  // Uniform drag ρV²bC_D0 on a cantilever: w_tip ≈ qL⁴/(8D_η) = 1.932e-4 m here. Two clamped-free Ritz
  // modes give −9.1e-4 relative (measured), so 2e-3. Relative: Approx(...).epsilon(1e-2) was ±1 cm, 50 times
  // the deflection, and took either sign.
  const double q = 1.225 * 225 * 0.9144 * 0.01, L = 30.48, Deta = 144 * 9.772e6;
  const double w_beam = q * std::pow(L, 4) / (8 * Deta);
  MESSAGE("w_tip ", mon[2], " m, beam theory ", w_beam, " m, relative difference ", mon[2] / w_beam - 1);
  CHECK(mon[2] > 0);  // aft, with the drag
  CHECK_REL(mon[2], w_beam, 2e-3);
  CHECK(std::abs(mon[0]) < 1e-12);  // no lift at α0 = 0: no out-of-plane bending
}

TEST_CASE("copies are independent and the parameter cache follows p") {
  HgwModel a(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd p1 = a.default_params(), p2 = p1;
  set(a, p1, "zeta", 0.01);
  set(a, p2, "zeta", 0.03);
  set(a, p2, "V", 18.0);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(12, -0.2, 0.3);
  Eigen::VectorXd f1(12), f2(12), g1(12), g2(12);
  a.rhs(x, p1, f1);
  HgwModel b = a;  // copy carries a's cache for p1
  b.rhs(x, p2, g2);
  a.rhs(x, p1, g1);  // a still at p1
  a.rhs(x, p2, f2);
  CHECK(g1 == f1);
  CHECK(g2 == f2);
  const HgwModel fresh(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd h2(12);
  fresh.rhs(x, p2, h2);
  CHECK(h2 == f2);
}

TEST_CASE("participation shares sum to one") {
  HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXcd e = Eigen::VectorXcd::Zero(12);
  e[0] = {3.0, 0.0};
  e[2] = {0.0, 4.0};
  e[5] = {12.0, 0.0};
  const auto part = m.participation(e);
  CHECK(part.v == doctest::Approx(3.0));
  CHECK(part.w == doctest::Approx(4.0));
  CHECK(part.phi == doctest::Approx(12.0));
  CHECK(part.share_v + part.share_w + part.share_phi == doctest::Approx(1.0));
  CHECK(part.share_phi == doctest::Approx(144.0 / 169.0));
}

}  // TEST_SUITE
