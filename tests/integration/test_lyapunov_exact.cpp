// First Lyapunov coefficient against an independent closed form: for a planar system
//   x' = μx − ωy + f(x, y),  y' = ωx + μy + g(x, y)
// Guckenheimer & Holmes (1983, eq. 3.4.11) give the cubic coefficient a of r' = a r³:
//   16a = f_xxx + f_xyy + g_xxy + g_yyy + [f_xy(f_xx + f_yy) − g_xy(g_xx + g_yy) − f_xx g_xx + f_yy g_yy]/ω
// and with Kuznetsov's normalisation ⟨q, q⟩ = 1 (r² = 2|z|²) l1 = 2a/ω. The model is a user
// expression model, so B and C are exact (Taylor arithmetic) and l1 carries round-off only.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "models/expression/expression_model.hpp"

using namespace cont;

TEST_CASE("l1 of a planar Hopf point with quadratic and cubic terms equals 2a/omega (GH 3.4.11)") {
  const double a1 = 0.3, a2 = -0.7, a3 = 0.2, b1 = -0.5, b2 = 0.1;
  const double c1 = 0.4, c2 = 0.25, c3 = -0.6, d1 = -0.2, d2 = -0.3, w = 1.3;
  auto model = std::make_shared<const models::ExpressionModel>(
      std::vector<std::string>{"x", "y"},
      std::vector<std::pair<std::string, double>>{
          {"mu", -1.0}, {"w", w}, {"a1", a1}, {"a2", a2}, {"a3", a3}, {"b1", b1}, {"b2", b2},
          {"c1", c1}, {"c2", c2}, {"c3", c3}, {"d1", d1}, {"d2", d2}},
      std::vector<std::pair<std::string, std::string>>{
          {"x", "mu*x - w*y + a1*x^2 + a2*x*y + a3*y^2 + b1*x^3 + b2*x*y^2"},
          {"y", "w*x + mu*y + c1*x^2 + c2*x*y + c3*y^2 + d1*x^2*y + d2*y^3"}});
  const double fxx = 2 * a1, fxy = a2, fyy = 2 * a3, fxxx = 6 * b1, fxyy = 2 * b2;
  const double gxx = 2 * c1, gxy = c2, gyy = 2 * c3, gxxy = 2 * d1, gyyy = 6 * d2;
  const double a = (fxxx + fxyy + gxxy + gyyy) / 16.0 +
                   (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16.0 * w);

  EquilibriumProblem prob(wrap(model), model->default_params(), 0);
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  s.ds = 0.05;
  Labeler labels;
  const auto run = run_equilibria(prob, s, labels, start_from_guess(prob, Vec::Zero(2), s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(hbs.size() == 1);
  CHECK(std::abs(hbs[0]->point.p) < 1e-10);
  CHECK(hbs[0]->omega == doctest::Approx(w).epsilon(1e-10));
  // Exact B and C: agreement to 1e-9 relative (round-off in the linear solves only).
  CHECK(hbs[0]->first_lyapunov == doctest::Approx(2 * a / w).epsilon(1e-9));
  CHECK(hbs[0]->criticality == (a < 0 ? "supercritical" : "subcritical"));
}

TEST_CASE("finite-difference Jacobian of the System default matches the exact one") {
  // ε^(1/3) central differences: error ~ ε^(2/3)·|f'''| ≈ 1e-10 for O(1) derivatives; check 1e-7.
  auto model = std::make_shared<const models::ExpressionModel>(
      std::vector<std::string>{"x", "y", "z"},
      std::vector<std::pair<std::string, double>>{{"p", 0.7}},
      std::vector<std::pair<std::string, std::string>>{
          {"x", "sin(x*y) + p*z^2"}, {"y", "exp(-x) * cos(z) - p"}, {"z", "atan2(y, 1 + x^2) + sqrt(2 + z)"}});
  struct RhsOnly {
    std::shared_ptr<const models::ExpressionModel> m;
    int dim() const { return m->dim(); }
    const std::vector<std::string>& param_names() const { return m->param_names(); }
    void rhs(CVecRef u, CVecRef p, VecRef f) const { m->rhs(u, p, f); }
  };
  auto exact = wrap(model);
  auto fd = wrap(RhsOnly{model});
  CHECK(exact->jacobian_kind() == Derivative::exact);
  CHECK(fd->jacobian_kind() == Derivative::finite_difference);
  Vec u(3), p(1);
  u << 0.3, -0.8, 0.5;
  p << 0.7;
  Mat Je(3, 3), Jf(3, 3);
  exact->jacobian(u, p, Je);
  fd->jacobian(u, p, Jf);
  CHECK((Je - Jf).lpNorm<Eigen::Infinity>() < 1e-7 * std::max(1.0, Je.lpNorm<Eigen::Infinity>()));
  Vec de(3), df(3);
  exact->param_derivative(u, p, 0, de);
  fd->param_derivative(u, p, 0, df);
  CHECK((de - df).lpNorm<Eigen::Infinity>() < 1e-7);
  // Second and third forms: FD defaults vs exact Taylor forms (ε^(1/4), ε^(1/5) steps: ~1e-7, 1e-5).
  Vec a(3), b(3), c(3), e2(3), f2(3), e3(3), f3(3);
  a << 0.2, -0.5, 0.9;
  b << -0.4, 0.1, 0.3;
  c << 0.6, 0.7, -0.2;
  exact->second_derivative(u, p, a, b, e2);
  fd->second_derivative(u, p, a, b, f2);
  CHECK((e2 - f2).lpNorm<Eigen::Infinity>() < 1e-5);
  exact->third_derivative(u, p, a, b, c, e3);
  fd->third_derivative(u, p, a, b, c, f3);
  CHECK((e3 - f3).lpNorm<Eigen::Infinity>() < 1e-3);
}
