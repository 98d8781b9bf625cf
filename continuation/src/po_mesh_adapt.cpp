#include "cont/po/mesh_adapt.hpp"

#include <cmath>
#include <vector>

namespace cont::po {
namespace {
/// Error density per interval, φ_j = |u^(m+1)|^(1/(m+1)) around interval j.
std::vector<double> density(const Orbit& o) {
  const int N = o.intervals(), m = o.m;
  std::vector<Vec> dm(N);
  for (int j = 0; j < N; ++j) {
    // m-th forward difference of the m + 1 nodes (spacing h/m) = h^m/m^m · u^(m).
    Mat diff = o.U.middleCols(j * m, m + 1);
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < m - k; ++c) diff.col(c) = diff.col(c + 1) - diff.col(c);
    dm[j] = diff.col(0) / std::pow(o.h(j) / m, m);
  }
  std::vector<double> jump(N);  // at mesh point j, between intervals j−1 and j (periodic)
  for (int j = 0; j < N; ++j) {
    const int jm = (j + N - 1) % N;
    jump[j] = (dm[j] - dm[jm]).lpNorm<Eigen::Infinity>() / (0.5 * (o.h(j) + o.h(jm)));
  }
  std::vector<double> phi(N);
  double big = 0.0;
  for (int j = 0; j < N; ++j) {
    phi[j] = std::pow(0.5 * (jump[j] + jump[(j + 1) % N]), 1.0 / (m + 1));
    big = std::max(big, phi[j]);
  }
  // A floor keeps intervals from growing without bound where the orbit is nearly polynomial.
  for (double& v : phi) v = std::max(v, 1e-2 * big + 1e-300);
  return phi;
}
}  // namespace

Vec adapted_mesh(const Orbit& o, int N) {
  const std::vector<double> phi = density(o);
  const int No = o.intervals();
  std::vector<double> F(No + 1, 0.0);
  for (int j = 0; j < No; ++j) F[j + 1] = F[j] + phi[j] * o.h(j);
  Vec mesh(N + 1);
  mesh[0] = 0.0;
  mesh[N] = 1.0;
  int j = 0;
  for (int k = 1; k < N; ++k) {
    const double target = F[No] * k / N;
    while (j < No - 1 && F[j + 1] < target) ++j;
    const double frac = (target - F[j]) / (F[j + 1] - F[j]);
    mesh[k] = o.mesh[j] + frac * o.h(j);
  }
  return mesh;
}

double mesh_error_spread(const Orbit& o) {
  const std::vector<double> phi = density(o);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int j = 0; j < o.intervals(); ++j) {
    const double e = phi[j] * o.h(j);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  return hi / lo;
}

}  // namespace cont::po
