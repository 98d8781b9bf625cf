#include "cont/po/period_doubling.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cont/po/floquet.hpp"

namespace cont::po {

namespace {
/// A located PD point's multiplier is −1 to the location tolerance; this only guards against a
/// call at a point that is not a PD (the next multiplier is then typically O(1) away).
constexpr double kNearMinusOne = 0.05;
}  // namespace

PeriodicStart start_from_period_doubling(const PeriodicProblem& prob, const Orbit& o,
                                         const std::string& label) {
  const int n = prob.n(), m = o.m, N = o.intervals();
  const auto cond = condense(prob.linearize(o, true), n, m);
  // The multiplier −1 from the periodic QZ (accurate whatever the other multipliers' size), and
  // its eigenfunction from the periodic chain itself: propagating v0 through the interval
  // transition matrices would amplify every error in an unstable direction (e^36 for a strongly
  // unstable cycle).
  const FloquetResult f = floquet_multipliers(cond, n);
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; f.ok && i < f.multipliers.size(); ++i) {
    const double e = std::abs(f.multipliers[i] - Complex(-1.0, 0.0));
    if (e < d) d = e, best = i;
  }
  if (best < 0 || d > kNearMinusOne || f.multipliers[best].imag() != 0.0)
    throw std::runtime_error("period doubling: no Floquet multiplier near -1");
  const Mat Umesh = floquet_eigenfunction(cond, n, f.multipliers[best].real());
  if (Umesh.size() == 0) throw std::runtime_error("period doubling: the eigenfunction of -1 failed");
  Mat V(n, o.nodes());
  for (int j = 0; j < N; ++j) {
    const auto a = Umesh.col(j), b = Umesh.col(j + 1);
    V.col(j * m) = a;
    if (m > 1) {
      const Vec c = cond[j].Ca * a + cond[j].Cb * b;
      for (int k = 1; k < m; ++k) V.col(j * m + k) = c.segment((k - 1) * n, n);
    }
  }
  V.col(N * m) = Umesh.col(N);  // ≈ −u_0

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
