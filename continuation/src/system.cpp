// Finite-difference defaults of cont::System. Step sizes balance truncation against round-off:
// central first differences ε^(1/3), second differences ε^(1/4), third differences ε^(1/5).
#include "cont/system.hpp"

#include <cmath>
#include <limits>

namespace cont {
namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();

double scaled_step(double root_eps, CVecRef u, CVecRef d) {
  const double dn = d.lpNorm<Eigen::Infinity>();
  return dn == 0.0 ? 0.0 : root_eps * std::max(1.0, u.lpNorm<Eigen::Infinity>()) / dn;
}
}  // namespace

void System::jacobian(CVecRef u, CVecRef p, MatRef J) const {
  const int n = dim();
  const double h0 = std::cbrt(kEps);
  Vec up = u, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = h0 * std::max(1.0, std::abs(u[j]));
    up[j] = u[j] + h;
    rhs(up, p, fp);
    up[j] = u[j] - h;
    rhs(up, p, fm);
    up[j] = u[j];
    J.col(j) = (fp - fm) / (2.0 * h);
  }
}

void System::param_derivative(CVecRef u, CVecRef p, int k, VecRef df) const {
  const int n = dim();
  const double h = std::cbrt(kEps) * std::max(1.0, std::abs(p[k]));
  Vec pp = p, fp(n), fm(n);
  pp[k] = p[k] + h;
  rhs(u, pp, fp);
  pp[k] = p[k] - h;
  rhs(u, pp, fm);
  df = (fp - fm) / (2.0 * h);
}

void System::extended_jacobian(CVecRef u, CVecRef p, int k, MatRef Jx) const {
  const int n = dim();
  jacobian(u, p, Jx.leftCols(n));
  Vec df(n);
  param_derivative(u, p, k, df);
  Jx.col(n) = df;
}

Vec System::directional_fd(CVecRef u, CVecRef p, CVecRef d, int order) const {
  const int n = dim();
  Vec out = Vec::Zero(n), f(n);
  if (d.lpNorm<Eigen::Infinity>() == 0.0) return out;
  auto at = [&](double t) {
    rhs(u + t * d, p, f);
    return f;
  };
  if (order == 2) {
    const double h = scaled_step(std::pow(kEps, 0.25), u, d);
    rhs(u, p, f);
    const Vec f0 = f;
    out = (at(h) - 2.0 * f0 + at(-h)) / (h * h);
  } else {  // order 3: [f(2h) - 2f(h) + 2f(-h) - f(-2h)] / (2h³), error O(h²)
    const double h = scaled_step(std::pow(kEps, 0.2), u, d);
    out = (at(2 * h) - 2.0 * at(h) + 2.0 * at(-h) - at(-2 * h)) / (2.0 * h * h * h);
  }
  return out;
}

void System::second_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, VecRef out) const {
  const int n = dim();
  if (jacobian_kind() == Derivative::exact) {
    const double h = scaled_step(std::cbrt(kEps), u, b);
    if (h == 0.0) {
      out.setZero();
      return;
    }
    Mat Jp(n, n), Jm(n, n);
    jacobian(u + h * b, p, Jp);
    jacobian(u - h * b, p, Jm);
    out = (Jp - Jm) * a / (2.0 * h);
    return;
  }
  // Polarisation: B(a, b) = [D²f(a+b) - D²f(a-b)] / 4.
  out = (directional_fd(u, p, a + b, 2) - directional_fd(u, p, a - b, 2)) / 4.0;
}

void System::third_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, CVecRef c,
                              VecRef out) const {
  const int n = dim();
  if (second_derivative_kind() == Derivative::exact) {
    const double h = scaled_step(std::cbrt(kEps), u, c);
    if (h == 0.0) {
      out.setZero();
      return;
    }
    Vec bp(n), bm(n);
    second_derivative(u + h * c, p, a, b, bp);
    second_derivative(u - h * c, p, a, b, bm);
    out = (bp - bm) / (2.0 * h);
    return;
  }
  // Polarisation of a symmetric trilinear form: C(a,b,c) = (1/24) Σ_{s,t=±1} s·t·D³f(a + s b + t c).
  out.setZero();
  for (int s : {1, -1})
    for (int t : {1, -1}) out += double(s * t) * directional_fd(u, p, a + s * b + t * c, 3);
  out /= 24.0;
}

}  // namespace cont
