// Forward-mode automatic differentiation with K tangent directions at once ("vector mode").
//
// A Dual<K> carries a value and K directional derivatives; evaluating f on x + Σ_j ε_j e_j gives
// f and the K columns J e_j in one pass. HgwModel::jacobian seeds K = 12 columns per pass (one
// pass for the 12 states of 2+2+2 modes, two for 3+3+3 and 4+4+4).
// Only the operations the HGW right-hand side needs are provided (+ − × ÷, sqrt, atan2).
#pragma once
#include <array>
#include <cmath>

namespace models::hgw {

template <int K>
struct Dual {
  double v = 0.0;              ///< value
  std::array<double, K> d{};   ///< ∂v/∂(seed j), j = 0..K−1

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly

  Dual& operator+=(const Dual& o) {
    v += o.v;
    for (int k = 0; k < K; ++k) d[k] += o.d[k];
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    for (int k = 0; k < K; ++k) d[k] -= o.d[k];
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    for (int k = 0; k < K; ++k) d[k] = d[k] * o.v + v * o.d[k];
    v *= o.v;
    return *this;
  }
  Dual& operator*=(double s) {
    v *= s;
    for (int k = 0; k < K; ++k) d[k] *= s;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.v;
    v *= inv;
    for (int k = 0; k < K; ++k) d[k] = (d[k] - v * o.d[k]) * inv;
    return *this;
  }

  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator+(Dual a, double b) { a.v += b; return a; }
  friend Dual operator+(double a, Dual b) { b.v += a; return b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator-(Dual a, double b) { a.v -= b; return a; }
  friend Dual operator-(double a, const Dual& b) { Dual r = -b; r.v += a; return r; }
  friend Dual operator-(const Dual& a) {
    Dual r;
    r.v = -a.v;
    for (int k = 0; k < K; ++k) r.d[k] = -a.d[k];
    return r;
  }
  friend Dual operator*(Dual a, const Dual& b) { return a *= b; }
  friend Dual operator*(Dual a, double s) { return a *= s; }
  friend Dual operator*(double s, Dual a) { return a *= s; }
  friend Dual operator/(Dual a, const Dual& b) { return a /= b; }
  friend Dual operator/(Dual a, double s) { return a *= (1.0 / s); }
  friend Dual operator/(double s, const Dual& b) { return Dual(s) /= b; }
  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }

  /// sqrt: d√x = dx / (2√x).
  friend Dual sqrt(const Dual& x) {
    Dual r;
    r.v = std::sqrt(x.v);
    const double s = 0.5 / r.v;
    for (int k = 0; k < K; ++k) r.d[k] = x.d[k] * s;
    return r;
  }
  /// atan2(y, x): d = (x dy − y dx)/(x² + y²).
  friend Dual atan2(const Dual& y, const Dual& x) {
    Dual r;
    r.v = std::atan2(y.v, x.v);
    const double inv = 1.0 / (x.v * x.v + y.v * y.v);
    for (int k = 0; k < K; ++k) r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) * inv;
    return r;
  }
};

}  // namespace models::hgw
