#include "cont/po/periodic_schur.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>

namespace cont::po {

namespace {

template <class S>
S conj_of(S x) {
  if constexpr (std::is_same_v<S, double>) return x;
  else return std::conj(x);
}

/// A plane rotation G = [c s; −conj(s) c] (c real, G unitary).
template <class S>
struct Rotation {
  double c = 1.0;
  S s = S(0);
};

/// The rotation with G·[x; y] = [r; 0].
template <class S>
Rotation<S> zeroing(S x, S y) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ay == 0.0) return {1.0, S(0)};
  if (ax == 0.0) return {0.0, S(1)};
  const double r = std::hypot(ax, ay);
  return {ax / r, (x / ax) * conj_of(y) / r};
}

/// Rows i, i+1 of m, columns c0 … c1: [x; y] ← G [x; y].
template <class S, class M>
void rotate_rows(M& m, int i, const Rotation<S>& g, int c0, int c1) {
  for (int k = c0; k <= c1; ++k) {
    const S x = m(i, k), y = m(i + 1, k);
    m(i, k) = g.c * x + g.s * y;
    m(i + 1, k) = -conj_of(g.s) * x + g.c * y;
  }
}

/// Columns i, i+1 of m, rows r0 … r1: [p q] ← [p q]·W with W = [c s; −conj(s) c].
template <class S, class M>
void rotate_cols(M& m, int i, const Rotation<S>& w, int r0, int r1) {
  for (int k = r0; k <= r1; ++k) {
    const S p = m(k, i), q = m(k, i + 1);
    m(k, i) = w.c * p - conj_of(w.s) * q;
    m(k, i + 1) = w.s * p + w.c * q;
  }
}

/// The column rotation that zeroes p in the row [p q] (keeps q's column).
template <class S>
Rotation<S> zeroing_left(S p, S q) {
  return zeroing(q, p);
}

/// The chain E_j u_{j+1} = A_j u_j (u_K ≡ u_0). Row rotations of pair j transform equation j;
/// column rotations of variable j act on A_j and on E_{j−1} (E_{K−1} for j = 0).
template <class S>
struct Chain {
  using M = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  std::vector<M> A, E;

  int K() const { return static_cast<int>(A.size()); }
  int n() const { return static_cast<int>(A[0].rows()); }

  /// A row rotation g of rows (i, i+1), already applied to A_0, is applied to E_0; the fill it
  /// makes below the diagonal of E_0 is removed by a rotation of variable 1, whose fill in A_1 by a
  /// row rotation of pair 1, and so on round the chain, until the rotation of variable 0 (= K)
  /// lands on the columns of A_0 (rows lo … a0_last). Triangular factors stay triangular; all work
  /// is confined to rows and columns lo … hi.
  void propagate(int i, const Rotation<S>& g, int lo, int hi, int a0_last) {
    rotate_rows(E[0], i, g, i, hi);
    for (int j = 1; j <= K(); ++j) {
      M& prev = E[j - 1];
      const Rotation<S> w = zeroing_left(prev(i + 1, i), prev(i + 1, i + 1));
      rotate_cols(prev, i, w, lo, i + 1);
      prev(i + 1, i) = S(0);
      if (j == K()) {
        rotate_cols(A[0], i, w, lo, a0_last);
        return;
      }
      M& a = A[j];
      rotate_cols(a, i, w, lo, i + 1);
      const Rotation<S> q = zeroing(a(i, i), a(i + 1, i));
      rotate_rows(a, i, q, i, hi);
      a(i + 1, i) = S(0);
      rotate_rows(E[j], i, q, i, hi);
    }
  }
};

