// Strain energy of the inextensional flexure–flexure–torsion beam to 4th order (hgw-model.md §a)
// and its partial derivatives with respect to the curvature-level fields, per unit span.
//
// Fields at a span station (physical derivatives, d/ds): v1 = v′, v2 = v″, w1 = w′, w2 = w″,
// ph = φ, ph1 = φ′. With Δ = D_η − D_ζ:
//   U = ½D_ξφ′² + ½D_ηw″² + ½D_ζv″² + D_ξφ′v″w′ − Δv″w″φ + ½Δ(v″² − w″²)φ²
//     + ½D_ξv″²w′² + ½D_ηw′²w″² + ½D_ζ(v′²v″² + 2v′w′v″w″)      [N·m/m]
// The generalized stiffness force of mode X_j is ∫ (∂U/∂v′ X_j′ + ∂U/∂v″ X_j″) ds, etc. Every
// term is kept exactly as written (the Δ terms nearly cancel after static condensation of w at
// β_η = 144, §b "Numerical warning").
#pragma once

namespace models::hgw {

template <class S>
struct StrainPartials {
  S v1, v2, w1, w2, ph, ph1;  ///< ∂U/∂v′, ∂U/∂v″, ∂U/∂w′, ∂U/∂w″, ∂U/∂φ, ∂U/∂φ′
};

/// ∂U/∂(field) at one station; stiffnesses in N·m².
template <class S>
StrainPartials<S> strain_partials(double Dz, double De, double Dx, const S& v1, const S& v2,
                                  const S& w1, const S& w2, const S& ph, const S& ph1) {
  const double Dd = De - Dz;
  const S rho_xi = ph1 + v2 * w1;       // torsional curvature ρ_ξ = φ′ + v″w′
  const S shear = v1 * v2 + w1 * w2;    // v′v″ + w′w″
  StrainPartials<S> d;
  d.ph1 = Dx * rho_xi;
  d.ph = Dd * ((v2 * v2 - w2 * w2) * ph - v2 * w2);
  d.v1 = Dz * v2 * shear;
  d.v2 = Dz * v2 + Dx * w1 * rho_xi + Dd * ph * (v2 * ph - w2) + Dz * v1 * shear;
  d.w1 = Dx * v2 * rho_xi + De * w1 * w2 * w2 + Dz * v1 * v2 * w2;
  d.w2 = De * w2 - Dd * ph * (v2 + w2 * ph) + De * w1 * w1 * w2 + Dz * v1 * w1 * v2;
  return d;
}

/// The strain-energy density U itself (used for energies and tests, not by the equations).
inline double strain_density(double Dz, double De, double Dx, double v1, double v2, double w1,
                             double w2, double ph, double ph1) {
  const double Dd = De - Dz;
  return 0.5 * Dx * ph1 * ph1 + 0.5 * De * w2 * w2 + 0.5 * Dz * v2 * v2 + Dx * ph1 * v2 * w1 -
         Dd * v2 * w2 * ph + 0.5 * Dd * (v2 * v2 - w2 * w2) * ph * ph + 0.5 * Dx * v2 * v2 * w1 * w1 +
         0.5 * De * w1 * w1 * w2 * w2 + 0.5 * Dz * (v1 * v1 * v2 * v2 + 2.0 * v1 * w1 * v2 * w2);
}

}  // namespace models::hgw
