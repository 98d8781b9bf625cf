// Closed-form two-parameter problems with exactly known fold and Hopf curves and
// codimension-2 points, for the curve follower's tests.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <cont/system.hpp>

namespace codim2problems {
using cont::CVecRef;
using cont::MatRef;
using cont::VecRef;

/// Cusp normal form x' = a + b x − x³ with a decoupled oscillator whose real part is b − 1/2:
///   fold curve a = ±2 (b/3)^{3/2}; cusp CP at (a, b) = (0, 0); on the fold curve the oscillator
///   crosses the imaginary axis at b = 1/2: zero-Hopf ZH at a = ±2 (1/6)^{3/2}.
struct CuspWithOscillator {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], z = u[2], a = p[0], b = p[1], m = b - 0.5;
    const double r2 = y * y + z * z;
    f[0] = a + b * x - x * x * x;
    f[1] = m * y - z - y * r2;
    f[2] = y + m * z - z * r2;
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double x = u[0], y = u[1], z = u[2], b = p[1], m = b - 0.5;
    J.setZero();
    J(0, 0) = b - 3 * x * x;
    J(1, 1) = m - 3 * y * y - z * z;
    J(1, 2) = -1 - 2 * y * z;
    J(2, 1) = 1 - 2 * y * z;
    J(2, 2) = m - y * y - 3 * z * z;
  }
};

/// Bogdanov–Takens normal form x' = y, y' = β1 + β2 x + x² − x y:
///   fold curve β1 = β2²/4 (x = −β2/2); Hopf curve β1 = 0, β2 < 0 (x = 0, ω² = −β2);
///   BT at (0, 0).
struct BogdanovTakens {
  std::vector<std::string> names{"beta1", "beta2"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1];
    f[0] = y;
    f[1] = p[0] + p[1] * x + x * x - x * y;
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double x = u[0], y = u[1];
    J << 0, 1, p[1] + 2 * x - y, -x;
  }
};

/// The Bogdanov–Takens normal form hidden in n dimensions: u = Q (x, y, w), w_i' = −(i + 1) w_i,
/// Q a fixed orthogonal matrix (a Householder reflection). Same curves and BT point as above.
struct BogdanovTakensEmbedded {
  int n = 100;
  std::vector<std::string> names{"beta1", "beta2"};
  cont::Vec h;  ///< Householder vector: Q = I − 2 h hᵀ
  explicit BogdanovTakensEmbedded(int n_) : n(n_), h(n_) {
    for (int i = 0; i < n; ++i) h[i] = std::sin(1.0 + 0.7 * i) + 0.3;
    h.normalize();
  }
  int dim() const { return n; }
  const std::vector<std::string>& param_names() const { return names; }
  cont::Vec reflect(const cont::Vec& v) const { return v - 2.0 * h.dot(v) * h; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const cont::Vec s = reflect(u);  // Q = Qᵀ = Q⁻¹
    cont::Vec g(n);
    const double x = s[0], y = s[1];
    g[0] = y;
    g[1] = p[0] + p[1] * x + x * x - x * y;
    for (int i = 2; i < n; ++i) g[i] = -(i + 1.0) * s[i];
    f = reflect(g);
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const cont::Vec s = reflect(u);
    cont::Mat D = cont::Mat::Zero(n, n);
    const double x = s[0], y = s[1];
    D(0, 1) = 1;
    D(1, 0) = p[1] + 2 * x - y;
    D(1, 1) = -x;
    for (int i = 2; i < n; ++i) D(i, i) = -(i + 1.0);
    // Q D Q with Q = I − 2hhᵀ, in O(n²).
    const cont::Vec Dh = D * h, hD = D.transpose() * h;
    J = D - 2.0 * h * hD.transpose() - 2.0 * Dh * h.transpose() +
        4.0 * h.dot(Dh) * h * h.transpose();
  }
};

/// Bautin normal form in Cartesian coordinates, z = x + iy:
///   ż = (β1 + i) z + β2 z|z|² − z|z|⁴, with a decoupled stable third state.
/// Hopf curve β1 = 0 for all β2, l1 = 2β2/ω (Kuznetsov normalisation, ω = 1): GH at (0, 0).
/// Cycles |z|² = ρ with β1 + β2ρ − ρ² = 0: fold of cycles (LPC) curve β1 = −β2²/4 for β2 > 0,
/// with ρ = β2/2 and period 2π, born at GH.
struct Bautin {
  std::vector<std::string> names{"beta1", "beta2"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    const double g = p[0] + p[1] * r2 - r2 * r2;
    f[0] = g * x - y;
    f[1] = x + g * y;
    f[2] = -u[2];
  }
};

/// Two oscillators (and a real mode) with real parts a − b², a + b − 1 and a real eigenvalue
/// 2a + b − 2, coupled by cubic terms:
///   Hopf curve 1: a = b²; along it pair 2 crosses at b² + b − 1 = 0 (double Hopf HH at
///   b = (√5 − 1)/2, a = b²), and the real eigenvalue at 2b² + b − 2 = 0 (zero-Hopf ZH at
///   b = (√17 − 1)/4, a = b²).
struct DoubleHopf {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 5; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double a = p[0], b = p[1];
    const double m1 = a - b * b, m2 = a + b - 1.0, m3 = 2 * a + b - 2.0;
    const double r1 = u[0] * u[0] + u[1] * u[1], r2 = u[2] * u[2] + u[3] * u[3];
    f[0] = m1 * u[0] - 1.0 * u[1] - u[0] * (r1 + 0.5 * r2);
    f[1] = 1.0 * u[0] + m1 * u[1] - u[1] * (r1 + 0.5 * r2);
    f[2] = m2 * u[2] - 2.3 * u[3] - u[2] * (r2 - 0.3 * r1);
    f[3] = 2.3 * u[2] + m2 * u[3] - u[3] * (r2 - 0.3 * r1);
    f[4] = m3 * u[4] - u[4] * u[4] * u[4] + 0.2 * r1 * u[4];
  }
};

}  // namespace codim2problems
