// Dense LDLᵀ factorisation and solve for a small symmetric positive-definite matrix, templated on
// the scalar so that the same code runs on double, Dual<K> and Taylor<N> (no square roots: the
// derivatives of M(q)⁻¹r come out exactly). Used to solve M(q) q̈ = r at every evaluation.
#pragma once

namespace models::hgw {

/// A (n×n, row-major, lower triangle read) is overwritten by L (strict lower) and D (diagonal);
/// r (n) is overwritten by A⁻¹r. No pivoting: A must be SPD (the mass matrix is).
template <class S>
void ldlt_solve_in_place(S* A, int n, S* r) {
  for (int i = 0; i < n; ++i) {
    S* Ai = A + i * n;
    for (int j = 0; j < i; ++j) {
      const S* Aj = A + j * n;
      S s = Ai[j];
      for (int k = 0; k < j; ++k) s -= Ai[k] * Aj[k] * A[k * n + k];
      Ai[j] = s / Aj[j];
    }
    S d = Ai[i];
    for (int k = 0; k < i; ++k) d -= Ai[k] * Ai[k] * A[k * n + k];
    Ai[i] = d;
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < i; ++k) r[i] -= A[i * n + k] * r[k];
  for (int i = 0; i < n; ++i) r[i] /= A[i * n + i];
  for (int i = n - 1; i >= 0; --i)
    for (int k = i + 1; k < n; ++k) r[i] -= A[k * n + i] * r[k];
}

}  // namespace models::hgw
