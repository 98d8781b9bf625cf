// Expression DAG: interning, simplification rules and differentiation rules (see graph.hpp).
#include "models/expression/graph.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "models/expression/error.hpp"
#include "models/expression/scalar_ops.hpp"

namespace models {

int arity(Op op) {
  switch (op) {
    case Op::Const:
    case Op::Var: return 0;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
    case Op::Atan2:
    case Op::Min:
    case Op::Max:
    case Op::PowLog:
    case Op::PowDeriv: return 2;
    default: return 1;  // unary functions, Neg, Sign, Step, PowInt (exponent is not a node)
  }
}

std::size_t ExprGraph::KeyHash::operator()(const Node& n) const noexcept {
  std::uint64_t h = static_cast<std::uint64_t>(n.op);
  h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(n.a);
  h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(n.b);
  h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(n.var);
  h = h * 0x9E3779B97F4A7C15ULL ^ std::bit_cast<std::uint64_t>(n.value);
  return static_cast<std::size_t>(h ^ (h >> 29));
}

bool ExprGraph::KeyEq::operator()(const Node& x, const Node& y) const noexcept {
  // Constants by bit pattern: 0.0 and -0.0 stay distinct, and NaN equals itself.
  return x.op == y.op && x.a == y.a && x.b == y.b && x.var == y.var &&
         std::bit_cast<std::uint64_t>(x.value) == std::bit_cast<std::uint64_t>(y.value);
}

NodeId ExprGraph::intern(const Node& n) {
  auto [it, inserted] = index_.try_emplace(n, static_cast<NodeId>(nodes_.size()));
  if (inserted) nodes_.push_back(n);
  return it->second;
}

NodeId ExprGraph::constant(double v) { return intern(Node{.op = Op::Const, .value = v}); }

NodeId ExprGraph::variable(int index) {
  if (index < 0) throw std::invalid_argument("ExprGraph::variable: negative index");
  return intern(Node{.op = Op::Var, .var = index});
}

bool ExprGraph::is_constant(NodeId id, double v) const {
  const Node& n = node(id);
  return n.op == Op::Const && n.value == v;
}

NodeId ExprGraph::unary(Op op, NodeId a) {
  if (arity(op) != 1 || op == Op::PowInt) throw std::invalid_argument("ExprGraph::unary: not a unary op");
  const Node& na = node(a);
  if (na.op == Op::Const) return constant(expr_detail::apply_unary(op, na.value));
  if (op == Op::Neg && na.op == Op::Neg) return na.a;  // -(-x) = x
  if (op == Op::Sign && na.op == Op::Neg) {
    return neg(unary(Op::Sign, na.a));  // sign(-x) = -sign(x): shares sign(x) with abs'(x)
  }
  return intern(Node{.op = op, .a = a});
}

NodeId ExprGraph::binary(Op op, NodeId a, NodeId b) {
  if (arity(op) != 2) throw std::invalid_argument("ExprGraph::binary: not a binary op");
  const Node& na = node(a);
  const Node& nb = node(b);
  if (na.op == Op::Const && nb.op == Op::Const) {
    return constant(expr_detail::apply_binary(op, na.value, nb.value));
  }
  switch (op) {
    case Op::Add:
      if (is_constant(a, 0.0)) return b;
      if (is_constant(b, 0.0)) return a;
      if (nb.op == Op::Neg) return sub(a, nb.a);  // x + (-y) = x - y
      if (na.op == Op::Neg) return sub(b, na.a);  // (-x) + y = y - x
      if (b < a) std::swap(a, b);                 // canonical order: x+y and y+x share a node
      break;
    case Op::Sub:
      if (is_constant(b, 0.0)) return a;
      if (is_constant(a, 0.0)) return neg(b);
      if (a == b) return constant(0.0);
      if (nb.op == Op::Neg) return add(a, nb.a);  // x - (-y) = x + y
      break;
    case Op::Mul:
      if (is_constant(a, 0.0) || is_constant(b, 0.0)) return constant(0.0);
      if (is_constant(a, 1.0)) return b;
      if (is_constant(b, 1.0)) return a;
      if (is_constant(a, -1.0)) return neg(b);
      if (is_constant(b, -1.0)) return neg(a);
      if (na.op == Op::Neg) return neg(mul(na.a, b));  // pull signs out: more sharing
      if (nb.op == Op::Neg) return neg(mul(a, nb.a));
      if (b < a) std::swap(a, b);
      break;
    case Op::Div:
      if (is_constant(a, 0.0)) return constant(0.0);
      if (is_constant(b, 1.0)) return a;
      if (is_constant(b, -1.0)) return neg(a);
      if (na.op == Op::Neg) return neg(div(na.a, b));
      break;
    case Op::Pow:
      if (is_constant(b, 0.0)) return constant(1.0);
      if (is_constant(b, 1.0)) return a;
      if (is_constant(a, 1.0)) return constant(1.0);
      break;
    case Op::PowLog:
      // c^x·log c with log c folded: the node c^x is the function's own (shared with f).
      if (na.op == Op::Const && na.value > 0.0) return mul(binary(Op::Pow, a, b), constant(std::log(na.value)));
      break;
    case Op::PowDeriv:  // c·a^(c-1) for a constant c (0 for c = 0)
      if (nb.op == Op::Const) {
        const double c = nb.value;
        return c == 0.0 ? constant(0.0) : mul(constant(c), binary(Op::Pow, a, constant(c - 1.0)));
      }
      break;
    default: break;
  }
  return intern(Node{.op = op, .a = a, .b = b});
}

NodeId ExprGraph::pow_derivative(NodeId a, NodeId b, NodeId da, NodeId db) {
  // Each term only where its factor a' or b' is not symbolically 0 (see graph.hpp): the log
  // term of the textbook form is NaN at a = 0, the a'/a term too.
  NodeId d = constant(0.0);
  if (!is_constant(da, 0.0)) d = mul(binary(Op::PowDeriv, a, b), da);  // b·a^(b-1)·a'
  if (!is_constant(db, 0.0)) d = add(d, mul(binary(Op::PowLog, a, b), db));  // a^b·log(a)·b'
  return d;
}

NodeId ExprGraph::derivative(NodeId id, int var) {
  const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) << 32) |
                            static_cast<std::uint32_t>(var);
  if (auto it = derivative_memo_.find(key); it != derivative_memo_.end()) return it->second;

  // Copy: creating nodes below may reallocate nodes_.
  const Node n = node(id);
  NodeId d = -1;
  if (n.op == Op::Const) {
    d = constant(0.0);
  } else if (n.op == Op::Var) {
    d = constant(n.var == var ? 1.0 : 0.0);
  } else {
    const NodeId a = n.a;
    const NodeId b = n.b;
    const NodeId da = derivative(a, var);
    const NodeId db = arity(n.op) == 2 ? derivative(b, var) : -1;
    const NodeId one = constant(1.0);
    if (is_constant(da, 0.0) && (db < 0 || is_constant(db, 0.0))) {
      d = constant(0.0);  // does not depend on var: skip the chain rule entirely
    } else {
      switch (n.op) {
        case Op::Neg: d = neg(da); break;
        case Op::Add: d = add(da, db); break;
        case Op::Sub: d = sub(da, db); break;
        case Op::Mul: d = add(mul(da, b), mul(a, db)); break;
        case Op::Div: d = div(sub(da, mul(id, db)), b); break;  // (a' - (a/b) b') / b
        case Op::Pow: d = pow_derivative(a, b, da, db); break;
        case Op::PowLog: {
          // (a^b log a)' = b'·a^b·log²a + a'·(b·a^(b-1)·log a + a^(b-1)); the log² term is
          // written powlog·log, NaN at a = 0 (its limit there is 0 for b > 0: documented).
          const NodeId bm1 = sub(b, one);
          const NodeId by_a = add(mul(b, binary(Op::PowLog, a, bm1)), binary(Op::Pow, a, bm1));
          d = add(mul(mul(id, unary(Op::Log, a)), db), mul(by_a, da));
          break;
        }
        case Op::PowDeriv:  // (b·a^(b-1))' = b'·a^(b-1) + b·(a^(b-1))'
        {
          const NodeId bm1 = sub(b, one);
          d = add(mul(db, binary(Op::Pow, a, bm1)), mul(b, pow_derivative(a, bm1, da, db)));
          break;
        }
        case Op::Exp: d = mul(id, da); break;
        case Op::Log: d = div(da, a); break;
        case Op::Sqrt: d = div(da, mul(constant(2.0), id)); break;
        case Op::Sin: d = mul(unary(Op::Cos, a), da); break;
        case Op::Cos: d = neg(mul(unary(Op::Sin, a), da)); break;
        case Op::Tan: d = mul(add(one, mul(id, id)), da); break;  // (1 + tan^2) a'
        case Op::Asin: d = div(da, unary(Op::Sqrt, sub(one, mul(a, a)))); break;
        case Op::Acos: d = neg(div(da, unary(Op::Sqrt, sub(one, mul(a, a))))); break;
        case Op::Atan: d = div(da, add(one, mul(a, a))); break;
        case Op::Sinh: d = mul(unary(Op::Cosh, a), da); break;
        case Op::Cosh: d = mul(unary(Op::Sinh, a), da); break;
        case Op::Tanh: d = mul(sub(one, mul(id, id)), da); break;
        case Op::Abs: d = mul(unary(Op::Sign, a), da); break;
        case Op::Sign:
        case Op::Step: d = constant(0.0); break;  // piecewise constant
        case Op::Atan2:  // atan2(y, x)' = (x y' - y x') / (x^2 + y^2), a = y, b = x
          d = div(sub(mul(b, da), mul(a, db)), add(mul(b, b), mul(a, a)));
          break;
        // min(a, b) is a unless b < a, i.e. a where step(b - a) = 1: b' + step(b - a) (a' - b').
        case Op::Min: d = add(db, mul(unary(Op::Step, sub(b, a)), sub(da, db))); break;
        case Op::Max: d = add(db, mul(unary(Op::Step, sub(a, b)), sub(da, db))); break;
        default: throw std::logic_error("ExprGraph::derivative: unexpected op");
      }
    }
  }
  derivative_memo_.emplace(key, d);
  return d;
}

