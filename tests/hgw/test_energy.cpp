// Structural consistency of the HGW equations: with the air off (ρ = 0) and ζ = 0 the beam is
// conservative, so T + U must be conserved along any motion; the strain energy must reduce to the
// invariant form when D_η = D_ζ; the generalized forces must be the gradient of U; the mass
// matrix must be the Hessian of T in q̇; and the equations must be equivariant under the
// reflection (v, φ) → (−v, −φ) at α0 = 0. Run: build-hgw/tests/test_hgw -ts=hgw-energy
#include <doctest/doctest.h>

#include <cmath>

#include "models/hgw/beam_modes.hpp"
#include "models/hgw/quadrature.hpp"
#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {

Eigen::VectorXd in_vacuo(const HgwModel& m) {
  Eigen::VectorXd p = m.default_params();
  set(m, p, "rho", 0.0);
  set(m, p, "zeta", 0.0);
  set(m, p, "I_eta", 2.0);   // exercise the linear rotary inertias too
  set(m, p, "I_zeta", 1.5);
  return p;
}

/// A large-amplitude state of the 3+3+3 model: tip deflection 2·(2.5 − 0.4 + 0.1) ≈ 4.4 m (15 %
/// of the 30.5 m span) out of plane, ≈ 1.6 m in plane, 0.1 rad twist, with velocities.
/// (The twist stays below ≈ 0.29 rad: beyond φ⁴ > D_ζD_η/(D_η − D_ζ)² the 4th-order truncated
/// bending energy at fixed φ is indefinite for β_η = 144, a property of the truncation.)
Eigen::VectorXd large_state() {
  Eigen::VectorXd x(18);
  x << 2.5, -0.4, 0.1, 0.8, 0.1, -0.05, 0.1, -0.03, 0.01,   // q
      1.0, 0.3, -0.1, -0.6, 0.2, 0.05, 0.3, 0.1, -0.05;      // q̇
  return x;
}

double total_energy(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x) {
  return m.kinetic_energy(x, p) + m.strain_energy(x, p);
}

/// Max relative drift of T + U over [0, t_end] with classical RK4 of fixed step h.
double rk4_energy_drift(const HgwModel& m, const Eigen::VectorXd& p, Eigen::VectorXd x, double h, double t_end) {
  const int N = m.dim();
  Eigen::VectorXd k1(N), k2(N), k3(N), k4(N);
  const double E0 = total_energy(m, p, x);
  double drift = 0;
  const int steps = static_cast<int>(std::lround(t_end / h));
  for (int s = 0; s < steps; ++s) {
    m.rhs(x, p, k1);
    m.rhs(x + 0.5 * h * k1, p, k2);
    m.rhs(x + 0.5 * h * k2, p, k3);
    m.rhs(x + h * k3, p, k4);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    drift = std::max(drift, std::abs(total_energy(m, p, x) - E0) / E0);
  }
  return drift;
}

}  // namespace

