#include "cont/codim2/jacobian_derivatives.hpp"

#include <cmath>
#include <limits>

namespace cont {

Mat jacobian_along(const System& sys, const Vec& u, const Vec& p, const Vec& w) {
  const int n = sys.dim();
  Mat D(n, n);
  if (sys.second_derivative_kind() == Derivative::exact) {
    Vec e = Vec::Zero(n), col(n);
    for (int j = 0; j < n; ++j) {
      e[j] = 1.0;
      sys.second_derivative(u, p, e, w, col);
      D.col(j) = col;
      e[j] = 0.0;
    }
    return D;
  }
  const double wn = w.lpNorm<Eigen::Infinity>();
  if (wn == 0.0) return Mat::Zero(n, n);
  // Step along the unit direction w/|w|∞, scaled like the state (as System's own differences).
  const double h = std::cbrt(std::numeric_limits<double>::epsilon()) *
                   std::max(1.0, u.lpNorm<Eigen::Infinity>());
  const Vec d = w / wn;
  Mat Jp(n, n), Jm(n, n);
  sys.jacobian(u + h * d, p, Jp);
  sys.jacobian(u - h * d, p, Jm);
  D = (Jp - Jm) * (wn / (2.0 * h));
  return D;
}

Mat jacobian_param_derivative(const System& sys, const Vec& u, const Vec& p, int k) {
  const int n = sys.dim();
  const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(p[k]));
  Vec pp = p, pm = p;
  pp[k] += h;
  pm[k] -= h;
  Mat Jp(n, n), Jm(n, n);
  sys.jacobian(u, pp, Jp);
  sys.jacobian(u, pm, Jm);
  return (Jp - Jm) / (pp[k] - pm[k]);
}

}  // namespace cont
