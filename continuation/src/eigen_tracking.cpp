#include "cont/eigen_tracking.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cont {
namespace {
bool is_real(Complex z) { return z.imag() == 0.0; }

/// Index of the conjugate partner of values[i] (Im ≠ 0): the eigenvalue nearest conj(values[i])
/// with Im of the other sign. Eigen's real Schur form returns exact conjugates.
int conjugate_of(const CVec& values, int i) {
  int best = -1;
  double dmin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < values.size(); ++j) {
    if (j == i || values[j].imag() * values[i].imag() >= 0.0) continue;
    const double d = std::abs(values[j] - std::conj(values[i]));
    if (d < dmin) dmin = d, best = j;
  }
  return best;
}

/// True when (x, y) is a pair whose sum is real: a conjugate pair or two real eigenvalues.
bool real_sum_pair(Complex x, Complex y) {
  if (is_real(x) && is_real(y)) return true;
  if (x.imag() * y.imag() >= 0.0) return false;
  return std::abs(x - std::conj(y)) <= 1e-12 * std::max(1.0, std::abs(x));
}
}  // namespace

EigenMatch match_eigenvalues(const CVec& a, const CVec& b, double margin) {
  const int n = static_cast<int>(a.size());
  EigenMatch m;
  m.to.assign(n, -1);
  m.ambiguous.assign(n, false);
  if (b.size() != n) return m;
  struct Cand {
    double d;
    int i, j;
  };
  std::vector<Cand> all;
  all.reserve(static_cast<std::size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) all.push_back({std::abs(a[i] - b[j]), i, j});
  std::sort(all.begin(), all.end(), [](const Cand& x, const Cand& y) { return x.d < y.d; });
  std::vector<bool> used(n, false);
  int assigned = 0;
  for (const Cand& c : all) {
    if (m.to[c.i] >= 0 || used[c.j]) continue;
    m.to[c.i] = c.j;
    used[c.j] = true;
    if (++assigned == n) break;
  }
  // Ambiguous only where it matters for stability: another candidate image, nearly as close,
  // lies on the other side of the imaginary axis from the chosen one.
  for (int i = 0; i < n; ++i) {
    const Complex zi = b[m.to[i]];
    const double d = std::abs(a[i] - zi);
    for (int j = 0; j < n; ++j) {
      if (j == m.to[i]) continue;
      if ((b[j].real() > 0) == (zi.real() > 0)) continue;
      if (std::abs(a[i] - b[j]) < margin * d) {
        m.ambiguous[i] = true;
        break;
      }
    }
  }
  return m;
}

int bialternate_sign(const CVec& values, double zero) {
  int sign = 1;
  std::vector<double> reals;
  for (int i = 0; i < values.size(); ++i) {
    const Complex z = values[i];
    if (is_real(z)) {
      reals.push_back(z.real());
    } else if (z.imag() > 0.0) {  // one factor 2 Re λ per conjugate pair
      if (std::abs(z.real()) <= zero) return 0;
      if (z.real() < 0.0) sign = -sign;
    }
  }
  for (std::size_t i = 0; i < reals.size(); ++i)
    for (std::size_t j = i + 1; j < reals.size(); ++j) {
      const double s = reals[i] + reals[j];
      if (std::abs(s) <= zero) return 0;
      if (s < 0.0) sign = -sign;
    }
  return sign;
}

std::vector<PairCrossing> pair_crossings(const CVec& v0, const CVec& v1, const EigenMatch& m,
                                         double threshold) {
  std::vector<PairCrossing> out;
  const int n = static_cast<int>(v0.size());
  if (v1.size() != n || static_cast<int>(m.to.size()) != n) return out;
  auto consider = [&](int a, int b) {
    const int ja = m.to[a], jb = m.to[b];
    if (ja < 0 || jb < 0 || !real_sum_pair(v1[ja], v1[jb])) return;  // no longer a pair
    PairCrossing c;
    c.a0 = a, c.b0 = b;
    c.za = v0[a], c.zb = v0[b];
    c.sum0 = 0.5 * (v0[a] + v0[b]).real();
    c.sum1 = 0.5 * (v1[ja] + v1[jb]).real();
    if ((c.sum0 > threshold) == (c.sum1 > threshold)) return;
    c.ambiguous = m.ambiguous[a] || m.ambiguous[b];
    c.saddle_throughout = is_real(v0[a]) && is_real(v0[b]) && is_real(v1[ja]) &&
                          is_real(v1[jb]) && v0[a].real() * v0[b].real() < 0.0 &&
                          v1[ja].real() * v1[jb].real() < 0.0;
    out.push_back(c);
  };
  for (int a = 0; a < n; ++a) {
    if (is_real(v0[a])) {
      for (int b = a + 1; b < n; ++b)
        if (is_real(v0[b])) consider(a, b);
    } else if (v0[a].imag() > 0.0) {
      const int b = conjugate_of(v0, a);
      if (b >= 0) consider(a, b);
    }
  }
  return out;
}

