// Floquet multipliers from the condensed collocation blocks, each accurate relative to its own
// size however large or small the others are.
//
// The condensed chain A_j u_j + B_j u_{j+1} = 0 (j = 0 … N−1) has the monodromy matrix
// M = Π_j (−B_j⁻¹A_j), u_N = M u_0. Forming M, or collapsing the chain to one pencil P u_0 + S u_N
// = 0 by orthogonal eliminations (Fairgrieve & Jepson, "O.K. Floquet multipliers", SIAM J. Numer.
// Anal. 28, 1991), keeps the multipliers only to an absolute accuracy eps·|μ_max|: with one
// multiplier e^36 (a strongly unstable cycle) a multiplier −1 is lost (PD missed), and multipliers
// far below 1 are noise. Instead the multipliers are the eigenvalues of the formal product of the
// chain by the periodic QZ algorithm (periodic_schur.hpp), which works on every factor separately.
// Consecutive intervals whose transition matrices are well conditioned are multiplied out first
// (a product of factors with condition product ≤ FloquetSettings::group_condition costs at most
// that factor of relative accuracy), which shortens the chain the QZ iteration sweeps.
//
// The collapsed pencil is only the fallback if the periodic QZ does not converge. It gives no
// eigenvectors: a strongly damped state leaves P and S both numerically rank deficient, so that
// P + μS has a null space of rounding noise for every μ. The eigenvector that identifies the
// trivial multiplier comes from inverse iteration on the periodic chain (floquet_eigenfunction).
#pragma once
#include <vector>

#include "cont/po/condensed_solver.hpp"

namespace cont::po {

struct FloquetResult {
  CVec multipliers;     ///< all n, sorted by decreasing modulus; the trivial one included
  int trivial = -1;     ///< index of the trivial multiplier (eigenvector the flow; else nearest 1)
  double trivial_error = 0.0;  ///< |μ_trivial − 1|: an accuracy figure of the computation
  bool ok = false;
  /// True when the multipliers come from the periodic QZ (each relatively accurate); false for
  /// the fallback through the collapsed pencil (accurate only to eps·|μ_max| in absolute terms).
  bool periodic_schur = false;
};

struct FloquetSettings {
  /// Intervals are multiplied out into one factor while the product of their transition
  /// matrices' condition numbers stays below this: the explicit product is then a multiplicative
  /// perturbation (I + Δ), ‖Δ‖ ≤ eps·bound, of the exact one — 1e4 keeps a chain of 1000 such
  /// groups within 1e-9 relative accuracy.
  double group_condition = 1e4;
  /// With the flow given, a multiplier within this distance of 1 is a candidate for the trivial
  /// one, chosen by eigenvector alignment (another multiplier may pass near +1).
  double trivial_window = 0.05;
};

/// `flow`: u'(0) of the orbit, the eigenvector of the trivial multiplier. With it the trivial
/// multiplier is the real one (within trivial_window of 1) whose eigenfunction on the periodic
/// chain is most nearly parallel to the flow at t = 0 — robust near a Hopf point, where the
/// amplitude direction's multiplier e^{σT} is close to 1 too, and where another multiplier passes
/// +1; without it (or with fewer than two real candidates), the one nearest 1.
FloquetResult floquet_multipliers(const std::vector<CondensedInterval>& cond, int n,
                                  const Vec* flow = nullptr, const FloquetSettings& s = {});

/// Number of non-trivial multipliers with |μ| > 1 + tol.
int count_unstable_multipliers(const FloquetResult& f, double tol);

/// The Floquet eigenfunction of a real multiplier mu at the mesh points: U (n × (N+1)) with
/// A_j u_j + B_j u_{j+1} = 0 and u_N = mu·u_0, ‖u_0‖ = 1, by inverse iteration on the periodic
/// chain (never propagated through the transition matrices: an unstable direction of size e^36
/// would swamp it). Empty if the solve fails.
Mat floquet_eigenfunction(const std::vector<CondensedInterval>& cond, int n, double mu);

}  // namespace cont::po
