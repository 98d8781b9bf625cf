// Branch switching at a simple branch point (AUTO's ISW = -1 for equilibria).
//
// At a BP the n × (n+1) matrix f_y = [f_u f_p] has a two-dimensional null space {φ1, φ2} and a
// left null vector ψ. Tangents α φ1 + β φ2 of the branches through the point solve the algebraic
// bifurcation equation  c11 α² + 2 c12 αβ + c22 β² = 0,  c_ij = ψᵀ D²f_y[φi, φj]
// (Keller 1977; Seydel, "Practical Bifurcation and Stability Analysis", §5.6). With φ1 the known
// tangent, c11 ≈ 0 and the other root gives the emanating branch.
#pragma once
#include "cont/equilibrium_problem.hpp"

namespace cont {

struct BranchSwitch {
  Vec new_tangent;  ///< unit tangent in (u, p) of the emanating branch
  Mat null_space;   ///< (n+1) × 2: {known tangent, its orthogonal complement in the null space}
  double residual_c11 = 0.0;  ///< |c11|/max|c_ij|: how nearly the known tangent solves the ABE
  bool ok = false;
  std::string reason;
};

/// y_bp: the located branch point; t_known: the tangent of the branch it was found on.
BranchSwitch switch_direction(const EquilibriumProblem& prob, const Vec& y_bp, const Vec& t_known);

}  // namespace cont
