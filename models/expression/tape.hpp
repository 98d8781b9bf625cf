// Flat evaluation tape: a set of DAG outputs compiled to straight-line code over a slot array.
//
// Slot layout: [0, num_inputs) the inputs (graph variables 0..num_inputs-1, written by the
// caller before each run), then the constants (written once by `prepare`), then temporaries.
// Temporaries are reused once their last reader has run (linear-scan allocation over the
// topological order), so a large Jacobian tape still has a small, cache-resident slot array.
// Evaluation is one loop over `code()`: no parsing, no tree walking, no allocation.
//
//   Tape tape(graph, outputs, n_inputs);
//   std::vector<double> slots;  tape.prepare(slots);                // once
//   std::copy(in, in + n_inputs, slots.begin());  tape.run(slots.data());
//   double y0 = slots[tape.output_slot(0)];
#pragma once
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "models/common/taylor.hpp"
#include "models/expression/graph.hpp"

namespace models {

/// slots[dst] = op(slots[a], slots[b]); unary ops ignore b; PowInt: slots[dst] = slots[a]^b.
struct Instruction {
  Op op;
  std::int32_t dst;
  std::int32_t a;
  std::int32_t b;
};

/// Straight-line program computing several outputs of one ExprGraph. Immutable after
/// construction; the slot array (workspace) belongs to the caller, so one tape can be run by
/// several threads with one workspace each.
class Tape {
 public:
  Tape() = default;
  /// Compiles `outputs` of `graph`. Every variable reachable from them must have an index
  /// < num_inputs (else std::invalid_argument). Integer constant exponents |n| <= 16 become
  /// PowInt (repeated multiplication: exact sign for negative bases, cheaper than pow).
  Tape(const ExprGraph& graph, std::span<const NodeId> outputs, int num_inputs);

  /// Inputs occupy slots [0, num_inputs()).
  int num_inputs() const { return num_inputs_; }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  /// Size of the workspace: inputs + constants + temporaries (after slot reuse).
  int num_slots() const { return num_slots_; }
  /// The program, in execution order.
  const std::vector<Instruction>& code() const { return code_; }
  /// Slot holding output i after run().
  int output_slot(int i) const { return outputs_[static_cast<std::size_t>(i)]; }

  /// Sizes `slots` to num_slots() and writes the constants. Once per workspace: run() never
  /// writes input or constant slots.
  template <class T>
  void prepare(std::vector<T>& slots) const {
    slots.assign(static_cast<std::size_t>(num_slots_), T(0.0));
    for (const auto& [slot, value] : constants_) slots[static_cast<std::size_t>(slot)] = T(value);
  }

  /// Runs the program on a prepared workspace whose input slots hold the inputs.
  /// Instantiated for T = double, Taylor<1>, Taylor<2>, Taylor<3>.
  template <class T>
  void run(T* slots) const;

 private:
  std::vector<Instruction> code_;
  std::vector<std::pair<int, double>> constants_;  // (slot, value)
  std::vector<int> outputs_;                       // output i -> slot
  int num_inputs_ = 0;
  int num_slots_ = 0;
};

extern template void Tape::run<double>(double*) const;
extern template void Tape::run<Taylor<1>>(Taylor<1>*) const;
extern template void Tape::run<Taylor<2>>(Taylor<2>*) const;
extern template void Tape::run<Taylor<3>>(Taylor<3>*) const;

}  // namespace models
