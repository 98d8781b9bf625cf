// Test functions whose zeros are the special points of equilibrium branches.
//
// LP: the parameter component of the tangent, dp/ds (changes sign at a fold).
// BP: a minimally augmented (bordered) function of the branch Jacobian A = [f_u f_p; tᵀ], which is
//     singular exactly at a branch point (Govaerts, "Numerical Methods for Bifurcations of
//     Dynamical Equilibria", SIAM 2000, §3.2); smooth, with a simple zero — unlike det A, whose
//     size can overflow for large n — so the secant location converges superlinearly.
// HB: the mean real part of a tracked pair of eigenvalues (cont/eigen_tracking.hpp): zero at
//     Hopf points and neutral saddles, continuous where the pair turns from real to complex.
#pragma once
#include "cont/equilibrium_problem.hpp"
#include "cont/spectrum.hpp"

namespace cont {

/// Sign of det [f_y; tᵀ] at y (±1; 0 when exactly singular).
int branch_determinant_sign(const EquilibriumProblem& prob, const Vec& y, const Vec& t);

/// Bordered BP test function with borders fixed at construction from the singular vectors of
/// the branch Jacobian at a reference point (the end of the bracketing step).
class BranchPointTest {
 public:
  BranchPointTest(const EquilibriumProblem& prob, const Vec& y_ref, const Vec& t_ref);
  double operator()(const Vec& y, const Vec& t) const;

 private:
  const EquilibriumProblem& prob_;
  Vec b_, c_;
};

}  // namespace cont