double PairTracker::operator()(const CVec& values) {
  const int n = static_cast<int>(values.size());
  double best = std::numeric_limits<double>::infinity();
  int bi = -1, bj = -1;
  auto cost = [&](int i, int j) {
    return std::min(std::abs(values[i] - za_) + std::abs(values[j] - zb_),
                    std::abs(values[i] - zb_) + std::abs(values[j] - za_));
  };
  for (int i = 0; i < n; ++i) {
    if (values[i].imag() > 0.0) {
      const int j = conjugate_of(values, i);
      if (j >= 0 && cost(i, j) < best) best = cost(i, j), bi = i, bj = j;
    }
  }
  // Real–real pairs: only the few real eigenvalues nearest each tracked member can win.
  std::vector<int> reals;
  for (int i = 0; i < n; ++i)
    if (is_real(values[i])) reals.push_back(i);
  auto nearest = [&](Complex z) {
    std::vector<int> r = reals;
    const std::size_t k = std::min<std::size_t>(3, r.size());
    std::partial_sort(r.begin(), r.begin() + k, r.end(), [&](int x, int y) {
      return std::abs(values[x] - z) < std::abs(values[y] - z);
    });
    r.resize(k);
    return r;
  };
  const std::vector<int> na = nearest(za_), nb = nearest(zb_);
  for (int i : na)
    for (int j : nb)
      if (i != j && cost(i, j) < best) best = cost(i, j), bi = i, bj = j;
  if (bi < 0) return std::nan("");
  const bool keep_order = std::abs(values[bi] - za_) + std::abs(values[bj] - zb_) <=
                          std::abs(values[bi] - zb_) + std::abs(values[bj] - za_);
  za_ = keep_order ? values[bi] : values[bj];
  zb_ = keep_order ? values[bj] : values[bi];
  index_ = values[bi].imag() >= values[bj].imag() ? bi : bj;
  return 0.5 * (values[bi] + values[bj]).real();
}

bool extremum_near_axis(double s_prev, double v_prev, double v0, double h, double v1) {
  if (!(s_prev < 0.0 && h > 0.0)) return false;
  const double d01 = (v1 - v0) / h;
  const double dp0 = (v0 - v_prev) / (0.0 - s_prev);
  const double c2 = (d01 - dp0) / (h - s_prev);
  if (!(std::abs(c2) > 0.0) || !std::isfinite(c2)) return false;
  // q(x) = v0 + d01·x + c2·x·(x − h): the quadratic through the three points.
  const double x = 0.5 * h - d01 / (2.0 * c2);
  if (!(x > 0.0 && x < h)) return false;
  const double v = v0 + d01 * x + c2 * x * (x - h);
  const double side = v0 > 0 ? 1.0 : -1.0;
  const double v_near = side * v0 < side * v1 ? v0 : v1;
  if (side * v <= 0.0) return true;          // the model crosses the axis inside the step
  if (side * (v - v_near) >= 0.0) return false;  // the extremum turns away from the axis
  return std::abs(v) < std::abs(v - v_near);
}

double eigenvalue_real_slope(const Mat& A, const Mat& dA, Complex lambda) {
  const int n = static_cast<int>(A.rows());
  // Shifted slightly off λ so the factorisation is not exactly singular; two inverse iterations
  // from a generic start give both eigenvectors of a simple eigenvalue to working accuracy.
  const double shift = 1e-10 * std::max(1.0, std::abs(lambda));
  CMat M = A.cast<Complex>();
  M.diagonal().array() -= lambda + Complex(shift, shift);
  Eigen::PartialPivLU<CMat> lu(M);
  CVec q = CVec::Ones(n), p = CVec::Ones(n);
  for (int k = 0; k < n; ++k) q[k] = Complex(1.0 + 0.1 * k, 0.3), p[k] = Complex(1.0 - 0.05 * k, -0.2);
  for (int it = 0; it < 2; ++it) {
    q = lu.solve(q).normalized();
    p = lu.adjoint().solve(p).normalized();
  }
  const Complex pq = p.dot(q);  // p*q
  if (!(std::abs(pq) > 0.0)) return std::nan("");
  const Complex num = p.dot(dA.cast<Complex>() * q);
  return (num / pq).real();
}

namespace {
double hermite(double x, double v0, double d0, double h, double v1, double d1) {
  const double x2 = x * x, x3 = x2 * x;
  return (2 * x3 - 3 * x2 + 1) * v0 + (x3 - 2 * x2 + x) * h * d0 + (-2 * x3 + 3 * x2) * v1 +
         (x3 - x2) * h * d1;
}
constexpr int kCubicSamples = 64;  ///< samples of the cubic on [0, h]: finer than its 2 extrema
}  // namespace

bool cubic_near_axis(double v0, double d0, double h, double v1, double d1) {
  if (!(h > 0.0) || !std::isfinite(d0) || !std::isfinite(d1)) return false;
  if ((v0 > 0) != (v1 > 0)) {  // one crossing at least: does the model cross three times?
    int changes = 0;
    double last = v0;
    for (int k = 1; k <= kCubicSamples; ++k) {
      const double v = hermite(static_cast<double>(k) / kCubicSamples, v0, d0, h, v1, d1);
      if ((v > 0) != (last > 0)) ++changes;
      last = v;
    }
    return changes > 1;
  }
  const double side = v0 > 0 ? 1.0 : -1.0;
  const double v_near = side * v0 < side * v1 ? v0 : v1;
  // Hermite basis on x = s/h ∈ [0, 1]; the interior extremum closest to the axis.
  double closest = side * v_near;
  for (int k = 1; k < kCubicSamples; ++k)
    closest = std::min(closest, side * hermite(static_cast<double>(k) / kCubicSamples, v0, d0, h, v1, d1));
  if (closest <= 0.0) return true;                  // the model crosses the axis inside
  if (closest >= side * v_near) return false;      // it never comes nearer than the ends
  return closest < side * v_near - closest;         // nearer than its own excursion
}

}  // namespace cont
