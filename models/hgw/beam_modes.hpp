// Assumed-mode shapes of the Ritz reduction (hgw-model.md §b), in the nondimensional span ξ = s/L.
//
// Bending (v and w): clamped-free Euler–Bernoulli modes
//   X_i(ξ) = cosh λ_iξ − cos λ_iξ − σ_i (sinh λ_iξ − sin λ_iξ),  cos λ cosh λ = −1,
//   σ_i = (sinh λ_i − sin λ_i)/(cosh λ_i + cos λ_i);  X_i(1) = ±2, ∫₀¹ X_i X_j dξ = δ_ij.
// Torsion (φ): Φ_i(ξ) = sin((2i − 1)πξ/2),  ∫₀¹ Φ_i Φ_j dξ = δ_ij / 2.
// Physical derivatives follow by the chain rule: d/ds = (1/L) d/dξ.
#pragma once

namespace models::hgw {

/// λ_i, the i-th root (i = 1, 2, …) of cos λ cosh λ = −1: 1.8751, 4.6941, 7.8548, …
double clamped_free_root(int i);

/// d^k X_i / dξ^k at ξ ∈ [0, 1] (k = 0..4). Evaluated in a form without the catastrophic
/// cancellation of cosh − σ sinh, so high modes (λ ≫ 20) stay accurate.
double clamped_free_mode(int i, double xi, int k = 0);

/// d^k Φ_i / dξ^k at ξ, Φ_i = sin((2i − 1)πξ/2).
double torsion_mode(int i, double xi, int k = 0);

}  // namespace models::hgw
