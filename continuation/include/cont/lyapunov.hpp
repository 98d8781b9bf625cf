// First Lyapunov coefficient of a Hopf point (Kuznetsov, "Elements of Applied Bifurcation
// Theory", 3rd ed., §3.5 and §10.2, eq. (10.53)):
//   l1 = 1/(2ω) Re[ ⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iωI − A)⁻¹B(q,q))⟩ ]
// with A q = iωq, Aᵀp = −iωp, ⟨q, q⟩ = 1, ⟨p, q⟩ = 1, ⟨a, b⟩ = āᵀb. l1 < 0: supercritical
// (stable limit cycles are born), l1 > 0: subcritical. Scaling q by k scales l1 by |k|², so the
// normalisation ⟨q, q⟩ = 1 is part of the definition (MatCont's and mission.md's).
#pragma once
#include "cont/system.hpp"

namespace cont {

struct LyapunovResult {
  double l1 = std::nan("");
  double omega = std::nan("");
  CVec q;  ///< right critical eigenvector, |q| = 1
  CVec p;  ///< adjoint eigenvector, ⟨p, q⟩ = 1
  Derivative derivatives = Derivative::exact;  ///< exact when the model gives B and C
};

/// l1 at an equilibrium u (f(u, params) = 0) with critical eigenvalue iω and eigenvector guess q0.
LyapunovResult first_lyapunov_coefficient(const System& sys, const Vec& u, const Vec& params,
                                          double omega, const CVec& q0);

/// Complex extension of the real symmetric bilinear form B(a, b) = D²f[a, b].
CVec bilinear(const System& sys, const Vec& u, const Vec& params, const CVec& a, const CVec& b);
/// Complex extension of the real symmetric trilinear form C(a, b, c) = D³f[a, b, c].
CVec trilinear(const System& sys, const Vec& u, const Vec& params, const CVec& a, const CVec& b,
               const CVec& c);

/// "supercritical" / "subcritical" / "degenerate" (|l1| below a numerical-zero threshold).
std::string criticality(double l1, double zero_threshold);

}  // namespace cont
