#include "cont/po/period_doubling.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <stdexcept>

namespace cont::po {

PeriodicStart start_from_period_doubling(const PeriodicProblem& prob, const Orbit& o,
                                         const std::string& label) {
  const int n = prob.n(), m = o.m, N = o.intervals();
  const auto cond = condense(prob.linearize(o, true), n, m);
  // Interval transition matrices Φ_j = −B_j⁻¹A_j; the eigenvector of the monodromy for −1 is
  // propagated through them (it is a neutral direction, so the propagation is well behaved).
  std::vector<Mat> phi(N);
  Mat M = Mat::Identity(n, n);
  for (int j = 0; j < N; ++j) {
    phi[j] = -Eigen::PartialPivLU<Mat>(cond[j].B).solve(cond[j].A);
    M = phi[j] * M;
  }
  Eigen::EigenSolver<Mat> es(M);
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double e = std::abs(es.eigenvalues()[i] - Complex(-1.0, 0.0));
    if (e < d) d = e, best = i;
  }
  if (best < 0 || d > 0.05) throw std::runtime_error("period doubling: no Floquet multiplier near -1");
  Vec v0 = es.eigenvectors().col(best).real();
  v0.normalize();
  Mat V(n, o.nodes());
  Vec a = v0;
  for (int j = 0; j < N; ++j) {
    const Vec b = phi[j] * a;
    V.col(j * m) = a;
    if (m > 1) {
      const Vec c = cond[j].Ca * a + cond[j].Cb * b;
      for (int k = 1; k < m; ++k) V.col(j * m + k) = c.segment((k - 1) * n, n);
    }
    a = b;
  }
  V.col(N * m) = a;  // ≈ −v0

  PeriodicStart st;
  Orbit& d2 = st.orbit;
  d2.m = m;
  d2.mesh.resize(2 * N + 1);
  for (int j = 0; j <= N; ++j) {
    d2.mesh[j] = 0.5 * o.mesh[j];
    d2.mesh[N + j] = 0.5 + 0.5 * o.mesh[j];
  }
  d2.U.resize(n, 2 * N * m + 1);
  d2.U.leftCols(N * m + 1) = o.U;
  d2.U.rightCols(N * m) = o.U.rightCols(N * m);
  d2.T = 2.0 * o.T;
  d2.p = o.p;
  Orbit& t = st.tangent;
  t = d2;
  t.U.leftCols(N * m + 1) = V;
  t.U.rightCols(N * m) = -V.rightCols(N * m);
  t.T = 0.0;
  t.p = 0.0;
  t.U /= std::sqrt(prob.norm2(t));
  st.reference = d2;
  st.from = label;
  st.start_label = label;
  st.start_type = PointType::PD;
  return st;
}

}  // namespace cont::po
