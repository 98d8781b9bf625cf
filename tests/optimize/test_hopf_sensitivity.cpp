// Hopf-point sensitivities (cont::hopf_sensitivity, the implicit function theorem on the standard
// augmented Hopf system) against closed forms and against central differences of re-solved Hopf
// points; and the gradients FlutterDesign gives the optimisers (dl1 by differences) on the HGW.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <cont/codim2/hopf_point.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/campaigns/optimize_problem.hpp"
#include "optimize_support.hpp"
#include "tests/approx_rel.hpp"

namespace {

/// Hopf normal form with a design parameter θ: ż = (p − g(θ) + i w(θ)) z − z|z|², z = x + iy,
/// g = θ² + sin θ, w = 1 + θ² (+ a state shift s(θ) = θ so the equilibrium moves with θ).
/// Hopf point p_H = g(θ), ω = w(θ); dp_H/dθ = 2θ + cos θ, dω/dθ = 2θ.
struct DesignedHopf {
  static constexpr std::array<const char*, 2> names{"p", "theta"};
  int dim() const { return 2; }
  std::array<const char*, 2> param_names() const { return names; }
  void rhs(cont::CVecRef u, cont::CVecRef par, cont::VecRef f) const {
    const double p = par[0], th = par[1];
    const double x = u[0] - th, y = u[1];
    const double mu = p - (th * th + std::sin(th)), w = 1.0 + th * th, r2 = x * x + y * y;
    f[0] = mu * x - w * y - x * r2;
    f[1] = w * x + mu * y - y * r2;
  }
  void jacobian(cont::CVecRef u, cont::CVecRef par, cont::MatRef J) const {
    const double p = par[0], th = par[1];
    const double x = u[0] - th, y = u[1];
    const double mu = p - (th * th + std::sin(th)), w = 1.0 + th * th, r2 = x * x + y * y;
    J << mu - r2 - 2 * x * x, -w - 2 * x * y, w - 2 * x * y, mu - r2 - 2 * y * y;
  }
};

cont::HopfPoint solve_at(const std::shared_ptr<cont::System>& sys, double th, const cont::HopfPoint* from) {
  cont::Vec par(2);
  par << 0.0, th;
  cont::Vec u0(2);
  u0 << th + 0.01, -0.02;
  cont::CVec q0(2);
  q0 << cont::Complex(1.0, 0.0), cont::Complex(0.0, -1.0);
  if (from) return cont::refine_hopf_point(sys, par, 0, from->u, from->p, from->omega, from->q);
  return cont::refine_hopf_point(sys, par, 0, u0, th * th + std::sin(th) + 0.05, 1.0 + th * th - 0.05,
                                 q0 / std::sqrt(2.0));
}

}  // namespace

TEST_CASE("hopf_sensitivity of a designed normal form matches the closed form and central differences" *
          doctest::test_suite("optimize")) {
  const auto sys = cont::wrap(DesignedHopf{});
  for (const double th : {0.3, -0.7, 1.2}) {
    CAPTURE(th);
    const cont::HopfPoint hp = solve_at(sys, th, nullptr);
    REQUIRE(hp.converged);
    CHECK(hp.p == doctest::Approx(th * th + std::sin(th)).epsilon(1e-12));
    CHECK(hp.omega == doctest::Approx(1.0 + th * th).epsilon(1e-12));
    CHECK(hp.l1 < 0.0);
    cont::Vec par(2);
    par << hp.p, th;
    const cont::HopfSensitivity s = cont::hopf_sensitivity(sys, par, 0, hp, {1});
    CHECK(s.dp[0] == doctest::Approx(2 * th + std::cos(th)).epsilon(1e-9));
    CHECK(s.domega[0] == doctest::Approx(2 * th).epsilon(1e-9));
    // Central differences of re-solved points, warm-started from hp.
    const double h = 1e-5;
    const cont::HopfPoint a = solve_at(sys, th + h, &hp), b = solve_at(sys, th - h, &hp);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    MESSAGE("theta = " << th << ": dp/dθ relative error " << std::abs(s.dp[0] / (2 * th + std::cos(th)) - 1)
                       << ", vs differences " << std::abs(s.dp[0] / ((a.p - b.p) / (2 * h)) - 1));
    CHECK(s.dp[0] == doctest::Approx((a.p - b.p) / (2 * h)).epsilon(1e-7));
    CHECK(s.domega[0] == doctest::Approx((a.omega - b.omega) / (2 * h)).epsilon(1e-7));
  }
}

TEST_CASE("hopf sensitivities of the HGW 2+2+2 wing agree with central differences to 1e-6 relative and dl1 to 1e-5" *
          doctest::test_suite("optimize")) {
  // Three design parameters of different kinds: a stiffness, a mass, a geometric offset.
  optest::CaseFile file("hgw-sensitivity", optest::hgw_case(R"([optimize]
objective = "max_flutter"
supercritical = true
[optimize.design]
D_xi = { bounds = [7e5, 1.5e6] }
m    = { bounds = [400.0, 700.0] }
x_cg = { bounds = [0.70, 0.85] }
)"));
  const aerobif::CaseSpec spec = aerobif::read_case_file(file.path(), {}, aerobif::CaseUse::optimize);
  aerobif::FlutterDesign design(spec, aerobif::make_model(spec));
  aerobif::DesignEvaluation& ev = design.evaluate(design.to_x(design.start()));
  REQUIRE(ev.ok);
  CHECK(ev.flutter == doctest::Approx(18.18503).epsilon(5e-7));  // targets.md row 17
  REQUIRE(design.gradients(ev));
  const cont::Vec x0 = ev.x, d_flutter = ev.d_flutter, d_omega = ev.d_omega, d_l1 = ev.d_l1;
  for (int k = 0; k < design.n(); ++k) {
    CAPTURE(design.names()[static_cast<std::size_t>(k)]);
    const double width = design.upper()[k] - design.lower()[k];
    const double hx = 2e-4;  // in the scaled design: h = 2e-4 of the bound width
    cont::Vec xp = x0, xm = x0;
    xp[k] += hx;
    xm[k] -= hx;
    const aerobif::DesignEvaluation& a = design.evaluate(xp);
    const aerobif::DesignEvaluation& b = design.evaluate(xm);
    REQUIRE(a.ok);
    REQUIRE(b.ok);
    CHECK(a.source == "newton");
    const double h = hx * width;
    const double fd_flutter = (a.flutter - b.flutter) / (2 * h), fd_omega = (a.omega - b.omega) / (2 * h);
    const double fd_l1 = (a.l1 - b.l1) / (2 * h);
    MESSAGE(design.names()[static_cast<std::size_t>(k)] << ": dV/dθ = " << d_flutter[k] << " (relative difference "
            << std::abs(d_flutter[k] / fd_flutter - 1) << "), dω/dθ = " << d_omega[k] << " ("
            << std::abs(d_omega[k] / fd_omega - 1) << "), dl1/dθ = " << d_l1[k] << " (" << std::abs(d_l1[k] / fd_l1 - 1)
            << ")");
    // Relative: the derivatives with respect to D_xi are ~1e-5 m/s per N m^2, where an absolute
    // Approx(...).epsilon(1e-6) accepted any value within 8 % (dV), 51 % (domega) or not at all (dl1).
    CHECK_REL(d_flutter[k], fd_flutter, 1e-6);
    CHECK_REL(d_omega[k], fd_omega, 1e-6);
    // dl1 is itself a difference (step l1_fd_step = 1e-4 of the width): agreement to O(h^2).
    CHECK_REL(d_l1[k], fd_l1, 1e-5);
  }
}
