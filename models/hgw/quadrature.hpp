// Gauss–Legendre quadrature on the unit interval [0, 1] (the nondimensional span ξ = s/L).
#pragma once
#include <vector>

namespace models::hgw {

/// Nodes ξ_g and weights w_g with ∫₀¹ f dξ ≈ Σ_g w_g f(ξ_g); exact for polynomials of degree
/// ≤ 2n − 1. Nodes ascending. Throws std::invalid_argument for n < 1.
struct GaussLegendre {
  std::vector<double> nodes;
  std::vector<double> weights;
};
GaussLegendre gauss_legendre_unit(int n);

/// The same rule mapped to [lo, hi].
GaussLegendre gauss_legendre(int n, double lo, double hi);

}  // namespace models::hgw
