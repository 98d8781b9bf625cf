// Periodic orbits in orthogonal-collocation form (de Boor & Swartz 1973; AUTO's IPS = 2).
//
// Time is scaled to t ∈ [0, 1] so u' = T f(u, p) with the period T an unknown. The mesh
// 0 = t_0 < … < t_N = 1 has N = NTST intervals; on interval j the orbit is the polynomial of
// degree m = NCOL through the m + 1 equidistant nodes t_j + (k/m) h_j, k = 0..m (node m of one
// interval is node 0 of the next). Collocation holds at the m Gauss–Legendre points of each
// interval; integrals over the period use the same Gauss rule.
#pragma once
#include "cont/types.hpp"

namespace cont::po {

/// Tables of degree-m collocation on the reference interval s ∈ [0, 1].
struct CollocationScheme {
  explicit CollocationScheme(int m);
  int m;
  Vec z;  ///< Gauss–Legendre points (m)
  Vec w;  ///< Gauss–Legendre weights (m), summing to 1
  Mat L;  ///< L(i, k) = ℓ_k(z_i): Lagrange basis on the nodes k/m (m × (m+1))
  Mat D;  ///< D(i, k) = ℓ_k'(z_i) (d/ds on the reference interval)
  /// Basis values ℓ_k(s) and derivatives ℓ_k'(s), k = 0..m.
  Vec basis(double s) const;
  Vec basis_derivative(double s) const;
};

/// A periodic orbit: node values, period and the free parameter.
struct Orbit {
  Vec mesh;      ///< t_0 = 0 < … < t_N = 1
  int m = 4;     ///< collocation degree (NCOL)
  Mat U;         ///< n × (N m + 1): column j·m + k is u at t_j + (k/m) h_j
  double T = 0;  ///< period
  double p = 0;  ///< free parameter

  int n() const { return static_cast<int>(U.rows()); }
  int intervals() const { return static_cast<int>(mesh.size()) - 1; }
  double h(int j) const { return mesh[j + 1] - mesh[j]; }
  int nodes() const { return static_cast<int>(U.cols()); }
  /// Number of unknowns n(Nm + 1) + 2 when flattened as [vec(U); T; p].
  int size() const { return n() * nodes() + 2; }
  Vec flatten() const;
  void unflatten(const Vec& y);
};

/// u(t) for t ∈ [0, 1] (periodic extension), from the interval's polynomial.
Vec evaluate(const Orbit& o, const CollocationScheme& cs, double t);
/// u(t) at the Gauss points of every interval: n × (N m), column j·m + i.
Mat at_gauss_points(const Orbit& o, const CollocationScheme& cs);
/// du/dt (scaled time) at the Gauss points: n × (N m).
Mat derivative_at_gauss_points(const Orbit& o, const CollocationScheme& cs);
/// Coefficients W (n × nodes) with ∫₀¹ u(t)·v(t) dt = Σ_nodes W(:, c)·U(:, c), for v given at the
/// Gauss points (n × N m).
Mat integral_weights(const Orbit& o, const CollocationScheme& cs, const Mat& v_gauss);
/// ∫₀¹ u·v dt for two orbits on the same mesh (their U parts).
double inner(const Orbit& a, const Orbit& b, const CollocationScheme& cs);
/// The same orbit on another mesh (values interpolated from the old polynomials).
Orbit remesh(const Orbit& o, const CollocationScheme& cs, const Vec& new_mesh);
/// Uniform mesh with N intervals.
Vec uniform_mesh(int N);
/// Samples per interval for min/max and plots: the orbit at `per_interval` equal sub-steps.
Mat sample(const Orbit& o, const CollocationScheme& cs, int per_interval, Vec* times = nullptr);

}  // namespace cont::po
