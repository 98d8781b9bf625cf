// The benchmarks' scalable periodic problem: a chain of diffusively coupled Hopf normal-form
// (Stuart–Landau) oscillators with a generic first Hopf point and a sparse Jacobian.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include <cont/types.hpp>

namespace bench {
using cont::CVecRef;
using cont::MatRef;
using cont::VecRef;

/// K = n/2 oscillators z_k = x_k + i y_k on a line with free ends:
///   z_k' = (μ − a_k + i ω_k) z_k − (1 + i c)|z_k|² z_k + d (z_{k−1} − 2 z_k + z_{k+1}).
/// The damping a_k and frequency ω_k grow along the chain so that one mode crosses first (a
/// generic, isolated Hopf point); the coupling is strong enough that the chain stays
/// synchronised (no torus points on the first 100 rows: the branch cost is that of its steps).
/// The Jacobian has 4 nonzeros per row or fewer.
struct OscillatorChain {
  int K;
  double c = 0.0, d = 1.0;
  std::vector<std::string> names{"mu"};
  explicit OscillatorChain(int n) : K(n / 2) {}
  double a(int k) const { return 2.0 * k / std::max(1, K - 1); }
  double w(int k) const { return 1.0 + 0.1 * k / std::max(1, K - 1); }
  int dim() const { return 2 * K; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    for (int k = 0; k < K; ++k) {
      const double x = u[2 * k], y = u[2 * k + 1], r2 = x * x + y * y, g = p[0] - a(k) - r2;
      f[2 * k] = g * x - (w(k) - c * r2) * y;
      f[2 * k + 1] = (w(k) - c * r2) * x + g * y;
      for (int s = 0; s < 2; ++s) {
        const double l = k > 0 ? u[2 * (k - 1) + s] : u[2 * k + s];  // free end: zero flux
        const double r = k < K - 1 ? u[2 * (k + 1) + s] : u[2 * k + s];
        f[2 * k + s] += d * (l - 2 * u[2 * k + s] + r);
      }
    }
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    J.setZero();
    for (int k = 0; k < K; ++k) {
      const double x = u[2 * k], y = u[2 * k + 1], r2 = x * x + y * y, g = p[0] - a(k) - r2;
      const int i = 2 * k;
      J(i, i) = g - 2 * x * x + 2 * c * x * y;
      J(i, i + 1) = -2 * x * y - w(k) + c * r2 + 2 * c * y * y;
      J(i + 1, i) = w(k) - c * r2 - 2 * c * x * x - 2 * x * y;
      J(i + 1, i + 1) = g - 2 * y * y - 2 * c * x * y;
      for (int s = 0; s < 2; ++s) {
        J(i + s, i + s) -= d * ((k > 0) + (k < K - 1));
        if (k > 0) J(i + s, i - 2 + s) += d;
        if (k < K - 1) J(i + s, i + 2 + s) += d;
      }
    }
  }
  void param_derivative(CVecRef u, CVecRef, int, VecRef df) const { df = u; }
};

}  // namespace bench
