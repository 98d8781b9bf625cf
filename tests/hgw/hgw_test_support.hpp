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

/// Eigenvalues of the Jacobian at x (with eigenvectors when `vectors`).
inline Eigen::EigenSolver<Eigen::MatrixXd> eigen(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x,
                                                  bool vectors) {
  Eigen::MatrixXd J(m.dim(), m.dim());
  m.jacobian(x, p, J);
  return Eigen::EigenSolver<Eigen::MatrixXd>(J, vectors);
}
inline Eigen::VectorXcd spectrum(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x) {
  return eigen(m, p, x, false).eigenvalues();
}

struct HopfPoint {
  double V = NAN;        ///< m/s
  double omega = NAN;    ///< rad/s, imaginary part of the critical eigenvalue
  Eigen::VectorXd x;     ///< equilibrium at V
  Eigen::VectorXcd q;    ///< critical eigenvector (state space)
};

/// Which eigenvalues count for stability.
enum class Track {
  all,           ///< the largest real part over ALL eigenvalues (default: the weakly drag-damped
                 ///< in-plane pairs near the axis must not be missed, hgw-model.md "Continuation settings")
  not_in_plane,  ///< skip eigenvalues whose eigenvector is mostly in-plane (share_w > ½): for
                 ///< CD0 = 0, where the in-plane modes are exactly neutral at α0 = 0 and their
                 ///< real parts are round-off of either sign
};

/// Index of the critical eigenvalue of `es` under `track`.
inline int critical_index(const HgwModel& m, const Eigen::EigenSolver<Eigen::MatrixXd>& es, Track track) {
  int best = -1;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    if (track == Track::not_in_plane && m.participation(es.eigenvectors().col(i)).share_w > 0.5) continue;
    if (best < 0 || es.eigenvalues()[i].real() > es.eigenvalues()[best].real()) best = i;
  }
  return best;
}

/// Equilibrium at speed V, continued from x (natural-parameter steps from V_from if given).
inline Eigen::VectorXd equilibrium_at(const HgwModel& m, Eigen::VectorXd p, double V, Eigen::VectorXd x) {
  set(m, p, "V", V);
  const double r = equilibrium(m, p, x);
  if (!(r < 1e-8)) throw std::runtime_error("hgw_test: equilibrium Newton did not converge");
  return x;
}

/// Hopf point in V in [V_lo, V_hi] (stable at V_lo, unstable at V_hi) by bisection to |ΔV| ≤ tol.
/// The equilibrium is tracked from rest by Newton (it is bent statically by drag and α0).
inline HopfPoint hopf_in_V(const HgwModel& m, const Eigen::VectorXd& p, double V_lo, double V_hi,
                           Track track = Track::all, double tol = 1e-9) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.dim());
  for (int k = 1; k <= 10; ++k) x = equilibrium_at(m, p, V_lo * k / 10.0, x);  // Newton always starts close
  const Eigen::VectorXd x_lo = x;
  auto g = [&](double V, Eigen::VectorXd& xg) {
    xg = equilibrium_at(m, p, V, xg);
    Eigen::VectorXd pv = p;
    set(m, pv, "V", V);
    const auto es = eigen(m, pv, xg, track != Track::all);
    return es.eigenvalues()[critical_index(m, es, track)].real();
  };
  Eigen::VectorXd xh = x_lo;
  for (int k = 1; k <= 20; ++k) xh = equilibrium_at(m, p, V_lo + (V_hi - V_lo) * k / 20.0, xh);
  Eigen::VectorXd xa = x_lo;
  const double glo = g(V_lo, xa), ghi = g(V_hi, xh);
  if (!(glo < 0 && ghi > 0)) throw std::runtime_error("hgw_test: no stability change in the bracket");
  double a = V_lo, b = V_hi;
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
  const auto es = eigen(m, pv, h.x, true);
  const int i = critical_index(m, es, track);
  h.omega = std::abs(es.eigenvalues()[i].imag());
  h.q = es.eigenvectors().col(i);
  return h;
}

}  // namespace hgw_test
