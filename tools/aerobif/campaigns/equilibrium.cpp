#include "aerobif/campaigns/equilibrium.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include <cont/spectrum.hpp>

namespace aerobif {

std::string find_equilibrium(const cont::System& sys, const cont::Vec& p, cont::Vec& u, int* iterations) {
  const int n = sys.dim();
  cont::Vec f(n), ft(n);
  cont::Mat J(n, n);
  int unused = 0;
  int& it = iterations ? *iterations : unused;
  it = 0;
  sys.rhs(u, p, f);
  if (!f.allFinite()) return "f is not finite at the guess";
  // The guess is the equilibrium: no Jacobian needed (it may be infinite there, as of x^0.5 at 0,
  // which the caller then reports as such).
  if (f.lpNorm<Eigen::Infinity>() == 0.0) return "";
  for (it = 1; it <= 50; ++it) {
    sys.jacobian(u, p, J);
    if (!J.allFinite()) return "the Jacobian is not finite";
    const Eigen::FullPivLU<cont::Mat> lu(J);
    if (!lu.isInvertible()) return "singular Jacobian";
    const cont::Vec du = lu.solve(-f);
    double lambda = 1.0;
    cont::Vec ut;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, lambda *= 0.5) {
      ut = u + lambda * du;
      sys.rhs(ut, p, ft);
      accepted = ft.allFinite() && ft.norm() <= (1.0 - 1e-4 * lambda) * f.norm() + 1e-300;
    }
    if (!accepted) {
      // At round-off level no decrease is possible: accept if the residual is already tiny.
      if (f.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, u.lpNorm<Eigen::Infinity>())) return "";
      return "no decrease of |f| along the Newton direction";
    }
    const double step = (ut - u).lpNorm<Eigen::Infinity>();
    u = ut;
    f = ft;
    if (step <= 1e-13 * std::max(1.0, u.lpNorm<Eigen::Infinity>()) || f.lpNorm<Eigen::Infinity>() == 0.0) return "";
    if (step <= 1e-10 * std::max(1.0, u.lpNorm<Eigen::Infinity>()) &&
        f.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, u.lpNorm<Eigen::Infinity>()))
      return "";
  }
  return "no convergence in 50 iterations";
}

Leading leading_mode(const cont::Mat& J) {
  const cont::Spectrum s = cont::compute_spectrum(J, true);
  Leading L;
  L.values = s.values;
  L.lambda = s.values[0];
  cont::CVec v = s.vectors.col(0);
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  v *= std::conj(v[k]) / std::abs(v[k]);
  L.d = v.real();
  L.d /= L.d.lpNorm<Eigen::Infinity>();
  const double tiny = 1e-8 * s.scale;
  L.oscillatory = std::abs(L.lambda.imag()) > tiny;
  if (L.oscillatory) {
    L.t_ref = 2 * std::numbers::pi / std::abs(L.lambda.imag());
    L.t_ref_kind = "period";
  } else {
    L.t_ref_kind = "time_constant";
    L.t_ref = 1.0;
    for (int i = 0; i < s.values.size(); ++i)  // the first eigenvalue that sets a time scale
      if (std::abs(s.values[i]) > 1e-6 * s.scale) {
        const cont::Complex z = s.values[i];
        L.t_ref = std::abs(z.imag()) > tiny ? 2 * std::numbers::pi / std::abs(z.imag()) : 1.0 / std::abs(z);
        break;
      }
  }
  return L;
}

}  // namespace aerobif
