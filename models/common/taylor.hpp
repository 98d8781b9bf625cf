// Univariate truncated Taylor arithmetic: x(t) = Σ_{k≤N} c[k] tᵏ.
//
// Evaluating f(u + t·d) with Taylor numbers gives D^k f(u)[d, ..., d] = k!·c[k] exactly (no
// truncation error): the exact 2nd and 3rd derivative forms that the first Lyapunov coefficient
// needs, without finite differences. Mixed forms follow by polarisation (see `polarise2/3`).
// The recurrences are the standard ones of automatic differentiation (Griewank & Walther,
// "Evaluating Derivatives", 2nd ed., ch. 13).
#pragma once
#include <array>
#include <cmath>

namespace models {

template <int N>
struct Taylor {
  std::array<double, N + 1> c{};  ///< Taylor coefficients: c[k] = (1/k!) dᵏx/dtᵏ at t = 0

  Taylor() = default;
  Taylor(double v) { c[0] = v; }  // NOLINT: constants promote implicitly, as in ordinary code
  static Taylor variable(double v, double dv) {
    Taylor t(v);
    if constexpr (N >= 1) t.c[1] = dv;
    return t;
  }
  double value() const { return c[0]; }
  /// D^k f[d,...,d] = k!·c[k].
  double derivative(int k) const {
    double f = 1.0;
    for (int i = 2; i <= k; ++i) f *= i;
    return f * c[k];
  }

  Taylor& operator+=(const Taylor& o) {
    for (int k = 0; k <= N; ++k) c[k] += o.c[k];
    return *this;
  }
  Taylor& operator-=(const Taylor& o) {
    for (int k = 0; k <= N; ++k) c[k] -= o.c[k];
    return *this;
  }
  Taylor& operator*=(const Taylor& o) { return *this = *this * o; }
  Taylor& operator/=(const Taylor& o) { return *this = *this / o; }

