#include "cont/po/collocation.hpp"

#include <cmath>
#include <stdexcept>

namespace cont::po {
namespace {
/// Gauss–Legendre nodes and weights on [0, 1] by Newton on P_m (Golub–Welsch would do too).
void gauss_legendre(int m, Vec& z, Vec& w) {
  z.resize(m);
  w.resize(m);
  for (int i = 0; i < m; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (m + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (m == 1) p0 = 1.0, p1 = x;
      dp = m * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    z[m - 1 - i] = 0.5 * (x + 1.0);
    w[m - 1 - i] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2/((1−x²)P'²) scaled by ½ for [0, 1]
  }
}
}  // namespace

CollocationScheme::CollocationScheme(int m_) : m(m_) {
  if (m < 1 || m > 7) throw std::invalid_argument("collocation: ncol must lie in [1, 7]");
  gauss_legendre(m, z, w);
  L.resize(m, m + 1);
  D.resize(m, m + 1);
  for (int i = 0; i < m; ++i) {
    L.row(i) = basis(z[i]).transpose();
    D.row(i) = basis_derivative(z[i]).transpose();
  }
}

Vec CollocationScheme::basis(double s) const {
  Vec l(m + 1);
  for (int k = 0; k <= m; ++k) {
    double v = 1.0;
    for (int j = 0; j <= m; ++j)
      if (j != k) v *= (s - double(j) / m) / (double(k - j) / m);
    l[k] = v;
  }
  return l;
}

Vec CollocationScheme::basis_derivative(double s) const {
  Vec d = Vec::Zero(m + 1);
  for (int k = 0; k <= m; ++k) {
    const double denom_k = [&] {
      double v = 1.0;
      for (int j = 0; j <= m; ++j)
        if (j != k) v *= double(k - j) / m;
      return v;
    }();
    for (int r = 0; r <= m; ++r) {  // product rule: drop factor r
      if (r == k) continue;
      double v = 1.0;
      for (int j = 0; j <= m; ++j)
        if (j != k && j != r) v *= (s - double(j) / m);
      d[k] += v;
    }
    d[k] /= denom_k;
  }
  return d;
}

Vec Orbit::flatten() const {
  Vec y(size());
  y.head(n() * nodes()) = Eigen::Map<const Vec>(U.data(), n() * nodes());
  y[size() - 2] = T;
  y[size() - 1] = p;
  return y;
}

void Orbit::unflatten(const Vec& y) {
  U = Eigen::Map<const Mat>(y.data(), n(), nodes());
  T = y[size() - 2];
  p = y[size() - 1];
}

Vec uniform_mesh(int N) { return Vec::LinSpaced(N + 1, 0.0, 1.0); }

Vec evaluate(const Orbit& o, const CollocationScheme& cs, double t) {
  t -= std::floor(t);
  const int N = o.intervals();
  int j = 0;
  while (j < N - 1 && t > o.mesh[j + 1]) ++j;
  const double s = (t - o.mesh[j]) / o.h(j);
  const Vec l = cs.basis(s);
  return o.U.middleCols(j * o.m, o.m + 1) * l;
}

Mat at_gauss_points(const Orbit& o, const CollocationScheme& cs) {
  const int N = o.intervals(), m = o.m;
  Mat X(o.n(), N * m);
  for (int j = 0; j < N; ++j) X.middleCols(j * m, m) = o.U.middleCols(j * m, m + 1) * cs.L.transpose();
  return X;
}

Mat derivative_at_gauss_points(const Orbit& o, const CollocationScheme& cs) {
  const int N = o.intervals(), m = o.m;
  Mat X(o.n(), N * m);
  for (int j = 0; j < N; ++j)
    X.middleCols(j * m, m) = o.U.middleCols(j * m, m + 1) * cs.D.transpose() / o.h(j);
  return X;
}

Mat integral_weights(const Orbit& o, const CollocationScheme& cs, const Mat& v) {
  const int N = o.intervals(), m = o.m;
  Mat W = Mat::Zero(o.n(), o.nodes());
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < m; ++i) {
      const double wi = cs.w[i] * o.h(j);
      for (int k = 0; k <= m; ++k) W.col(j * m + k) += wi * cs.L(i, k) * v.col(j * m + i);
    }
  return W;
}

double inner(const Orbit& a, const Orbit& b, const CollocationScheme& cs) {
  const Mat W = integral_weights(a, cs, at_gauss_points(b, cs));
  return (W.array() * a.U.array()).sum();
}

Orbit remesh(const Orbit& o, const CollocationScheme& cs, const Vec& new_mesh) {
  Orbit r = o;
  r.mesh = new_mesh;
  const int N = static_cast<int>(new_mesh.size()) - 1, m = o.m;
  r.U.resize(o.n(), N * m + 1);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < m; ++k)
      r.U.col(j * m + k) = evaluate(o, cs, new_mesh[j] + (double(k) / m) * (new_mesh[j + 1] - new_mesh[j]));
  r.U.col(N * m) = o.U.col(o.nodes() - 1);
  return r;
}

Mat sample(const Orbit& o, const CollocationScheme& cs, int per_interval, Vec* times) {
  const int N = o.intervals();
  Mat S(o.n(), N * per_interval + 1);
  if (times) times->resize(N * per_interval + 1);
  std::vector<Vec> bases(per_interval);
  for (int q = 0; q < per_interval; ++q) bases[q] = cs.basis(double(q) / per_interval);
  for (int j = 0; j < N; ++j)
    for (int q = 0; q < per_interval; ++q) {
      S.col(j * per_interval + q) = o.U.middleCols(j * o.m, o.m + 1) * bases[q];
      if (times) (*times)[j * per_interval + q] = o.mesh[j] + o.h(j) * q / per_interval;
    }
  S.col(N * per_interval) = o.U.col(o.nodes() - 1);
  if (times) (*times)[N * per_interval] = 1.0;
  return S;
}

}  // namespace cont::po
