// Expression DAG: hash-consed nodes, light simplification on construction, symbolic derivatives.
//
// Nodes are created bottom-up and never removed, so a node's children always have smaller ids:
// id order is a topological order, which the tape compiler (tape.hpp) relies on. Building the
// same operation on the same children twice returns the same id (hash-consing), so common
// subexpressions (within f, and between f and its derivatives) are stored and evaluated once.
//
// Simplification rules (applied when a node is built; enough to keep derivatives small):
//   constant folding of every operation; x+0, 0+x, x-0, x*1, 1*x, x/1, x^1 -> x;
//   x*0, 0*x, 0/x, x-x -> 0; x^0, 1^x -> 1; 0-x, -1*x -> -x; -(-x) -> x; x+(-y) -> x-y;
//   x-(-y) -> x+y; (-x)+y -> y-x; children of + and * are put in id order (so y*x == x*y);
//   powlog(c, x) -> c^x * log(c) for a constant c > 0 (so 2^x differentiates to (2^x)*0.693...).
//
// Derivative of a^b: b·a^(b-1)·a' when b does not depend on the variable (b' = 0 symbolically:
// a constant, a parameter, an expression of other variables), a^b·log(a)·b' when a does not,
// and the sum of both otherwise. The textbook one-liner a^b·(b'·log a + b·a'/a) would be NaN at
// a = 0 (log 0 = -inf, a'/a = a'/0) even where the derivative is finite: x^q with a parameter q
// at x = 0 (Hill functions x^n/(K^n + x^n)). a^b·log(a) is the internal op PowLog, which takes
// its limit 0 at a = 0 (b > 0): with both varying, the derivative at a = 0 is then finite for
// b >= 1 (where it exists), and 0^x differentiates to 0. For a non-constant b, b·a^(b-1) is the
// internal op PowDeriv, 0 at b = 0 (x^0 ≡ 1) where 0·0^(-1) would be NaN; for a constant b it
// is folded to c·a^(c-1). Second symbolic derivatives of these ops are exact away from a = 0
// (the expression model's 2nd and 3rd derivative forms use Taylor arithmetic instead).
// The rules x*0 -> 0 and x-x -> 0 assume finite x (as every computer algebra code generator
// does): an infinite or NaN x would give NaN instead.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace models {

/// Operations of the DAG. `PowLog`, `PowDeriv`, `PowInt`, `Sign` and `Step` are internal: the
/// parser never produces them (Sign and Step appear in derivatives of abs/min/max, PowLog and
/// PowDeriv in derivatives of a^b with a non-constant exponent; PowInt only on tapes).
enum class Op : std::uint8_t {
  Const, Var,                                   // leaves
  Neg, Exp, Log, Sqrt, Sin, Cos, Tan, Asin, Acos, Atan, Sinh, Cosh, Tanh, Abs,
  Sign,                                         // sign(u) in {-1, 0, 1}
  Step,                                         // step(u) = 1 if u >= 0 else 0
  Add, Sub, Mul, Div, Pow, Atan2, Min, Max,     // binary
  PowLog,                                       // a^b·log(a), with its limit 0 at a = 0 for b > 0
  PowDeriv,                                     // b·a^(b-1), = 0 for b = 0 (a^0 ≡ 1) also at a = 0
  PowInt,                                       // tape only: u^n, integer n kept in the instruction
};

/// Number of operands of `op` (0, 1 or 2).
int arity(Op op);

using NodeId = std::int32_t;

/// One DAG node. Const: `value`; Var: `var` = variable index; others: children `a` (and `b`).
struct Node {
  Op op = Op::Const;
  NodeId a = -1;
  NodeId b = -1;
  int var = -1;
  double value = 0.0;
};

/// A growing DAG of scalar expressions over variables 0..n-1 (the caller gives them meaning,
/// e.g. states then parameters). Not thread-safe.
class ExprGraph {
 public:
  /// A constant leaf (constants are compared by bit pattern).
  NodeId constant(double v);
  /// The leaf for variable `index` (>= 0).
  NodeId variable(int index);
  /// op(a) with simplification; `op` must have arity 1.
  NodeId unary(Op op, NodeId a);
  /// op(a, b) with simplification; `op` must have arity 2.
  NodeId binary(Op op, NodeId a, NodeId b);

  /// Shorthands for binary(Op::Add, a, b), ... and unary(Op::Neg, a).
  NodeId add(NodeId a, NodeId b) { return binary(Op::Add, a, b); }
  NodeId sub(NodeId a, NodeId b) { return binary(Op::Sub, a, b); }
  NodeId mul(NodeId a, NodeId b) { return binary(Op::Mul, a, b); }
  NodeId div(NodeId a, NodeId b) { return binary(Op::Div, a, b); }
  NodeId neg(NodeId a) { return unary(Op::Neg, a); }

  /// ∂node/∂(variable `var`), symbolic; memoised, so repeated calls share all work.
  NodeId derivative(NodeId node, int var);

  /// The node with id `id` (valid until the next node is created).
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  /// True when `id` is the constant v (compared with ==, so 0.0 and -0.0 both match 0).
  bool is_constant(NodeId id, double v) const;
  /// Number of nodes; ids are 0..size()-1.
  int size() const { return static_cast<int>(nodes_.size()); }

  /// Fully parenthesised infix text (for tests and diagnostics); variables named by `names`
  /// (index i -> names[i]; "v<i>" when out of range).
  std::string to_string(NodeId id, std::span<const std::string> names = {}) const;

 private:
  NodeId intern(const Node& n);
  /// ∂(a^b) from the children and their derivatives da, db (the rule is in the file comment).
  NodeId pow_derivative(NodeId a, NodeId b, NodeId da, NodeId db);

  struct KeyHash {
    std::size_t operator()(const Node& n) const noexcept;
  };
  struct KeyEq {
    bool operator()(const Node& x, const Node& y) const noexcept;
  };
  std::vector<Node> nodes_;
  std::unordered_map<Node, NodeId, KeyHash, KeyEq> index_;
  std::unordered_map<std::uint64_t, NodeId> derivative_memo_;  // (node << 32 | var) -> derivative
};

}  // namespace models
