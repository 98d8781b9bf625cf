#include "cont/spectrum.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <numeric>

namespace cont {

Spectrum compute_spectrum(const Mat& A, bool with_vectors) {
  Spectrum s;
  const int n = static_cast<int>(A.rows());
  if (n == 0) return s;
  Eigen::EigenSolver<Mat> es(A, with_vectors);
  const CVec& ev = es.eigenvalues();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Decreasing real part; ties (conjugate pairs) with positive imaginary part first.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (ev[a].real() != ev[b].real()) return ev[a].real() > ev[b].real();
    return ev[a].imag() > ev[b].imag();
  });
  s.values.resize(n);
  for (int i = 0; i < n; ++i) s.values[i] = ev[order[i]];
  if (with_vectors) {
    const CMat V = es.eigenvectors();
    s.vectors.resize(n, n);
    for (int i = 0; i < n; ++i) s.vectors.col(i) = V.col(order[i]);
  }
  s.scale = std::max(1.0, s.values.cwiseAbs().maxCoeff());
  s.norm = A.norm();
  return s;
}

int count_unstable(const Spectrum& s, double tol) {
  int k = 0;
  for (const Complex& z : s.values) k += z.real() > tol * s.scale;
  return k;
}

double eigenvalue_condition(const Mat& A, Complex lambda, const CVec& q) {
  const Mat At = A.transpose();
  // For real A the left eigenvector p (p*A = λp*) satisfies Aᵀp̄ = λp̄: p̄ is a right
  // eigenvector of Aᵀ for the same λ, and p*q = p̄ᵀq.
  const CVec pbar = refine_eigenvector(At, lambda, CVec::Ones(A.rows()));
  const Complex pq = pbar.transpose() * q;  // p*q with p = conj(pbar)
  const double denom = std::abs(pq);
  if (!(denom > 0.0)) return std::numeric_limits<double>::infinity();
  return pbar.norm() * q.norm() / denom;
}

CVec refine_eigenvector(const Mat& A, Complex lambda, const CVec& start) {
  const int n = static_cast<int>(A.rows());
  // Shift slightly off λ so the factorisation is not exactly singular; two or three inverse
  // iterations then converge to machine precision for a simple eigenvalue.
  const double shift = 1e-10 * std::max(1.0, std::abs(lambda));
  CMat M = A.cast<Complex>();
  M.diagonal().array() -= lambda + Complex(shift, shift);
  Eigen::PartialPivLU<CMat> lu(M);
  CVec q = start.size() == n ? start : CVec::Ones(n);
  q.normalize();
  for (int it = 0; it < 3; ++it) {
    q = lu.solve(q);
    q.normalize();
  }
  return q;
}

}  // namespace cont
