// Floquet multipliers from the condensed collocation blocks, without forming the monodromy
// matrix as a product of interval transition matrices (ill-conditioned when some multipliers
// are tiny): the chain A_j u_j + B_j u_{j+1} = 0 is reduced by successive orthogonal (QR)
// eliminations of u_1 … u_{N−1} to P u_0 + S u_N = 0, and the multipliers are the generalised
// eigenvalues of u_N = μ u_0, i.e. of the pencil (P, −S) (Fairgrieve & Jepson, "O.K. Floquet
// multipliers", SIAM J. Numer. Anal. 28, 1991; AUTO's FLOWKM). S is well conditioned in
// practice, so the pencil is solved as the eigenproblem of −S⁻¹P (QZ only if S is singular).
#pragma once
#include <vector>

#include "cont/po/condensed_solver.hpp"

namespace cont::po {

struct FloquetResult {
  CVec multipliers;     ///< all n, sorted by decreasing modulus; the trivial one included
  int trivial = -1;     ///< index of the trivial multiplier (the one nearest 1)
  double trivial_error = 0.0;  ///< |μ_trivial − 1|: an accuracy figure of the computation
  bool ok = false;
};

/// `flow`: u'(0) of the orbit, the eigenvector of the trivial multiplier. With it the trivial
/// multiplier is the one (within 0.05 of 1) whose eigenvector is most nearly parallel to the
/// flow — robust where another multiplier passes near +1; without it, the one nearest 1.
FloquetResult floquet_multipliers(const std::vector<CondensedInterval>& cond, int n,
                                  const Vec* flow = nullptr);

/// Number of non-trivial multipliers with |μ| > 1 + tol.
int count_unstable_multipliers(const FloquetResult& f, double tol);

}  // namespace cont::po
