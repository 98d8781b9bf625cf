// Exact derivatives of the HGW right-hand side against central finite differences, for all three
// aerodynamic variants, at a large, non-trivial state (every nonlinear term active: bent in
// both planes, twisted, moving, α0 ≠ 0, damping on, stall active).
// Run: build-hgw/tests/test_hgw -ts=hgw-derivatives
#include <doctest/doctest.h>

#include <string>

#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {

struct Setup {
  HgwModel model;
  Eigen::VectorXd p, x, a, b, c;
};

Setup make(const std::string& aero) {
  Setup s{HgwModel(Options{.modes_v = 2, .modes_w = 2, .modes_phi = 2, .quadrature_points = 24, .aero = aero}),
          {}, {}, {}, {}, {}};
  const HgwModel& m = s.model;
  s.p = m.default_params();
  set(m, s.p, "V", 17.0);
  set(m, s.p, "alpha0_deg", 2.0);
  set(m, s.p, "zeta", 0.01);
  set(m, s.p, "CD2", 0.5);
  set(m, s.p, "I_eta", 3.0);
  set(m, s.p, "I_zeta", 1.0);
  const int n = m.n_q();
  s.x.resize(2 * n);
  // q: v 1.2 m / -0.3 m, w 0.4 m / 0.1 m, φ 0.15 / -0.05 rad; q̇ similar magnitudes.
  s.x << 1.2, -0.3, 0.4, 0.1, 0.15, -0.05, 0.8, 0.2, -0.5, 0.3, 0.4, -0.2;
  s.a.resize(2 * n);
  s.b.resize(2 * n);
  s.c.resize(2 * n);
  s.a << 0.3, 0.1, -0.2, 0.05, 0.1, 0.02, -0.4, 0.2, 0.1, -0.1, 0.3, 0.05;
  s.b << -0.1, 0.2, 0.3, -0.1, 0.05, 0.04, 0.2, -0.3, 0.2, 0.1, -0.2, 0.1;
  s.c << 0.2, -0.2, 0.1, 0.2, -0.07, 0.03, 0.1, 0.1, -0.3, 0.2, 0.1, -0.15;
  return s;
}

/// max_i |u_i − v_i| / max(max_i |v_i|, floor)
double rel_err(const Eigen::VectorXd& u, const Eigen::VectorXd& v, double floor = 1e-12) {
  return (u - v).cwiseAbs().maxCoeff() / std::max(v.cwiseAbs().maxCoeff(), floor);
}

/// Fourth-order central difference of g(t) at t = 0: [−g(2h) + 8g(h) − 8g(−h) + g(−2h)]/12h.
/// Truncation h⁴|g⁽⁵⁾|/30, rounding ≈ ε|g|/h: with h = 1e-3 the rounding term (the accelerations
/// reach |f| ~ 1e4 for the stiff high in-plane modes, so ≈ 1e-9 absolute) dominates and stays
/// well below the 1e-8 relative tolerances used here, which any missing term would exceed by
/// orders of magnitude.
template <class G>
Eigen::VectorXd diff4(G&& g, double h = 1e-3) {
  return (-g(2 * h) + 8.0 * g(h) - 8.0 * g(-h) + g(-2 * h)) / (12.0 * h);
}

void check_variant(const std::string& aero) {
  Setup s = make(aero);
  const HgwModel& m = s.model;
  const int N = m.dim();
  Eigen::MatrixXd J(N, N);
  m.jacobian(s.x, s.p, J);

  SUBCASE("jacobian vs central differences of rhs") {
    for (int j = 0; j < N; ++j) {
      const Eigen::VectorXd fd = diff4([&](double t) {
        Eigen::VectorXd xt = s.x, ft(N);
        xt[j] += t;
        m.rhs(xt, s.p, ft);
        return ft;
      });
      CAPTURE(j);
      CHECK(rel_err(J.col(j), fd, 1e-2) < 1e-8);
    }
  }
  SUBCASE("second_derivative vs central differences of the exact jacobian") {
    // D²f[a,b] = d/dt J(x + t b) a at t = 0.
    const Eigen::VectorXd fd = diff4([&](double t) {
      Eigen::MatrixXd Jt(N, N);
      m.jacobian(s.x + t * s.b, s.p, Jt);
      return Eigen::VectorXd(Jt * s.a);
    });
    Eigen::VectorXd B(N), Bt(N);
    m.second_derivative(s.x, s.p, s.a, s.b, B);
    m.second_derivative(s.x, s.p, s.b, s.a, Bt);
    CHECK(rel_err(B, fd) < 1e-8);
    CHECK(rel_err(Bt, B) < 1e-13);  // symmetry of the bilinear form (round-off only)
    CHECK(B.head(m.n_q()).cwiseAbs().maxCoeff() == 0.0);  // q̇ rows are linear in x
  }
  SUBCASE("third_derivative vs central differences of the exact second derivative") {
    // D³f[a,b,c] = d/dt D²f(x + t c)[a,b] at t = 0.
    const Eigen::VectorXd fd = diff4([&](double t) {
      Eigen::VectorXd Bt(N);
      m.second_derivative(s.x + t * s.c, s.p, s.a, s.b, Bt);
      return Bt;
    });
    Eigen::VectorXd C(N), C2(N);
    m.third_derivative(s.x, s.p, s.a, s.b, s.c, C);
    m.third_derivative(s.x, s.p, s.c, s.a, s.b, C2);
    CHECK(rel_err(C, fd) < 1e-8);
    CHECK(rel_err(C2, C) < 1e-12);  // symmetric trilinear form
  }
}

}  // namespace

TEST_SUITE("hgw-derivatives") {
TEST_CASE("exact derivatives match finite differences: quasi_steady_theodorsen") { check_variant("quasi_steady_theodorsen"); }
TEST_CASE("exact derivatives match finite differences: relative_wind") { check_variant("relative_wind"); }
TEST_CASE("exact derivatives match finite differences: qs0") { check_variant("qs0"); }

TEST_CASE("jacobian is exact for 3+3+3 modes too (two AD passes of 12 and 6 columns)") {
  // 18 states = 12 + 6 seeded columns: checks the chunking of the forward-mode passes.
  HgwModel m(Options{.modes_v = 3, .modes_w = 3, .modes_phi = 3});
  Eigen::VectorXd p = m.default_params();
  set(m, p, "V", 15.0);
  set(m, p, "alpha0_deg", 3.0);
  const int N = m.dim();
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(N, -0.3, 0.4);
  Eigen::MatrixXd J(N, N);
  m.jacobian(x, p, J);
  for (int j = 0; j < N; ++j) {
    const Eigen::VectorXd fd = diff4([&](double t) {
      Eigen::VectorXd xt = x, ft(N);
      xt[j] += t;
      m.rhs(xt, p, ft);
      return ft;
    });
    CAPTURE(j);
    CHECK(rel_err(J.col(j), fd, 1e-2) < 1e-8);
  }
}
}
