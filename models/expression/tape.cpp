// Tape compiler (reachability, constant slots, linear-scan slot reuse) and the evaluation loop.
#include "models/expression/tape.hpp"

#include <cmath>
#include <stdexcept>

#include "models/expression/error.hpp"
#include "models/expression/scalar_ops.hpp"

namespace models {

namespace {
constexpr int kMaxPowInt = 16;  // beyond this, rounding of repeated squaring exceeds pow's

/// The integer exponent of node `id` if it is Pow with a small integer constant exponent.
bool int_exponent(const ExprGraph& g, const Node& n, int& e) {
  if (n.op != Op::Pow) return false;
  const Node& b = g.node(n.b);
  if (b.op != Op::Const || std::abs(b.value) > kMaxPowInt || std::floor(b.value) != b.value) return false;
  e = static_cast<int>(b.value);
  return true;
}
}  // namespace

Tape::Tape(const ExprGraph& g, std::span<const NodeId> outputs, int num_inputs) : num_inputs_(num_inputs) {
  const int size = g.size();
  // 1. Reachability. Children have smaller ids than parents, so one descending sweep suffices.
  std::vector<char> used(static_cast<std::size_t>(size), 0);
  for (NodeId o : outputs) used[static_cast<std::size_t>(o)] = 1;
  for (NodeId id = size - 1; id >= 0; --id) {
    if (!used[static_cast<std::size_t>(id)]) continue;
    const Node& n = g.node(id);
    if (n.op == Op::Var && n.var >= num_inputs) {
      throw std::invalid_argument(expr_detail::cat("Tape: variable index ", std::to_string(n.var), " >= number of inputs"));
    }
    int e = 0;
    if (arity(n.op) >= 1) used[static_cast<std::size_t>(n.a)] = 1;
    if (arity(n.op) == 2 && !int_exponent(g, n, e)) used[static_cast<std::size_t>(n.b)] = 1;
  }

  // 2. Leaves get fixed slots; count the readers of each node to know when a slot dies.
  std::vector<int> slot(static_cast<std::size_t>(size), -1);
  std::vector<int> readers(static_cast<std::size_t>(size), 0);
  int next = num_inputs;
  for (NodeId id = 0; id < size; ++id) {
    if (!used[static_cast<std::size_t>(id)]) continue;
    const Node& n = g.node(id);
    if (n.op == Op::Var) {
      slot[static_cast<std::size_t>(id)] = n.var;
    } else if (n.op == Op::Const) {
      slot[static_cast<std::size_t>(id)] = next;
      constants_.emplace_back(next++, n.value);
    } else {
      int e = 0;
      ++readers[static_cast<std::size_t>(n.a)];
      if (arity(n.op) == 2 && !int_exponent(g, n, e)) ++readers[static_cast<std::size_t>(n.b)];
    }
  }
  std::vector<char> pinned(static_cast<std::size_t>(size), 0);  // outputs live to the end
  for (NodeId o : outputs) pinned[static_cast<std::size_t>(o)] = 1;

  // 3. Emit in id (= topological) order with linear-scan slot reuse.
  std::vector<int> free_slots;
  auto release = [&](NodeId child) {
    const Node& c = g.node(child);
    if (c.op == Op::Var || c.op == Op::Const || pinned[static_cast<std::size_t>(child)]) return;
    if (--readers[static_cast<std::size_t>(child)] == 0) free_slots.push_back(slot[static_cast<std::size_t>(child)]);
  };
  for (NodeId id = 0; id < size; ++id) {
    const Node& n = g.node(id);
    if (!used[static_cast<std::size_t>(id)] || n.op == Op::Var || n.op == Op::Const) continue;
    Instruction in{.op = n.op, .dst = -1, .a = slot[static_cast<std::size_t>(n.a)], .b = -1};
    int e = 0;
    if (int_exponent(g, n, e)) {
      in.op = Op::PowInt;
      in.b = e;
    } else if (arity(n.op) == 2) {
      in.b = slot[static_cast<std::size_t>(n.b)];
    }
    // Operands are read before the result is stored (run() computes, then assigns), so the
    // result may take an operand's slot if that was its last use.
    release(n.a);
    if (arity(n.op) == 2 && in.op != Op::PowInt) release(n.b);
    if (free_slots.empty()) {
      in.dst = next++;
    } else {
      in.dst = free_slots.back();
      free_slots.pop_back();
    }
    slot[static_cast<std::size_t>(id)] = in.dst;
    code_.push_back(in);
  }
  num_slots_ = next;
  outputs_.reserve(outputs.size());
  for (NodeId o : outputs) outputs_.push_back(slot[static_cast<std::size_t>(o)]);
}

template <class T>
void Tape::run(T* s) const {
  using expr_detail::apply_binary;
  using expr_detail::apply_unary;
  for (const Instruction& in : code_) {
    switch (in.op) {
      // The arithmetic ops inline; functions go through apply_* (their cost dwarfs a switch).
      case Op::Add: s[in.dst] = s[in.a] + s[in.b]; break;
      case Op::Sub: s[in.dst] = s[in.a] - s[in.b]; break;
      case Op::Mul: s[in.dst] = s[in.a] * s[in.b]; break;
      case Op::Div: s[in.dst] = s[in.a] / s[in.b]; break;
      case Op::Neg: s[in.dst] = -s[in.a]; break;
      case Op::PowInt: s[in.dst] = expr_detail::ipow(s[in.a], in.b); break;
      case Op::Pow:
      case Op::PowLog:
      case Op::PowDeriv:
      case Op::Atan2:
      case Op::Min:
      case Op::Max: s[in.dst] = apply_binary(in.op, s[in.a], s[in.b]); break;
      default: s[in.dst] = apply_unary(in.op, s[in.a]); break;
    }
  }
}

template void Tape::run<double>(double*) const;
template void Tape::run<Taylor<1>>(Taylor<1>*) const;
template void Tape::run<Taylor<2>>(Taylor<2>*) const;
template void Tape::run<Taylor<3>>(Taylor<3>*) const;

}  // namespace models
