// Closed-form test problems for the continuation engine, each with exact special points.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <cont/system.hpp>

namespace testproblems {
using cont::CVecRef;
using cont::MatRef;
using cont::VecRef;

/// f = −p − x²: equilibria x = ±√(−p) for p ≤ 0, fold (LP) at p = 0, x = 0; stable for x > 0.
struct Fold {
  std::vector<std::string> names{"p"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const { f[0] = -p[0] - x[0] * x[0]; }
};

/// f = p x − x²: transcritical BP at (0, 0); branches x = 0 and x = p.
struct Transcritical {
  std::vector<std::string> names{"p"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const { f[0] = p[0] * x[0] - x[0] * x[0]; }
  void jacobian(CVecRef x, CVecRef p, MatRef J) const { J(0, 0) = p[0] - 2 * x[0]; }
};

/// Supercritical pitchfork with a shifted parameter: f = (p − c) x − x³, plus a stable
/// second state y' = −y (so n = 2). BP at p = c; emanating branches x = ±√(p − c).
struct Pitchfork {
  double c = 0.3;
  std::vector<std::string> names{"p"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const {
    f[0] = (p[0] - c) * x[0] - x[0] * x[0] * x[0];
    f[1] = -x[1];
  }
};

/// Hopf normal form in Cartesian coordinates, with a third decoupled stable state:
///   x' = (μ − μ0) x − ω y + σ x (x² + y²),  y' = ω x + (μ − μ0) y + σ y (x² + y²),  z' = −z.
/// Hopf at μ = μ0 with frequency ω. With ⟨q, q⟩ = 1, q = (1, −i, 0)/√2, the complex coordinate
/// is w = x + iy = √2 z, so ż = iωz + 2σ z|z|² and l1 = Re(c1)/ω = 2σ/ω exactly.
struct HopfNormalForm {
  double mu0 = 0.5, omega = 2.0, sigma = -1.0;
  std::vector<std::string> names{"mu"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y, m = p[0] - mu0;
    f[0] = m * x - omega * y + sigma * x * r2;
    f[1] = omega * x + m * y + sigma * y * r2;
    f[2] = -u[2];
  }
};

/// Brusselator: x' = a − (b + 1)x + x²y, y' = bx − x²y. Equilibrium (a, b/a); Hopf at b = 1 + a²,
/// ω = a. l1 (Kuznetsov normalisation) is checked against the closed-form derivative route.
struct Brusselator {
  std::vector<std::string> names{"a", "b"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], a = p[0], b = p[1];
    f[0] = a - (b + 1) * x + x * x * y;
    f[1] = b * x - x * x * y;
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double x = u[0], y = u[1], b = p[1];
    J << -(b + 1) + 2 * x * y, x * x, b - 2 * x * y, -x * x;
  }
  void second_derivative(CVecRef u, CVecRef, CVecRef a, CVecRef c, VecRef out) const {
    // f1 = … + x²y: D² = 2y·a_x c_x + 2x(a_x c_y + a_y c_x); f2 = −that.
    const double x = u[0], y = u[1];
    const double v = 2 * y * a[0] * c[0] + 2 * x * (a[0] * c[1] + a[1] * c[0]);
    out << v, -v;
  }
  void third_derivative(CVecRef, CVecRef, CVecRef a, CVecRef b, CVecRef c, VecRef out) const {
    const double v = 2 * (a[0] * b[0] * c[1] + a[0] * b[1] * c[0] + a[1] * b[0] * c[0]);
    out << v, -v;
  }
};

/// Three states with two Hopf points: a Hopf normal-form pair whose linear growth rate is
/// (μ − 1)(3 − μ)·(−1) … i.e. g(μ) = −(μ − 1)(μ − 3): unstable for 1 < μ < 3. Hopf at μ = 1 and 3,
/// ω = 1 + μ/2 (1.5 and 2.5), l1 = 2σ/ω; the third state z' = −z + x² is slaved (shifts nothing
/// at the equilibrium u = 0 but gives B ≠ 0).
struct TwoHopf {
  double sigma = -1.0;
  std::vector<std::string> names{"mu"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], mu = p[0], r2 = x * x + y * y;
    const double g = (mu - 1.0) * (3.0 - mu), w = 1.0 + 0.5 * mu;
    f[0] = g * x - w * y + sigma * x * r2;
    f[1] = w * x + g * y + sigma * y * r2;
    f[2] = -u[2] + x * x;
  }
};

}  // namespace testproblems

namespace testproblems {
/// Linear saddle whose trace crosses zero at p = 0.5 with real eigenvalues of opposite sign:
/// J = [[p, 1], [2, −0.5]], det = −0.5p − 2 < 0. A neutral saddle (λ1 + λ2 = 0), not a Hopf
/// point: a bialternate-product test vanishes there, the count of unstable eigenvalues does not
/// change.
struct NeutralSaddle {
  std::vector<std::string> names{"p"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = p[0] * u[0] + u[1];
    f[1] = 2.0 * u[0] - 0.5 * u[1];
  }
};

/// A Hopf pair crossing at p = 0.5 (Re λ = p − 0.5, ω = 2) and a weakly damped pair
/// (Re λ = −1e-4, ω = 6) that is nearer the axis than the crossing pair just past the crossing:
/// a test that follows only the eigenvalue nearest the axis misses the Hopf point with large
/// steps (the AUTO-07p trap of hgw-model.md).
struct HiddenHopf {
  std::vector<std::string> names{"p"};
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double g = p[0] - 0.5, r2 = u[0] * u[0] + u[1] * u[1];
    f[0] = g * u[0] - 2.0 * u[1] - u[0] * r2;
    f[1] = 2.0 * u[0] + g * u[1] - u[1] * r2;
    f[2] = -1e-4 * u[2] - 6.0 * u[3];
    f[3] = 6.0 * u[2] - 1e-4 * u[3];
  }
};
}  // namespace testproblems

