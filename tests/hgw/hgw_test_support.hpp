// Helpers shared by the HGW tests: an independent linear-stability analysis that needs no
// continuation engine. Equilibria by Newton with the model's exact Jacobian; stability from the
// eigenvalues of that Jacobian; Hopf points by bisection on the largest real part.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>

#include "models/hgw/hgw_model.hpp"

namespace hgw_test {

using models::hgw::HgwModel;
inline constexpr double kFt = 0.3048;  ///< m per ft

/// Sets a named parameter (throws on an unknown name).
inline void set(const HgwModel& m, Eigen::VectorXd& p, const char* name, double value) {
  const int i = m.param_index(name);
  if (i < 0) throw std::invalid_argument(name);
  p[i] = value;
}

/// Newton on f(x, p) = 0 from x (modified in place); returns the final residual norm.
inline double equilibrium(const HgwModel& m, const Eigen::VectorXd& p, Eigen::VectorXd& x, int max_it = 50) {
  const int n = m.dim();
  Eigen::VectorXd f(n);
  Eigen::MatrixXd J(n, n);
  double res = 0;
  for (int it = 0; it < max_it; ++it) {
    m.rhs(x, p, f);
    res = f.norm();
    m.jacobian(x, p, J);
    const Eigen::VectorXd dx = J.partialPivLu().solve(f);
    x -= dx;
    if (dx.norm() <= 1e-14 * (1.0 + x.norm())) break;
  }
  m.rhs(x, p, f);
  return f.norm();
}

/// Eigenvalues of the Jacobian at x.
inline Eigen::VectorXcd spectrum(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x) {
  Eigen::MatrixXd J(m.dim(), m.dim());
  m.jacobian(x, p, J);
  return Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
}

struct HopfPoint {
  double V = NAN;        ///< m/s
  double omega = NAN;    ///< rad/s, imaginary part of the critical eigenvalue
  Eigen::VectorXd x;     ///< equilibrium at V
  Eigen::VectorXcd q;    ///< critical eigenvector (state space)
};

/// Selects the "critical" real part of a spectrum: by default the largest over ALL eigenvalues
/// (the weakly drag-damped in-plane pairs near the axis must not be missed, hgw-model.md
/// "Continuation settings"); with omega_guess > 0, the eigenvalue whose frequency is nearest.
inline double critical_real(const Eigen::VectorXcd& ev, double omega_guess, double* omega = nullptr) {
  int best = 0;
  for (int i = 1; i < ev.size(); ++i) {
    const bool better = omega_guess > 0
                            ? std::abs(std::abs(ev[i].imag()) - omega_guess) < std::abs(std::abs(ev[best].imag()) - omega_guess)
                            : ev[i].real() > ev[best].real();
    if (better) best = i;
  }
  if (omega) *omega = std::abs(ev[best].imag());
  return ev[best].real();
}

/// Equilibrium at speed V, continued from x (natural-parameter steps from V_from if given).
inline Eigen::VectorXd equilibrium_at(const HgwModel& m, Eigen::VectorXd p, double V, Eigen::VectorXd x) {
  set(m, p, "V", V);
  const double r = equilibrium(m, p, x);
  if (!(r < 1e-8)) throw std::runtime_error("hgw_test: equilibrium Newton did not converge");
  return x;
}

/// Hopf point in V in [V_lo, V_hi] (stable at V_lo, unstable at V_hi) by bisection to |ΔV| ≤ tol.
/// The equilibrium is tracked from V_lo by Newton (it is bent statically by drag and α0).
inline HopfPoint hopf_in_V(const HgwModel& m, const Eigen::VectorXd& p, double V_lo, double V_hi,
                           double omega_guess = 0.0, double tol = 1e-9) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.dim());
  // March to V_lo in a few steps so Newton always starts close.
  for (int k = 1; k <= 10; ++k) x = equilibrium_at(m, p, V_lo * k / 10.0, x);
  Eigen::VectorXd x_lo = x;
  auto g = [&](double V, Eigen::VectorXd& xg) {
    xg = equilibrium_at(m, p, V, xg);
    Eigen::VectorXd pv = p;
    set(m, pv, "V", V);
    return critical_real(spectrum(m, pv, xg), omega_guess);
  };
  Eigen::VectorXd xh = x_lo;
  // March to V_hi in small steps (large static deflections at α0 ≠ 0).
  for (int k = 1; k <= 20; ++k) xh = equilibrium_at(m, p, V_lo + (V_hi - V_lo) * k / 20.0, xh);
  const double glo = g(V_lo, x_lo), ghi = g(V_hi, xh);
  if (!(glo < 0 && ghi > 0)) throw std::runtime_error("hgw_test: no stability change in the bracket");
  double a = V_lo, b = V_hi;
  Eigen::VectorXd xa = x_lo;
  while (b - a > tol) {
    const double c = 0.5 * (a + b);
    Eigen::VectorXd xc = xa;
    if (g(c, xc) < 0)
      a = c, xa = xc;
    else
      b = c;
  }
  HopfPoint h;
  h.V = 0.5 * (a + b);
  h.x = equilibrium_at(m, p, h.V, xa);
  Eigen::VectorXd pv = p;
  set(m, pv, "V", h.V);
  Eigen::MatrixXd J(m.dim(), m.dim());
  m.jacobian(h.x, pv, J);
  Eigen::EigenSolver<Eigen::MatrixXd> es(J);
  double om = 0;
  critical_real(es.eigenvalues(), omega_guess, &om);
  int best = 0;
  for (int i = 0; i < J.rows(); ++i)
    if (std::abs(es.eigenvalues()[i].imag() - om) < std::abs(es.eigenvalues()[best].imag() - om)) best = i;
  h.omega = om;
  h.q = es.eigenvectors().col(best);
  return h;
}

}  // namespace hgw_test
