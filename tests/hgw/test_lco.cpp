// Limit cycles of the HGW model by an independent method, no continuation engine: single
// shooting with Newton on the period map (RK4 on the state and on its variational equations
// with the model's exact Jacobian), phase condition q̇_φ1(0) = 0. Floquet multipliers are the
// eigenvalues of the monodromy matrix. Targets: targets.md row 12 (relative_wind, ζ = 0, at
// 1.02 V_H) and row 17 (default aero, ζ = 0.003, at 70 ft/s).
// Run: build-hgw/tests/test_hgw -ts=hgw-lco
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::kFt;
using hgw_test::set;

namespace {

/// x ← φ_T(x) by `steps` RK4 steps; with Phi, also the monodromy of the RK4 map (exact
/// derivative of the discrete flow, so Newton converges quadratically).
void flow(const HgwModel& m, const Eigen::VectorXd& p, Eigen::VectorXd& x, double T, int steps,
          Eigen::MatrixXd* Phi = nullptr) {
  const int N = m.dim();
  const double h = T / steps;
  Eigen::VectorXd k1(N), k2(N), k3(N), k4(N);
  Eigen::MatrixXd J(N, N);
  if (Phi) Phi->setIdentity(N, N);
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd x1 = x;
    m.rhs(x1, p, k1);
    const Eigen::VectorXd x2 = x + 0.5 * h * k1;
    m.rhs(x2, p, k2);
    const Eigen::VectorXd x3 = x + 0.5 * h * k2;
    m.rhs(x3, p, k3);
    const Eigen::VectorXd x4 = x + h * k3;
    m.rhs(x4, p, k4);
    if (Phi) {
      m.jacobian(x1, p, J);
      const Eigen::MatrixXd P1 = J * *Phi;
      m.jacobian(x2, p, J);
      const Eigen::MatrixXd P2 = J * (*Phi + 0.5 * h * P1);
      m.jacobian(x3, p, J);
      const Eigen::MatrixXd P3 = J * (*Phi + 0.5 * h * P2);
      m.jacobian(x4, p, J);
      const Eigen::MatrixXd P4 = J * (*Phi + h * P3);
      *Phi += h / 6 * (P1 + 2 * P2 + 2 * P3 + P4);
    }
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

struct Lco {
  double T = 0;
  std::vector<double> multipliers_abs;  ///< descending
  double trivial_error = 0;              ///< |μ − 1| of the multiplier nearest 1
  double pp_qv1 = 0, pp_qphi1 = 0, pp_vmid = 0;  ///< peak-to-peak over one period
};

/// The LCO at speed V born at the Hopf point h, from the linear guess x_eq + amp·Re(q)/|q_φ1|.
/// 800 RK4 steps per period: the period agrees with 1500 and 4000 steps to 1e-8 relative, the
/// weakest non-trivial multiplier (an in-plane pair at 0.99969 for row 12) to 2e-6.
Lco shoot(const HgwModel& m, Eigen::VectorXd p, const hgw_test::HopfPoint& h, double V, double amp) {
  const int N = m.dim(), n = N / 2, iphi = m.modes_v() + m.modes_w();
  const int steps = 800;
  set(m, p, "V", V);
  const Eigen::VectorXd xe = hgw_test::equilibrium_at(m, p, V, h.x);
  Eigen::VectorXd x = xe + amp / std::abs(h.q[iphi]) * h.q.real();
  double T = 2 * std::numbers::pi / h.omega;
  for (int s = 0; s < 2 * steps; ++s) {  // move to the phase q̇_φ1 = 0 (a maximum of φ1)
    Eigen::VectorXd y = x;
    flow(m, p, y, T / steps, 1);
    const bool crossed = x[n + iphi] > 0 && y[n + iphi] <= 0;
    x = y;
    if (crossed) break;
  }
  Eigen::MatrixXd Phi;
  Eigen::VectorXd f(N);
  double res = 1;
  for (int it = 0; it < 15 && res > 1e-11; ++it) {
    Eigen::VectorXd y = x;
    flow(m, p, y, T, steps, &Phi);
    m.rhs(y, p, f);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N + 1, N + 1);
    Eigen::VectorXd r(N + 1);
    A.topLeftCorner(N, N) = Phi - Eigen::MatrixXd::Identity(N, N);
    A.topRightCorner(N, 1) = f;
    A(N, n + iphi) = 1;
    r.head(N) = y - x;
    r[N] = x[n + iphi];
    res = r.norm();
    const Eigen::VectorXd d = A.fullPivLu().solve(-r);
    x += d.head(N);
    T += d[N];
  }
  REQUIRE(res < 1e-10);
  Lco out;
  out.T = T;
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(Phi).eigenvalues();
  out.trivial_error = 1e300;
  for (int i = 0; i < N; ++i) {
    out.multipliers_abs.push_back(std::abs(mu[i]));
    out.trivial_error = std::min(out.trivial_error, std::abs(mu[i] - 1.0));
  }
  std::sort(out.multipliers_abs.rbegin(), out.multipliers_abs.rend());
  Eigen::VectorXd lo = x, hi = x, mon(4), mlo = Eigen::VectorXd::Constant(4, 1e300), mhi = -mlo, y = x;
  for (int s = 0; s < steps; ++s) {
    flow(m, p, y, T / steps, 1);
    lo = lo.cwiseMin(y);
    hi = hi.cwiseMax(y);
    m.monitors(y, p, mon);
    mlo = mlo.cwiseMin(mon);
    mhi = mhi.cwiseMax(mon);
  }
  out.pp_qv1 = hi[0] - lo[0];
  out.pp_qphi1 = hi[iphi] - lo[iphi];
  out.pp_vmid = mhi[0] - mlo[0];
  return out;
}

}  // namespace