TEST_SUITE("hgw-energy") {

TEST_CASE("T + U is conserved in vacuo at large amplitude (nonlinear inertia and stiffness together)") {
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  Eigen::VectorXd p = in_vacuo(m);
  // β_η = 4 (a HALE-like wing, [C07] Fig. 10): at β_η = 144 a state with a metre of in-plane
  // deflection is far beyond lateral–torsional buckling (the in-plane moment D_η w″ exceeds
  // ≈ (π/2L)√(D_ζ D_ξ) already at ≈ 5 cm of in-plane tip deflection), so the motion would run
  // away from the region where the 4th-order energies mean anything. Δ = 3D_ζ keeps every
  // (D_η − D_ζ) term active.
  set(m, p, "beta_eta", 4.0);
  const Eigen::VectorXd x0 = large_state();
  // The motion reaches the nonlinear regime: the axial and torsional inertia change M(q) by a
  // visible fraction (checked here so that the test cannot pass on a nearly linear motion).
  const Eigen::MatrixXd M0 = m.mass_matrix(Eigen::VectorXd::Zero(18), p), Mq = m.mass_matrix(x0, p);
  CHECK((Mq - M0).norm() / M0.norm() > 1e-3);
  // 2 s covers ~1.5 periods of the coupled torsion mode and ~8 of the 3rd in-plane mode
  // (ω ≈ 27 rad/s at β_η = 4). RK4's energy error is O(h⁴) over the run: with h = 1e-3 s
  // (ωh ≤ 0.03) the drift is ~1e-9, while a wrong or missing nonlinear term drifts by O(1e-3) or more at
  // this amplitude. Halving h must cut the drift by ≈ 2⁴ (here ≥ 8×), which shows that the
  // remaining drift is the integrator's, not the model's.
  const double d1 = rk4_energy_drift(m, p, x0, 2e-3, 2.0);
  const double d2 = rk4_energy_drift(m, p, x0, 1e-3, 2.0);
  MESSAGE("relative energy drift: h = 2e-3: " << d1 << ", h = 1e-3: " << d2);
  CHECK(d2 < 1e-8);
  CHECK(d1 / d2 > 8.0);
}

TEST_CASE("kinetic energy equals 1/2 qdot' M(q) qdot (the assembled mass matrix is T's Hessian)") {
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  const Eigen::VectorXd p = in_vacuo(m), x = large_state();
  const Eigen::VectorXd qd = x.tail(9);
  const double T = m.kinetic_energy(x, p);
  CHECK(T == doctest::Approx(0.5 * qd.dot(m.mass_matrix(x, p) * qd)).epsilon(1e-13));
  const Eigen::MatrixXd M = m.mass_matrix(x, p);
  CHECK((M - M.transpose()).norm() < 1e-14 * M.norm());
}

TEST_CASE("generalized stiffness forces are the gradient of the strain energy") {
  // With ρ = 0 and q̇ = 0 every velocity term vanishes, so M(q) q̈ = −∂U/∂q.
  // Fourth-order differences of U with h = 1e-4: error ≈ ε|U|/h ≈ 1e-9 relative.
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  const Eigen::VectorXd p = in_vacuo(m);
  Eigen::VectorXd x = large_state();
  x.tail(9).setZero();
  Eigen::VectorXd f(18);
  m.rhs(x, p, f);
  const Eigen::VectorXd grad = -m.mass_matrix(x, p) * f.tail(9);
  const double h = 1e-4;
  for (int j = 0; j < 9; ++j) {
    auto U = [&](double t) {
      Eigen::VectorXd xt = x;
      xt[j] += t;
      return m.strain_energy(xt, p);
    };
    const double fd = (-U(2 * h) + 8 * U(h) - 8 * U(-h) + U(-2 * h)) / (12 * h);
    CAPTURE(j);
    CHECK(grad[j] == doctest::Approx(fd).epsilon(1e-7).scale(1e-6 * grad.norm()));
  }
}

TEST_CASE("D_eta = D_zeta: strain energy reduces to the invariant form of an inextensible rod") {
  // U = ½D_ξ(φ′ + v″w′)² + ½D[v″² + w″² + (v′v″ + w′w″)²] (hgw-model.md §a "Check"), integrated
  // independently here with a 48-point rule and the mode functions; the model uses 32 points.
  // Both rules are converged for these smooth integrands: agreement to 1e-12.
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  Eigen::VectorXd p = in_vacuo(m);
  set(m, p, "beta_eta", 1.0);
  const Eigen::VectorXd x = large_state();
  const double L = p[m.param_index("L")], D = p[m.param_index("D_zeta")], Dx = p[m.param_index("D_xi")];
  const auto q = models::hgw::gauss_legendre_unit(48);
  double U = 0;
  for (int g = 0; g < 48; ++g) {
    const double xi = q.nodes[g];
    double v1 = 0, v2 = 0, w1 = 0, w2 = 0, ph1 = 0;
    for (int j = 0; j < 3; ++j) {
      v1 += models::hgw::clamped_free_mode(j + 1, xi, 1) * x[j] / L;
      v2 += models::hgw::clamped_free_mode(j + 1, xi, 2) * x[j] / (L * L);
      w1 += models::hgw::clamped_free_mode(j + 1, xi, 1) * x[3 + j] / L;
      w2 += models::hgw::clamped_free_mode(j + 1, xi, 2) * x[3 + j] / (L * L);
      ph1 += models::hgw::torsion_mode(j + 1, xi, 1) * x[6 + j] / L;
    }
    const double k = v1 * v2 + w1 * w2, rx = ph1 + v2 * w1;
    U += q.weights[g] * L * (0.5 * Dx * rx * rx + 0.5 * D * (v2 * v2 + w2 * w2 + k * k));
  }
  CHECK(m.strain_energy(x, p) == doctest::Approx(U).epsilon(1e-12));
}

TEST_CASE("equations are equivariant under the reflection (v phi) -> (-v -phi) at alpha0 = 0 for all aero variants") {
  // At α0 = 0 with odd C_L and even C_D the wing has the up–down/nose-up–nose-down reflection
  // symmetry: f(Sx) = S f(x), S = diag(−1 on v and φ blocks, +1 on w), for q and q̇ alike.
  for (const char* aero : {"quasi_steady_theodorsen", "relative_wind", "qs0"}) {
    HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3, .aero = aero});
    Eigen::VectorXd p = m.default_params();
    set(m, p, "V", 18.0);
    set(m, p, "CD2", 0.3);
    set(m, p, "zeta", 0.01);
    Eigen::VectorXd x = large_state() * 0.3, s = Eigen::VectorXd::Ones(18);
    for (int half = 0; half < 2; ++half)
      for (int i = 0; i < 3; ++i) s[9 * half + i] = s[9 * half + 6 + i] = -1.0;
    Eigen::VectorXd f(18), fs(18);
    m.rhs(x, p, f);
    m.rhs(s.cwiseProduct(x), p, fs);
    CAPTURE(aero);
    CHECK((fs - s.cwiseProduct(f)).norm() < 1e-12 * f.norm());
  }
}

}  // TEST_SUITE
