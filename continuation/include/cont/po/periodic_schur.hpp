// Eigenvalues of a formal product of matrix pencils by the periodic QZ algorithm (Bojanczyk,
// Golub & Van Dooren, "The periodic Schur decomposition", SPIE 1770, 1992; Kressner, "Numerical
// methods and software for general and structured eigenvalue problems", TU Berlin 2004, ch. 3).
//
// The chain E_j u_{j+1} = A_j u_j, j = 0 … K−1, with u_K = μ u_0, has the eigenvalues μ of the
// product Π = E_{K−1}⁻¹A_{K−1} ⋯ E_0⁻¹A_0, but no product and no inverse is formed: unitary
// transformations of each factor (rows of the pair (A_j, E_j), the variables u_j) bring A_0 to
// upper triangular (Schur) form and every other factor to upper triangular form. Each μ is then a
// product of diagonal ratios Π_j a_j(i,i)/e_j(i,i), so it is computed with a small relative error
// in every factor, whatever the size of the others: a product whose eigenvalues span 1e±20 loses
// none of the small ones (the explicit product, or a chain collapsed to one pencil, keeps them
// only to an absolute accuracy eps·|μ_max|).
#pragma once
#include <limits>
#include <vector>

#include "cont/types.hpp"

namespace cont::po {

struct PeriodicSchurSettings {
  /// A subdiagonal entry of the Hessenberg factor is negligible below this multiple of its two
  /// diagonal neighbours: rounding level, the "conservative" criterion that keeps the
  /// eigenvalues of a graded product accurate relative to their own size.
  double deflation = std::numeric_limits<double>::epsilon();
  /// QZ sweeps allowed per eigenvalue before the iteration is declared failed (LAPACK: 30).
  int sweeps_per_eigenvalue = 30;
  /// Without a deflation after this many sweeps an exceptional shift breaks a possible cycle.
  int exceptional_every = 10;
};

struct PeriodicEigenvalues {
  CVec values;  ///< the K-fold product's eigenvalues, in the order of the Schur form
  bool ok = false;
};

/// Eigenvalues of E_{K−1}⁻¹A_{K−1} ⋯ E_0⁻¹A_0 (A, E: K square real matrices of one size, E_j
/// and A_j nonsingular). Conjugate pairs are returned exactly conjugate, real eigenvalues with
/// imaginary part 0 (the computation is complex; the real structure is restored at the end).
PeriodicEigenvalues periodic_eigenvalues(std::vector<Mat> A, std::vector<Mat> E,
                                         const PeriodicSchurSettings& s = {});

}  // namespace cont::po