TEST_SUITE("hgw-lco") {

TEST_CASE("row 12: relative_wind LCO at 1.02 V_H is nearly pure torsion with period 1.38147 s and stable") {
  const HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2, .aero = "relative_wind"});
  const Eigen::VectorXd p = m.default_params();
  const auto h = hgw_test::hopf_in_V(m, p, 10, 25);
  const Lco lco = shoot(m, p, h, 1.02 * h.V, 0.13);
  CHECK(std::abs(lco.T - 1.38147) <= 0.5e-5);
  CHECK(std::abs(lco.pp_qphi1 - 0.26) <= 0.005);  // Spec: "≈ 0.26 rad"
  CHECK(std::abs(lco.pp_qv1 - 4e-4) <= 0.5e-4);   // Spec: "only 4e-4"
  // Stable (between HB and the torus point at 58.07 ft/s): all non-trivial multipliers inside;
  // the largest is the weakly damped in-plane pair that leaves the circle at the NS point.
  CHECK(lco.trivial_error < 1e-6);
  CHECK(lco.multipliers_abs[1] < 1 - 1e-4);
  CHECK(lco.multipliers_abs[1] > 1 - 1e-3);
}

TEST_CASE("row 17: default aero zeta = 0.003 LCO at 70 ft/s: period 1.471 s - p2p q_v1 0.0356 - v(L/2) 0.110 m - q_phi1 0.461 rad - stable") {
  const HgwModel m(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "zeta", 0.003);
  const auto h = hgw_test::hopf_in_V(m, p, 10, 25);
  const Lco lco = shoot(m, p, h, 70 * kFt, 0.23);
  CHECK(std::abs(lco.T - 1.471) <= 0.5e-3);
  CHECK(std::abs(lco.pp_qv1 - 0.0356) <= 0.5e-4);
  CHECK(std::abs(lco.pp_vmid - 0.110) <= 0.5e-3);
  CHECK(std::abs(lco.pp_qphi1 - 0.461) <= 0.5e-3);
  CHECK(lco.trivial_error < 1e-6);
  CHECK(lco.multipliers_abs[1] < 1 - 1e-3);  // stable: the paper's LCO at 70 ft/s
}

}  // TEST_SUITE
