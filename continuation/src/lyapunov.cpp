#include "cont/lyapunov.hpp"

#include <Eigen/LU>
#include <cmath>

#include "cont/spectrum.hpp"

namespace cont {

CVec bilinear(const System& sys, const Vec& u, const Vec& params, const CVec& a, const CVec& b) {
  const int n = sys.dim();
  const Vec ar = a.real(), ai = a.imag(), br = b.real(), bi = b.imag();
  Vec t1(n), t2(n), t3(n), t4(n);
  sys.second_derivative(u, params, ar, br, t1);
  sys.second_derivative(u, params, ai, bi, t2);
  sys.second_derivative(u, params, ar, bi, t3);
  sys.second_derivative(u, params, ai, br, t4);
  CVec out(n);
  out.real() = t1 - t2;
  out.imag() = t3 + t4;
  return out;
}

CVec trilinear(const System& sys, const Vec& u, const Vec& params, const CVec& a, const CVec& b,
               const CVec& c) {
  // Expand each argument into real and imaginary parts: 8 real evaluations, each weighted by
  // the product of the chosen parts' factors (1 or i).
  const int n = sys.dim();
  const Vec parts[3][2] = {{a.real(), a.imag()}, {b.real(), b.imag()}, {c.real(), c.imag()}};
  CVec out = CVec::Zero(n);
  Vec t(n);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        if (parts[0][i].isZero(0) || parts[1][j].isZero(0) || parts[2][k].isZero(0)) continue;
        sys.third_derivative(u, params, parts[0][i], parts[1][j], parts[2][k], t);
        const int m = i + j + k;  // power of i
        const Complex w = m == 0 ? 1.0 : m == 1 ? Complex(0, 1) : m == 2 ? -1.0 : Complex(0, -1);
        out += w * t.cast<Complex>();
      }
  return out;
}

LyapunovResult first_lyapunov_coefficient(const System& sys, const Vec& u, const Vec& params,
                                          double omega, const CVec& q0) {
  const int n = sys.dim();
  LyapunovResult res;
  res.omega = omega;
  res.derivatives = sys.third_derivative_kind() == Derivative::exact &&
                            sys.second_derivative_kind() == Derivative::exact
                        ? Derivative::exact
                        : Derivative::finite_difference;
  Mat A(n, n);
  sys.jacobian(u, params, A);
  const Complex iw(0.0, omega);
  CVec q = refine_eigenvector(A, iw, q0);
  CVec p = refine_eigenvector(A.transpose(), -iw, CVec::Ones(n));
  q /= q.norm();
  const Complex pq = p.dot(q);  // Eigen's dot conjugates the first argument: p̄ᵀq
  p /= std::conj(pq);
  res.q = q;
  res.p = p;

  const CVec qb = q.conjugate();
  const CVec Bqqb = bilinear(sys, u, params, q, qb);      // real up to round-off
  const CVec Bqq = bilinear(sys, u, params, q, q);
  const CVec Cqqqb = trilinear(sys, u, params, q, q, qb);
  const CMat Ac = A.cast<Complex>();
  const CVec a = Eigen::PartialPivLU<CMat>(Ac).solve(Bqqb);
  CMat M = -Ac;
  M.diagonal().array() += 2.0 * iw;
  const CVec b = Eigen::PartialPivLU<CMat>(M).solve(Bqq);
  const Complex g = p.dot(Cqqqb) - 2.0 * p.dot(bilinear(sys, u, params, q, a)) +
                    p.dot(bilinear(sys, u, params, qb, b));
  res.l1 = g.real() / (2.0 * omega);
  return res;
}

std::string criticality(double l1, double zero_threshold) {
  if (!std::isfinite(l1)) return "unknown";
  if (std::abs(l1) <= zero_threshold) return "degenerate";
  return l1 < 0 ? "supercritical" : "subcritical";
}

}  // namespace cont
