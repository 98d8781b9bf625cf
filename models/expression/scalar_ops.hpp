// The meaning of every Op on one scalar type: double (values) or models::Taylor<N> (derivative
// forms). Shared by constant folding (graph.cpp) and the tape evaluator (tape.cpp), so a folded
// constant and a run-time value are computed by the same code.
#pragma once
#include <cmath>
#include <limits>
#include <type_traits>

#include "models/common/taylor.hpp"
#include "models/expression/graph.hpp"

namespace models::expr_detail {

/// The value (order-0 coefficient) of a scalar: what branches (abs, min, sign) look at.
template <class T>
inline double value_of(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return x;
  } else {
    return x.c[0];
  }
}

/// x^n by repeated squaring (exact for negative x; same algorithm as Taylor's pow_int).
template <class T>
inline T ipow(T x, int n) {
  if (n < 0) return T(1.0) / ipow(x, -n);
  if (n == 2) return x * x;  // the common case, one multiplication
  T r(1.0);
  while (n > 0) {
    if (n & 1) r = r * x;
    n >>= 1;
    if (n > 0) x = x * x;
  }
  return r;
}

template <class T>
inline T apply_unary(Op op, const T& a) {
  // Block-scope using-declarations: double finds std::, Taylor finds models:: through ADL.
  using std::abs, std::acos, std::asin, std::atan, std::cos, std::cosh, std::exp, std::log,
      std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  switch (op) {
    case Op::Neg: return -a;
    case Op::Exp: return exp(a);
    case Op::Log: return log(a);
    case Op::Sqrt: return sqrt(a);
    case Op::Sin: return sin(a);
    case Op::Cos: return cos(a);
    case Op::Tan: return tan(a);
    case Op::Asin: return asin(a);
    case Op::Acos: return acos(a);
    case Op::Atan: return atan(a);
    case Op::Sinh: return sinh(a);
    case Op::Cosh: return cosh(a);
    case Op::Tanh: return tanh(a);
    case Op::Abs: return abs(a);
    case Op::Sign: {
      const double v = value_of(a);
      return T(v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0));  // locally constant: derivative 0
    }
    case Op::Step: return T(value_of(a) >= 0.0 ? 1.0 : 0.0);
    default: return T(std::nan(""));
  }
}

/// True when the series x is a constant (all derivative coefficients exactly 0).
template <int N>
inline bool is_constant_series(const Taylor<N>& x) {
  for (int k = 1; k <= N; ++k)
    if (x.c[k] != 0.0) return false;
  return true;
}

/// x^r for a series with x(0) = 0 and a constant, non-integer r > 0 (models::pow would take
/// exp(r·log x) and return NaN in every coefficient). With x = a_m·t^m·v(t), v(0) = 1, the
/// first nonzero coefficient a_m: x^r = a_m^r·t^s·v^r, s = m·r. Coefficients below order s are
/// 0; above a non-integer s the derivative is infinite (sign of s(s-1)...(s-k+1)); for an
/// integer s they are those of v^r shifted by s, as far as the known coefficients of x reach,
/// NaN beyond. a_m < 0 (x < 0 for t > 0, where x^r is undefined): 0 below order s (the limit
/// from the defined side, as the symbolic Jacobian r·x^(r-1) has it), NaN from s on; x ≡ 0: 0.
template <int N>
Taylor<N> pow_zero_base(const Taylor<N>& x, double r) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  int m = 1;
  while (m <= N && x.c[m] == 0.0) ++m;
  Taylor<N> out(0.0);
  if (m > N) return out;  // the base does not move along this direction
  const double s = m * r;
  if (x.c[m] < 0.0) {  // x^r undefined past the boundary: below order s the one-sided limit 0
    for (int k = 1; k <= N; ++k) out.c[k] = k < s ? 0.0 : nan;
    return out;
  }
  if (std::floor(s) != s) {
    double falling = 1.0;  // s(s-1)...(s-k+1), never 0 for a non-integer s
    for (int k = 1; k <= N; ++k) {
      falling *= s - (k - 1);
      if (k > s) out.c[k] = std::copysign(inf, falling);
    }
    return out;
  }
  Taylor<N> v(1.0);  // x/(a_m t^m), known up to order N - m
  for (int j = 1; j <= N - m; ++j) v.c[j] = x.c[m + j] / x.c[m];
  const Taylor<N> w = pow(v, Taylor<N>(r));  // v(0) = 1 > 0: models::pow's recurrence
  const double scale = std::pow(x.c[m], r);
  const int shift = static_cast<int>(s);
  for (int k = shift; k <= N; ++k) out.c[k] = k - shift <= N - m ? scale * w.c[k - shift] : nan;
  return out;
}

/// a^b on doubles and series: for series, the zero base with a constant exponent is
/// pow_zero_base's (the common x^q of a Hill function at x = 0).
template <class T>
inline T power(const T& a, const T& b) {
  using std::pow;
  if constexpr (!std::is_same_v<T, double>) {
    const double r = b.c[0];
    if (a.c[0] == 0.0 && is_constant_series(b) && r > 0.0 && std::floor(r) != r) return pow_zero_base(a, r);
  }
  return pow(a, b);
}

template <class T>
inline T apply_binary(Op op, const T& a, const T& b) {
  using std::atan2, std::log;
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return power(a, b);
    // a^b·log a, with its limit 0 at a = 0 for b > 0 (on series: the value only; the
    // derivative coefficients there are NaN, as from log).
    case Op::PowLog: {
      T r = power(a, b) * log(a);
      if (value_of(a) == 0.0 && value_of(b) > 0.0) {
        if constexpr (std::is_same_v<T, double>) {
          r = 0.0;
        } else {
          r.c[0] = 0.0;
        }
      }
      return r;
    }
    // b·a^(b-1), 0 at b = 0: the derivative of a^0 ≡ 1 (0·0^(-1) would be NaN at a = 0).
    case Op::PowDeriv: {
      if constexpr (std::is_same_v<T, double>) {
        if (b == 0.0) return 0.0;
      }
      return b * power(a, b - T(1.0));
    }
    case Op::Atan2: return atan2(a, b);
    // Same tie rule as std::min/std::max and Taylor's min/max: on a tie, the first argument.
    case Op::Min: return value_of(b) < value_of(a) ? b : a;
    case Op::Max: return value_of(b) > value_of(a) ? b : a;
    default: return T(std::nan(""));
  }
}

}  // namespace models::expr_detail
