// Derivatives of the Jacobian A(u, p) = ∂f/∂u that the defining systems of fold and Hopf curves
// need in their own Jacobians: (∂A/∂u)[w] and ∂A/∂p_k.
#pragma once
#include "cont/system.hpp"

namespace cont {

/// (D_u A)[w] = Σ_j w_j ∂A/∂u_j, i.e. the matrix whose column j is B(e_j, w). Exact (n calls of B)
/// when the model gives B; otherwise a central difference of A along w (two Jacobians).
Mat jacobian_along(const System& sys, const Vec& u, const Vec& p, const Vec& w);

/// ∂A/∂p_k by a central difference of A in p_k (step ε^(1/3)·max(1, |p_k|)).
Mat jacobian_param_derivative(const System& sys, const Vec& u, const Vec& p, int k);

}  // namespace cont