  friend Taylor operator+(Taylor a, const Taylor& b) { return a += b; }
  friend Taylor operator-(Taylor a, const Taylor& b) { return a -= b; }
  friend Taylor operator-(const Taylor& a) {
    Taylor r;
    for (int k = 0; k <= N; ++k) r.c[k] = -a.c[k];
    return r;
  }
  friend Taylor operator*(const Taylor& a, const Taylor& b) {
    Taylor r;
    for (int k = 0; k <= N; ++k)
      for (int j = 0; j <= k; ++j) r.c[k] += a.c[j] * b.c[k - j];
    return r;
  }
  friend Taylor operator/(const Taylor& a, const Taylor& b) {
    Taylor r;
    for (int k = 0; k <= N; ++k) {
      double s = a.c[k];
      for (int j = 1; j <= k; ++j) s -= b.c[j] * r.c[k - j];
      r.c[k] = s / b.c[0];
    }
    return r;
  }
  friend bool operator<(const Taylor& a, const Taylor& b) { return a.c[0] < b.c[0]; }
  friend bool operator>(const Taylor& a, const Taylor& b) { return a.c[0] > b.c[0]; }
};

namespace taylor_detail {
/// y with y' = g·x' and y(0) = y0: y_k = (1/k) Σ_{j=1..k} j x_j g_{k-j}.
template <int N>
Taylor<N> integrate(double y0, const Taylor<N>& x, const Taylor<N>& g) {
  Taylor<N> y(y0);
  for (int k = 1; k <= N; ++k) {
    double s = 0.0;
    for (int j = 1; j <= k; ++j) s += j * x.c[j] * g.c[k - j];
    y.c[k] = s / k;
  }
  return y;
}
/// sin and cos (or sinh and cosh with sign = +1) together: s' = c x', c' = sign·s x'.
template <int N>
void sincos(const Taylor<N>& x, Taylor<N>& s, Taylor<N>& c, double sign) {
  s = Taylor<N>(sign < 0 ? std::sin(x.c[0]) : std::sinh(x.c[0]));
  c = Taylor<N>(sign < 0 ? std::cos(x.c[0]) : std::cosh(x.c[0]));
  for (int k = 1; k <= N; ++k) {
    double ss = 0.0, cc = 0.0;
    for (int j = 1; j <= k; ++j) {
      ss += j * x.c[j] * c.c[k - j];
      cc += j * x.c[j] * s.c[k - j];
    }
    s.c[k] = ss / k;
    c.c[k] = sign * cc / k;
  }
}
}  // namespace taylor_detail

template <int N>
Taylor<N> exp(const Taylor<N>& x) {
  Taylor<N> y(std::exp(x.c[0]));
  for (int k = 1; k <= N; ++k) {
    double s = 0.0;
    for (int j = 1; j <= k; ++j) s += j * x.c[j] * y.c[k - j];
    y.c[k] = s / k;
  }
  return y;
}
template <int N>
Taylor<N> log(const Taylor<N>& x) {
  return taylor_detail::integrate(std::log(x.c[0]), x, Taylor<N>(1.0) / x);
}
template <int N>
Taylor<N> sqrt(const Taylor<N>& x) {
  Taylor<N> y(std::sqrt(x.c[0]));
  for (int k = 1; k <= N; ++k) {
    double s = x.c[k];
    for (int j = 1; j < k; ++j) s -= y.c[j] * y.c[k - j];
    y.c[k] = s / (2.0 * y.c[0]);
  }
  return y;
}
template <int N>
Taylor<N> sin(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, -1.0);
  return s;
}
template <int N>
Taylor<N> cos(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, -1.0);
  return c;
}
template <int N>
Taylor<N> tan(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, -1.0);
  return s / c;
}
template <int N>
Taylor<N> sinh(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, 1.0);
  return s;
}
template <int N>
Taylor<N> cosh(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, 1.0);
  return c;
}
template <int N>
Taylor<N> tanh(const Taylor<N>& x) {
  Taylor<N> s, c;
  taylor_detail::sincos(x, s, c, 1.0);
  return s / c;
}
template <int N>
Taylor<N> atan(const Taylor<N>& x) {
  return taylor_detail::integrate(std::atan(x.c[0]), x, Taylor<N>(1.0) / (Taylor<N>(1.0) + x * x));
}
template <int N>
Taylor<N> asin(const Taylor<N>& x) {
  return taylor_detail::integrate(std::asin(x.c[0]), x,
                                  Taylor<N>(1.0) / sqrt(Taylor<N>(1.0) - x * x));
}
template <int N>
Taylor<N> acos(const Taylor<N>& x) {
  return taylor_detail::integrate(std::acos(x.c[0]), x,
                                  Taylor<N>(-1.0) / sqrt(Taylor<N>(1.0) - x * x));
}
/// atan2(y, x): d atan2 = (x dy − y dx)/(x² + y²), integrated term by term.
template <int N>
Taylor<N> atan2(const Taylor<N>& y, const Taylor<N>& x) {
  // z' = [x y' − y x'] / (x² + y²). Write z' = g·1' with the "time" series t itself: integrate
  // against t (c[1] = 1) using g = (x y' − y x')/(x² + y²), where y' and x' are series derivatives.
  Taylor<N> dx, dy, t;
  for (int k = 0; k < N; ++k) {
    dx.c[k] = (k + 1) * x.c[k + 1];
    dy.c[k] = (k + 1) * y.c[k + 1];
  }
  if constexpr (N >= 1) t.c[1] = 1.0;
  const Taylor<N> g = (x * dy - y * dx) / (x * x + y * y);
  return taylor_detail::integrate(std::atan2(y.c[0], x.c[0]), t, g);
}
template <int N>
Taylor<N> abs(const Taylor<N>& x) {
  return x.c[0] < 0.0 ? -x : x;
}
/// Integer powers by repeated multiplication: exact for negative bases too.
template <int N>
Taylor<N> pow_int(Taylor<N> x, long n) {
  if (n < 0) return Taylor<N>(1.0) / pow_int(x, -n);
  Taylor<N> r(1.0);
  while (n > 0) {
    if (n & 1) r = r * x;
    x = x * x;
    n >>= 1;
  }
  return r;
}
template <int N>
Taylor<N> pow(const Taylor<N>& x, const Taylor<N>& y) {
  bool y_const = true;
  for (int k = 1; k <= N; ++k) y_const = y_const && y.c[k] == 0.0;
  if (y_const && std::floor(y.c[0]) == y.c[0] && std::abs(y.c[0]) < 1e9)
    return pow_int(x, static_cast<long>(y.c[0]));
  if (y_const && x.c[0] > 0.0) {  // x^r with constant r: y' = r x^(r-1) x'
    const double r = y.c[0];
    Taylor<N> out(std::pow(x.c[0], r));
    for (int k = 1; k <= N; ++k) {  // x·y' = r·y·x' ⇒ recurrence on coefficients
      double s = 0.0;
      for (int j = 1; j <= k; ++j) s += (r * j - (k - j)) * x.c[j] * out.c[k - j];
      out.c[k] = s / (k * x.c[0]);
    }
    return out;
  }
  return exp(y * log(x));
}
template <int N>
Taylor<N> min(const Taylor<N>& a, const Taylor<N>& b) {
  return b.c[0] < a.c[0] ? b : a;
}
template <int N>
Taylor<N> max(const Taylor<N>& a, const Taylor<N>& b) {
  return b.c[0] > a.c[0] ? b : a;
}

}  // namespace models
