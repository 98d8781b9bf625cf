// The meaning of every Op on one scalar type: double (values) or models::Taylor<N> (derivative
// forms). Shared by constant folding (graph.cpp) and the tape evaluator (tape.cpp), so a folded
// constant and a run-time value are computed by the same code.
#pragma once
#include <cmath>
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

template <class T>
inline T apply_binary(Op op, const T& a, const T& b) {
  using std::atan2, std::pow;
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return pow(a, b);
    case Op::Atan2: return atan2(a, b);
    // Same tie rule as std::min/std::max and Taylor's min/max: on a tie, the first argument.
    case Op::Min: return value_of(b) < value_of(a) ? b : a;
    case Op::Max: return value_of(b) > value_of(a) ? b : a;
    default: return T(std::nan(""));
  }
}

}  // namespace models::expr_detail