/// Upper triangular E_j (all j) and A_j (j ≥ 1), upper Hessenberg A_0, by orthogonal
/// transformations (QR of E_j, RQ of A_j, then rotations for A_0 chased round the chain).
void hessenberg_triangular(Chain<double>& ch) {
  const int K = ch.K(), n = ch.n();
  for (int j = K - 1; j >= 0; --j) {
    Eigen::HouseholderQR<Mat> qr(ch.E[j]);
    ch.A[j].applyOnTheLeft(qr.householderQ().transpose());
    ch.E[j] = qr.matrixQR().triangularView<Eigen::Upper>();
    if (j == 0) break;
    // RQ of A_j from the QR of A_jᵀ with the columns reversed: A_jᵀJ = Q₁R₁ gives A_j·(Q₁J) =
    // J R₁ᵀ J, upper triangular.
    Eigen::HouseholderQR<Mat> rq(Mat(ch.A[j].transpose().rowwise().reverse()));
    const Mat Z = Mat(rq.householderQ()).rowwise().reverse();
    ch.A[j] = (ch.A[j] * Z).triangularView<Eigen::Upper>();
    ch.E[j - 1] = ch.E[j - 1] * Z;
  }
  for (int c = 0; c + 2 < n; ++c)
    for (int r = n - 1; r >= c + 2; --r) {
      const Rotation<double> g = zeroing(ch.A[0](r - 1, c), ch.A[0](r, c));
      rotate_rows(ch.A[0], r - 1, g, 0, n - 1);
      ch.A[0](r, c) = 0.0;
      ch.propagate(r - 1, g, 0, n - 1, n - 1);
    }
}

/// log|z| and z/|z| of a product, accumulated without over- or underflow.
struct LogProduct {
  double log_abs = 0.0;
  Complex phase{1.0, 0.0};
  void times(Complex z) {
    const double a = std::abs(z);
    log_abs += std::log(a);
    if (a > 0.0) phase *= z / a;
  }
  void divided_by(Complex z) {
    const double a = std::abs(z);
    log_abs -= std::log(a);
    if (a > 0.0) phase *= std::conj(z) / a;
  }
  Complex value() const { return std::exp(log_abs) * phase; }
};

using CChain = Chain<Complex>;
using C2 = Eigen::Matrix2cd;

/// Diagonal entry i of U = E_{K−1}⁻¹A_{K−1} ⋯ A_1 E_0⁻¹ (the product without A_0).
LogProduct diagonal_without_a0(const CChain& ch, int i) {
  LogProduct u;
  for (int j = 0; j < ch.K(); ++j) {
    if (j > 0) u.times(ch.A[j](i, i));
    u.divided_by(ch.E[j](i, i));
  }
  return u;
}

/// The trailing 2×2 block (rows and columns hi−1, hi) of the product Π = U·A_0 as scale·X with
/// ‖X‖ = 1: with triangular U it is the product of the factors' trailing blocks.
C2 trailing_block(const CChain& ch, int hi, double& log_scale) {
  C2 X = ch.A[0].block<2, 2>(hi - 1, hi - 1);
  log_scale = 0.0;
  auto normalise = [&]() {
    const double s = X.cwiseAbs().maxCoeff();
    if (s > 0.0 && std::isfinite(s)) X /= s, log_scale += std::log(s);
  };
  normalise();
  for (int j = 0; j < ch.K(); ++j) {
    const C2 e = ch.E[j].block<2, 2>(hi - 1, hi - 1);
    X = e.triangularView<Eigen::Upper>().solve(X);
    normalise();
    if (j + 1 < ch.K()) {
      X = ch.A[j + 1].block<2, 2>(hi - 1, hi - 1).triangularView<Eigen::Upper>() * X;
      normalise();
    }
  }
  return X;
}

/// Eigenvalue of the 2×2 block X nearer X(1,1) (Wilkinson's shift).
Complex wilkinson(const C2& X) {
  const Complex half_tr = 0.5 * (X(0, 0) + X(1, 1));
  const Complex disc = std::sqrt(half_tr * half_tr - (X(0, 0) * X(1, 1) - X(0, 1) * X(1, 0)));
  const Complex l1 = half_tr + disc, l2 = half_tr - disc;
  return std::abs(l1 - X(1, 1)) < std::abs(l2 - X(1, 1)) ? l1 : l2;
}

