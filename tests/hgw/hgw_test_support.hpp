// Helpers shared by the HGW tests: an independent linear-stability analysis that needs no
// continuation engine. Equilibria by Newton with the model's exact Jacobian; stability from the
// eigenvalues of that Jacobian; Hopf points by bisection on the largest real part; the first
// Lyapunov coefficient from the exact second and third derivatives (Kuznetsov's formula).
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <complex>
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

/// Newton on f(x, p) = 0 from x (modified in place) with the exact Jacobian; returns the final
/// residual norm.
inline double equilibrium(const HgwModel& m, const Eigen::VectorXd& p, Eigen::VectorXd& x, int max_it = 50) {
  const int n = m.dim();
  Eigen::VectorXd f(n);
  Eigen::MatrixXd J(n, n);
  for (int it = 0; it < max_it; ++it) {
    m.rhs(x, p, f);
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

/// Equilibrium at speed V by Newton from the guess x (callers step V in small increments).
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


/// Complex bilinear form B(u, v) = D²f[u, v] from the model's real one (bilinearity).
inline Eigen::VectorXcd B_complex(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x,
                                  const Eigen::VectorXcd& u, const Eigen::VectorXcd& v) {
  const int N = m.dim();
  Eigen::VectorXd rr(N), ii(N), ri(N), ir(N);
  const Eigen::VectorXd ur = u.real(), ui = u.imag(), vr = v.real(), vi = v.imag();
  m.second_derivative(x, p, ur, vr, rr);
  m.second_derivative(x, p, ui, vi, ii);
  m.second_derivative(x, p, ur, vi, ri);
  m.second_derivative(x, p, ui, vr, ir);
  return (rr - ii).cast<std::complex<double>>() + std::complex<double>(0, 1) * (ri + ir).cast<std::complex<double>>();
}

/// Complex trilinear form C(u, v, w) = D³f[u, v, w] (trilinearity: 8 real evaluations).
inline Eigen::VectorXcd C_complex(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x,
                                  const Eigen::VectorXcd& u, const Eigen::VectorXcd& v, const Eigen::VectorXcd& w) {
  const int N = m.dim();
  Eigen::VectorXcd out = Eigen::VectorXcd::Zero(N);
  Eigen::VectorXd t(N);
  const Eigen::VectorXd parts[3][2] = {{u.real(), u.imag()}, {v.real(), v.imag()}, {w.real(), w.imag()}};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        m.third_derivative(x, p, parts[0][a], parts[1][b], parts[2][c], t);
        const int k = a + b + c;  // factor i^k
        const std::complex<double> f = k == 0 ? 1.0 : k == 1 ? std::complex<double>(0, 1) : k == 2 ? -1.0 : std::complex<double>(0, -1);
        out += f * t.cast<std::complex<double>>();
      }
  return out;
}

/// First Lyapunov coefficient at a Hopf point (Kuznetsov, "Elements of Applied Bifurcation
/// Theory", 3rd ed., eq. 3.20 / 8.23): A q = iωq, Aᵀp = −iωp, ⟨q, q⟩ = 1, ⟨p, q⟩ = 1,
/// l1 = Re[⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iω − A)⁻¹B(q,q))⟩] / (2ω).
/// With the model's exact B and C. l1 < 0: supercritical.
inline double first_lyapunov(const HgwModel& m, const Eigen::VectorXd& p, const Eigen::VectorXd& x) {
  using cd = std::complex<double>;
  const int N = m.dim();
  Eigen::MatrixXd A(N, N);
  m.jacobian(x, p, A);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A), est(A.transpose());
  // The critical eigenvalue: Im > 0 and the largest real part (≈ 0 at a located Hopf point).
  int iq = -1;
  for (int i = 0; i < N; ++i)
    if (es.eigenvalues()[i].imag() > 0 && (iq < 0 || es.eigenvalues()[i].real() > es.eigenvalues()[iq].real())) iq = i;
  const cd lam = es.eigenvalues()[iq];
  const double om = lam.imag();
  int ip = 0;
  for (int i = 1; i < N; ++i)
    if (std::abs(est.eigenvalues()[i] - std::conj(lam)) < std::abs(est.eigenvalues()[ip] - std::conj(lam))) ip = i;
  Eigen::VectorXcd q = es.eigenvectors().col(iq);
  q /= q.norm();
  Eigen::VectorXcd pv = est.eigenvectors().col(ip);
  pv /= std::conj(pv.dot(q));
  const Eigen::VectorXcd qb = q.conjugate();
  const Eigen::MatrixXcd Ac = A.cast<cd>();
  const Eigen::VectorXcd Bqqb = B_complex(m, p, x, q, qb), Bqq = B_complex(m, p, x, q, q);
  const Eigen::VectorXcd s1 = Ac.partialPivLu().solve(Bqqb);
  const Eigen::VectorXcd s2 = (cd(0, 2 * om) * Eigen::MatrixXcd::Identity(N, N) - Ac).partialPivLu().solve(Bqq);
  const cd val = pv.dot(C_complex(m, p, x, q, q, qb)) - 2.0 * pv.dot(B_complex(m, p, x, q, s1)) +
                 pv.dot(B_complex(m, p, x, qb, s2));
  return val.real() / (2.0 * om);
}

}  // namespace hgw_test
