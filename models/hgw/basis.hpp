// The assumed modes tabulated at the spanwise Gauss points, in ξ = s/L, once per model instance.
//
// Everything here is independent of the continuable parameters (L, stiffness, …): physical
// derivatives are X′ = X_ξ/L, X″ = X_ξξ/L², and ∫₀ᴸ f ds = L Σ_g w_g f(ξ_g), applied at
// evaluation time. All spanwise integrals use this one rule (hgw-model.md §b: "the same
// quadrature for all terms"), except the inner axial integrals Â below, which are exact.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace models::hgw {

struct ModalBasis {
  int nv = 0, nw = 0, nphi = 0;  ///< modes per field
  int nb = 0;                    ///< bending modes tabulated: max(nv, nw)
  int ng = 0;                    ///< quadrature points
  std::vector<double> xi, w;     ///< nodes and weights on [0, 1]
  /// Bending modes, row-major [g·nb + j]: X_j, dX_j/dξ, d²X_j/dξ² at ξ_g.
  std::vector<double> X, Xs, Xss;
  /// Torsion modes [g·nphi + i]: Φ_i, dΦ_i/dξ at ξ_g.
  std::vector<double> P, Ps;
  /// Â_jk(ξ_g) = ∫₀^ξg X_j′X_k′ dξ′ (ξ-derivatives), [g·nb·nb + j·nb + k]. The axial shortening
  /// is u(s) = −½ Σ q_j q_k Â_jk(ξ)/L (hgw-model.md §b, A_jk = Â_jk/L). Computed by a separate
  /// high-order Gauss rule on [0, ξ_g] to machine precision.
  std::vector<double> A;
  /// Integrals over [0, 1] by the same rule: ∫X_jX_k, ∫X_j′X_k′, ∫X_j″X_k″ (nb×nb), ∫X_jΦ_i
  /// (nb×nphi), ∫Φ_iΦ_k, ∫Φ_i′Φ_k′ (nphi×nphi); primes are ξ-derivatives.
  Eigen::MatrixXd XX, XsXs, XssXss, XP, PP, PsPs;
  /// Mode values at the monitor stations: X_j(½), X_j(1), Φ_i(1).
  Eigen::VectorXd X_mid, X_tip, P_tip;
};

/// Tabulates nv, nw, nphi modes at ng Gauss–Legendre points.
ModalBasis make_modal_basis(int nv, int nw, int nphi, int ng);

}  // namespace models::hgw
