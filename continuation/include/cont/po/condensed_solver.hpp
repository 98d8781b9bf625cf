// The linear algebra of collocation: condensation of parameters (AUTO; Doedel, Keller & Kernévez
// 1991, "Numerical analysis and control of bifurcation problems II") followed by a sparse LU of
// the reduced, bordered, block-bidiagonal system in the mesh-point values.
//
// Per interval j the m·n collocation equations couple the mesh values a = u(t_j), b = u(t_{j+1}),
// the (m−1)·n interior node values c, the period T and the parameter p. A Householder QR of
// ∂/∂c leaves n equations in (a, b, T, p) only; c follows by back-substitution. The reduced
// system (N·n + n + 2 unknowns) has nonzeros linear in N, and so has its LU. The condensed
// blocks also give the Floquet multipliers (floquet.hpp).
#pragma once
#include <memory>
#include <vector>

#include "cont/po/collocation.hpp"

namespace cont::po {

/// The linearised collocation equations of one interval: Ja Δa + Jc Δc + Jb Δb + JT ΔT + Jp Δp = r.
struct IntervalBlocks {
  Mat Ja, Jc, Jb;  ///< (m n) × n, (m n) × ((m−1) n), (m n) × n
  Vec JT, Jp, r;   ///< (m n)
};

/// One bordering equation: Σ_nodes W(:, c)·Δu_c + wT ΔT + wp Δp = rhs.
struct BorderRow {
  Mat W;  ///< n × nodes
  double wT = 0.0, wp = 0.0, rhs = 0.0;
};

/// The condensed blocks of one interval: A Δa + B Δb + gT ΔT + gp Δp = br (the bottom n rows
/// after QR), and Δc = c0 + Ca Δa + Cb Δb + cT ΔT + cp Δp.
struct CondensedInterval {
  Mat A, B;
  Vec gT, gp, br;
  Mat Ca, Cb;
  Vec cT, cp, c0;
};

/// Condenses every interval (independent of the border rows).
std::vector<CondensedInterval> condense(const std::vector<IntervalBlocks>& blocks, int n, int m);

/// Solves the full system: interval equations, periodicity Δu_0 − Δu_N = per_rhs, and two border
/// rows. Returns Δ as [vec(ΔU); ΔT; Δp]; empty when the reduced matrix is singular.
/// The sparsity pattern depends only on (N, n): its symbolic analysis (COLAMD ordering) is done
/// once per mesh size and reused for every later solve.
class CondensedSolver {
 public:
  CondensedSolver();
  ~CondensedSolver();
  CondensedSolver(CondensedSolver&&) noexcept;
  CondensedSolver& operator=(CondensedSolver&&) noexcept;
  Vec solve(const std::vector<CondensedInterval>& cond, const Vec& per_rhs, const BorderRow& row1,
            const BorderRow& row2, int n, int m);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-off solve (a fresh CondensedSolver).
Vec solve_condensed(const std::vector<CondensedInterval>& cond, const Vec& per_rhs,
                    const BorderRow& row1, const BorderRow& row2, int n, int m);

}  // namespace cont::po
