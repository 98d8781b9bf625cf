// Test systems for cont::integrate with closed-form or known solutions.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <cont/system.hpp>

namespace testsystems {
using cont::CVecRef;
using cont::MatRef;
using cont::VecRef;

/// x' = v, v' = −ω² x: x = x0 cos ωt + (v0/ω) sin ωt.
struct LinearOscillator {
  std::vector<std::string> names{"omega"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = -p[0] * p[0] * u[0];
  }
  void jacobian(CVecRef, CVecRef p, MatRef J) const {
    J << 0.0, 1.0, -p[0] * p[0], 0.0;
  }
};

/// x' = −x + c y, y' = −2y: y = y0 e^{−2t}, x = (x0 + c y0) e^{−t} − c y0 e^{−2t}. No Jacobian:
/// exercises the System's finite-difference default.
struct LinearDecay {
  std::vector<std::string> names{"c"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = -u[0] + p[0] * u[1];
    f[1] = -2.0 * u[1];
  }
};

/// Hopf normal form x' = μx − ωy + σx r², y' = ωx + μy + σy r² (σ < 0 < μ): a stable circle of
/// radius √(−μ/σ) run through with period 2π/ω. p = (μ, ω, σ).
struct Hopf {
  std::vector<std::string> names{"mu", "omega", "sigma"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    f[0] = p[0] * x - p[1] * y + p[2] * x * r2;
    f[1] = p[1] * x + p[0] * y + p[2] * y * r2;
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    J(0, 0) = p[0] + p[2] * (r2 + 2 * x * x);
    J(0, 1) = -p[1] + 2 * p[2] * x * y;
    J(1, 0) = p[1] + 2 * p[2] * x * y;
    J(1, 1) = p[0] + p[2] * (r2 + 2 * y * y);
  }
};

/// Undamped Duffing oscillator x'' = −x − β x³: E = v²/2 + x²/2 + β x⁴/4 is conserved.
struct Duffing {
  std::vector<std::string> names{"beta"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = -u[0] - p[0] * u[0] * u[0] * u[0];
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    J << 0.0, 1.0, -1.0 - 3.0 * p[0] * u[0] * u[0], 0.0;
  }
  static double energy(CVecRef u, double beta) {
    return 0.5 * u[1] * u[1] + 0.5 * u[0] * u[0] + 0.25 * beta * std::pow(u[0], 4);
  }
};

/// Robertson's chemical kinetics (stiff): y1' = −0.04 y1 + 1e4 y2 y3,
/// y2' = 0.04 y1 − 1e4 y2 y3 − 3e7 y2², y3' = 3e7 y2². Exact Jacobian.
struct Robertson {
  std::vector<std::string> names{};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef y, CVecRef, VecRef f) const {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
  }
  void jacobian(CVecRef y, CVecRef, MatRef J) const {
    J << -0.04, 1e4 * y[2], 1e4 * y[1],
         0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1],
         0.0, 6e7 * y[1], 0.0;
  }
};

/// Van der Pol x'' = μ(1 − x²)x' − x, stiff for large μ. Exact Jacobian.
struct VanDerPol {
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = p[0] * (1 - u[0] * u[0]) * u[1] - u[0];
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    J << 0.0, 1.0, -2.0 * p[0] * u[0] * u[1] - 1.0, p[0] * (1 - u[0] * u[0]);
  }
};

/// x' = 1, y' = √(1 − x): f is NaN once x > 1, i.e. for t > 1 from x(0) = 0.
struct Cliff {
  std::vector<std::string> names{};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef, VecRef f) const {
    f[0] = 1.0;
    f[1] = std::sqrt(1.0 - u[0]);
  }
};

/// f = NaN everywhere.
struct AlwaysNaN {
  std::vector<std::string> names{};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef, CVecRef, VecRef f) const { f[0] = std::numeric_limits<double>::quiet_NaN(); }
};

/// x' = x²: blows up at t = 1/x0.
struct BlowUp {
  std::vector<std::string> names{};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef, VecRef f) const { f[0] = u[0] * u[0]; }
  void jacobian(CVecRef u, CVecRef, MatRef J) const { J(0, 0) = 2 * u[0]; }
};

}  // namespace testsystems