namespace testproblems {
/// Bautin-type normal form: r' = r(μ + r² − r⁴), θ' = ω. Subcritical Hopf at μ = 0; the cycles
/// μ = r⁴ − r² fold (LPC) at r² = 1/2, μ = −1/4, where they become stable.
struct Bautin {
  double omega = 1.5;
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y, g = p[0] + r2 - r2 * r2;
    f[0] = g * x - omega * y;
    f[1] = omega * x + g * y;
  }
};

/// A fixed cycle (x, y) on the unit circle (radial rate 1 − r²) with transverse dynamics (a, b)
/// that rotate by half a turn per period: the monodromy there is −e^{diag(λ1, λ2)T}, so with
/// λ1 = p − 0.3 a multiplier crosses −1 at p = 0.3 exactly (period doubling). With mode
/// "torus" the transverse pair instead rotates at α: multipliers e^{(p − 0.3 ± iα)T}, a torus
/// (NS) point at p = 0.3.
struct TransverseCycle {
  bool torus = false;
  /// l1 = 2.5(p − 0.3)(0.7 − p) instead of p − 0.3: the multiplier crosses −1 again at p = 0.7,
  /// and the doubled orbit (radius √l1) joins the two PD points.
  bool loop = false;
  double omega = 2.0, alpha = 1.3;
  std::vector<std::string> names{"p"};
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], a = u[2], b = u[3], r2 = x * x + y * y, r = std::sqrt(r2);
    f[0] = (1 - r2) * x - omega * y;
    f[1] = omega * x + (1 - r2) * y;
    const double l1 = loop ? 2.5 * (p[0] - 0.3) * (0.7 - p[0]) : p[0] - 0.3, l2 = -1.0;
    if (torus) {
      f[2] = l1 * a - alpha * b;
      f[3] = alpha * a + l1 * b;
      return;
    }
    const double c = x / r, s = y / r, avg = 0.5 * (l1 + l2), dif = 0.5 * (l1 - l2);
    // −(a² + b²)(a, b) saturates the doubled orbit: in the half-rotating frame ċ = diag(λ)c − |c|²c,
    // so past p = 0.3 the period-2T orbit has transverse radius √(p − 0.3) exactly.
    const double sat = a * a + b * b;
    f[2] = -0.5 * omega * b + (avg + dif * c) * a + dif * s * b - sat * a;
    f[3] = 0.5 * omega * a + dif * s * a + (avg - dif * c) * b - sat * b;
  }
};
}  // namespace testproblems
