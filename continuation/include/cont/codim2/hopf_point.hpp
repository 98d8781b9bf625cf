// A Hopf point at fixed design parameters and its sensitivities: what flutter-margin design
// optimisation needs. The point solves the square Hopf system (one free parameter, e.g. the
// speed); by the implicit function theorem dz/dθ = −G_z⁻¹ ∂G/∂θ for any other parameter θ.
#pragma once
#include <string>
#include <vector>

#include "cont/system.hpp"

namespace cont {

struct HopfPoint {
  Vec u;
  double p = std::nan("");      ///< the free parameter (the flutter speed)
  double omega = std::nan("");
  double l1 = std::nan("");     ///< first Lyapunov coefficient (Kuznetsov): < 0 supercritical
  CVec q;                       ///< A q = iωq, |q| = 1
  bool converged = false;
  int iterations = 0;
  std::string reason;           ///< why Newton failed, when it did
};

/// Newton on the square Hopf system from a guess (u0, p0, ω0, q0) — e.g. an HB of a diagram,
/// or the previous optimisation iterate. Converges when |Δz|∞ ≤ tol·max(1, |z|∞).
HopfPoint refine_hopf_point(std::shared_ptr<const System> sys, const Vec& params, int free,
                            const Vec& u0, double p0, double omega0, const CVec& q0,
                            double tol = 1e-11, int max_iterations = 20);

struct HopfSensitivity {
  Vec dp;      ///< dp_free/dθ_k, one entry per design parameter
  Vec domega;  ///< dω/dθ_k
};

/// Sensitivities of a converged Hopf point with respect to parameters `design` (indices).
HopfSensitivity hopf_sensitivity(std::shared_ptr<const System> sys, const Vec& params, int free,
                                 const HopfPoint& hp, const std::vector<int>& design);

}  // namespace cont
