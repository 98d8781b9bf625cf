// Gauss–Legendre nodes by Newton's method on P_n (Abramowitz & Stegun 25.4.29), from the
// asymptotic guess cos(π(i − ¼)/(n + ½)); the three-term recurrence gives P_n and P_n′.
#include "models/hgw/quadrature.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace models::hgw {

GaussLegendre gauss_legendre(int n, double lo, double hi) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: n must be >= 1");
  GaussLegendre q;
  q.nodes.resize(n);
  q.weights.resize(n);
  const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;  // P_0, P_1
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);  // P_n′ from P_n and P_{n−1}
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // Recompute P_n′ at the converged node for the weight 2/((1 − x²) P_n′²).
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = (n == 1) ? 1.0 : n * (x * p1 - p0) / (x * x - 1.0);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    // x is the i-th largest root; store ascending.
    q.nodes[n - 1 - i] = mid + half * x;
    q.nodes[i] = mid - half * x;
    q.weights[n - 1 - i] = half * w;
    q.weights[i] = half * w;
  }
  return q;
}

GaussLegendre gauss_legendre_unit(int n) { return gauss_legendre(n, 0.0, 1.0); }

}  // namespace models::hgw