/// One implicit single-shift periodic QZ sweep on the active window lo … hi (hi > lo).
void qz_sweep(CChain& ch, int lo, int hi, bool exceptional) {
  double log_scale = 0.0;
  const C2 X = trailing_block(ch, hi, log_scale);
  // Exceptional shift: off the current one by the size of the last subdiagonal entry.
  const Complex shift_unit = exceptional ? X(1, 1) + 0.75 * std::abs(X(1, 0)) : wilkinson(X);
  // The first column of Π' − σI, Π' = A_0·U, is U(lo,lo)·(A_0 e_lo) − σ e_lo: scaled by
  // 1/U(lo,lo) so that no product of the chain's sizes is formed.
  const LogProduct u = diagonal_without_a0(ch, lo);
  const Complex tau = std::exp(log_scale - u.log_abs) * shift_unit * std::conj(u.phase);
  auto& A0 = ch.A[0];
  Rotation<Complex> g = zeroing(A0(lo, lo) - tau, A0(lo + 1, lo));
  rotate_rows(A0, lo, g, lo, hi);
  ch.propagate(lo, g, lo, hi, std::min(lo + 2, hi));
  for (int k = lo + 1; k < hi; ++k) {  // chase the bulge A_0(k+1, k−1) down
    g = zeroing(A0(k, k - 1), A0(k + 1, k - 1));
    rotate_rows(A0, k, g, k - 1, hi);
    A0(k + 1, k - 1) = Complex(0.0);
    ch.propagate(k, g, lo, hi, std::min(k + 2, hi));
  }
}

/// Conjugate pairs made exactly conjugate and real eigenvalues exactly real: the pairing of least
/// total mismatch |μ_i − conj μ_j| found greedily (μ_i with itself: 2|Im μ_i|, a real one).
CVec restore_real_structure(const CVec& mu) {
  const int n = static_cast<int>(mu.size());
  struct Pair {
    double d;
    int i, j;
  };
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) pairs.push_back({std::abs(mu[i] - std::conj(mu[j])), i, j});
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> done(n, false);
  CVec out = mu;
  for (const Pair& p : pairs) {
    if (done[p.i] || done[p.j]) continue;
    done[p.i] = done[p.j] = true;
    if (p.i == p.j) {
      out[p.i] = Complex(mu[p.i].real(), 0.0);
    } else {
      const Complex m = 0.5 * (mu[p.i] + std::conj(mu[p.j]));
      out[p.i] = m;
      out[p.j] = std::conj(m);
    }
  }
  return out;
}

}  // namespace

PeriodicEigenvalues periodic_eigenvalues(std::vector<Mat> A, std::vector<Mat> E,
                                         const PeriodicSchurSettings& s) {
  PeriodicEigenvalues res;
  const int K = static_cast<int>(A.size());
  if (K == 0 || static_cast<int>(E.size()) != K) return res;
  const int n = static_cast<int>(A[0].rows());
  if (n == 0) return res;
  for (int j = 0; j < K; ++j)
    if (!A[j].allFinite() || !E[j].allFinite()) return res;
  if (n == 1) {
    LogProduct mu;
    for (int j = 0; j < K; ++j) mu.times(A[j](0, 0)), mu.divided_by(E[j](0, 0));
    res.values = CVec::Constant(1, Complex(mu.value().real(), 0.0));
    res.ok = std::isfinite(res.values[0].real());
    return res;
  }
  Chain<double> real{std::move(A), std::move(E)};
  hessenberg_triangular(real);
  CChain ch;
  for (int j = 0; j < K; ++j) {
    ch.A.push_back(real.A[j].cast<Complex>());
    ch.E.push_back(real.E[j].cast<Complex>());
  }
  auto& A0 = ch.A[0];
  int hi = n - 1, since_deflation = 0, sweeps = 0;
  const int max_sweeps = s.sweeps_per_eigenvalue * n;
  while (hi > 0) {
    int lo = hi;
    for (; lo > 0; --lo) {
      const double nbr = std::abs(A0(lo, lo)) + std::abs(A0(lo - 1, lo - 1));
      if (std::abs(A0(lo, lo - 1)) <= s.deflation * nbr) {
        A0(lo, lo - 1) = Complex(0.0);
        break;
      }
    }
    if (lo == hi) {
      --hi;
      since_deflation = 0;
      continue;
    }
    if (++sweeps > max_sweeps) return res;
    ++since_deflation;
    qz_sweep(ch, lo, hi, since_deflation % s.exceptional_every == 0);
  }
  CVec mu(n);
  for (int i = 0; i < n; ++i) {
    LogProduct p = diagonal_without_a0(ch, i);
    p.times(A0(i, i));
    mu[i] = p.value();
    if (!std::isfinite(mu[i].real()) || !std::isfinite(mu[i].imag())) return res;
  }
  res.values = restore_real_structure(mu);
  res.ok = true;
  return res;
}

}  // namespace cont::po
