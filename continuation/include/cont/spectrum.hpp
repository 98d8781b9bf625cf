// Eigenvalues of the Jacobian: stability of equilibria and the data the Hopf test needs.
#pragma once
#include "cont/types.hpp"

namespace cont {

/// Spectrum of a real square matrix, eigenvalues sorted by decreasing real part.
struct Spectrum {
  CVec values;
  CMat vectors;  ///< columns match `values`; empty unless requested
  double scale = 1.0;  ///< max(1, max|λ|): the reference for "numerically zero"
  double norm = 0.0;   ///< ‖A‖_F: ε·norm is the eigenvalues' round-off (times their condition)
};

/// Eigen-decomposition of A (dense, real nonsymmetric: Hessenberg QR).
Spectrum compute_spectrum(const Mat& A, bool with_vectors = false);

/// Number of eigenvalues with Re λ > tol·scale.
int count_unstable(const Spectrum& s, double tol);

/// Null vector of (A − λI) by inverse iteration from a start vector: Aq = λq, |q| = 1.
CVec refine_eigenvector(const Mat& A, Complex lambda, const CVec& start);

/// Condition number κ = |p||q|/|p*q| of a simple eigenvalue λ with right eigenvector q (left
/// eigenvector p by inverse iteration on Aᵀ): the eigenvalue's error is about κ·ε·‖A‖.
double eigenvalue_condition(const Mat& A, Complex lambda, const CVec& q);

}  // namespace cont
