// The second linear-algebra route of collocation: one sparse LU (Eigen::SparseLU, COLAMD
// ordering) of the whole uncondensed Newton system, every node value an unknown, instead of the
// condensation of condensed_solver.hpp. It is the route of COCO and BifurcationKit; it profits
// from sparse model Jacobians, which the dense per-interval QR of the condensation cannot.
//
// Unknowns as Orbit::flatten: node c, state q at c·n + q, then ΔT, Δp. Rows: the m·n collocation
// equations of each interval, the n periodicity rows Δu_0 − Δu_N, the two border rows.
// The pattern is the union of the nonzeros met so far in the interval blocks (a model's
// structural zeros stay out; an entry that becomes nonzero later grows the pattern and triggers a
// new symbolic analysis), so the COLAMD ordering is computed once per mesh size in practice.
#pragma once
#include <memory>
#include <vector>

#include "cont/po/condensed_solver.hpp"

namespace cont::po {

class SparseLuSolver {
 public:
  SparseLuSolver();
  ~SparseLuSolver();
  SparseLuSolver(SparseLuSolver&&) noexcept;
  SparseLuSolver& operator=(SparseLuSolver&&) noexcept;
  /// The same system and result as CondensedSolver::solve, from the uncondensed blocks:
  /// Δ = [vec(ΔU); ΔT; Δp], empty when the matrix is singular.
  Vec solve(const std::vector<IntervalBlocks>& blocks, const Vec& per_rhs, const BorderRow& row1,
            const BorderRow& row2, int n, int m);
  /// Nonzeros of the last factorised matrix and of its L and U factors (for benchmarks).
  long matrix_nonzeros() const;
  long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cont::po