namespace {
using expr_detail::cat;

const char* op_name(Op op) {
  switch (op) {
    case Op::Exp: return "exp";
    case Op::Log: return "log";
    case Op::Sqrt: return "sqrt";
    case Op::Sin: return "sin";
    case Op::Cos: return "cos";
    case Op::Tan: return "tan";
    case Op::Asin: return "asin";
    case Op::Acos: return "acos";
    case Op::Atan: return "atan";
    case Op::Sinh: return "sinh";
    case Op::Cosh: return "cosh";
    case Op::Tanh: return "tanh";
    case Op::Abs: return "abs";
    case Op::Sign: return "sign";
    case Op::Step: return "step";
    case Op::Atan2: return "atan2";
    case Op::Min: return "min";
    case Op::Max: return "max";
    case Op::Add: return "+";
    case Op::Sub: return "-";
    case Op::Mul: return "*";
    case Op::Div: return "/";
    case Op::Pow: return "^";
    case Op::PowLog: return "powlog";
    case Op::PowDeriv: return "powderiv";
    default: return "?";
  }
}

std::string number_text(double v) {
  // Shortest text that reads back to the same double: %.17g, trimmed when fewer digits suffice.
  char buf[40];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
}  // namespace

std::string ExprGraph::to_string(NodeId id, std::span<const std::string> names) const {
  const Node& n = node(id);
  switch (n.op) {
    case Op::Const: return number_text(n.value);
    case Op::Var:
      return n.var < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(n.var)]
                                                    : cat("v", std::to_string(n.var));
    case Op::Neg: return cat("(-", to_string(n.a, names), ")");
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
      return cat("(", to_string(n.a, names), " ", op_name(n.op), " ", to_string(n.b, names), ")");
    default:
      if (arity(n.op) == 2) {
        return cat(op_name(n.op), "(", to_string(n.a, names), ", ", to_string(n.b, names), ")");
      }
      return cat(op_name(n.op), "(", to_string(n.a, names), ")");
  }
}

}  // namespace models
