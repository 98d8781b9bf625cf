#include "cont/po/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <numeric>

namespace cont::po {

FloquetResult floquet_multipliers(const std::vector<CondensedInterval>& cond, int n, const Vec* flow) {
  FloquetResult res;
  const int N = static_cast<int>(cond.size());
  if (N == 0) return res;
  Mat P = cond[0].A, S = cond[0].B;  // P u_0 + S u_1 = 0
  Mat stacked(2 * n, n), left(2 * n, n), right(2 * n, n);
  for (int j = 1; j < N; ++j) {
    // [P S 0; 0 A_j B_j] in (u_0, u_j, u_{j+1}): eliminate u_j orthogonally.
    stacked << S, cond[j].A;
    left << P, Mat::Zero(n, n);
    right << Mat::Zero(n, n), cond[j].B;
    Eigen::HouseholderQR<Mat> qr(stacked);
    const auto Qt = qr.householderQ().transpose();
    left.applyOnTheLeft(Qt);
    right.applyOnTheLeft(Qt);
    P = left.bottomRows(n);
    S = right.bottomRows(n);
    // Rescale the pair: multipliers are invariant under row scaling, and this keeps the entries
    // of a long chain within floating-point range.
    const double scale = std::max(P.cwiseAbs().maxCoeff(), S.cwiseAbs().maxCoeff());
    if (scale > 0) {
      P /= scale;
      S /= scale;
    }
  }
  const bool with_vectors = flow && flow->norm() > 0;
  Eigen::GeneralizedEigenSolver<Mat> ges(P, Mat(-S), with_vectors);
  if (ges.info() != Eigen::Success) return res;
  const CVec alphas = ges.alphas();
  const Vec betas = ges.betas();
  CVec mu(n);
  for (int i = 0; i < n; ++i) {
    if (betas[i] == 0.0) mu[i] = Complex(std::numeric_limits<double>::infinity(), 0.0);
    else mu[i] = alphas[i] / betas[i];
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(mu[a]) > std::abs(mu[b]); });
  res.multipliers.resize(n);
  for (int i = 0; i < n; ++i) res.multipliers[i] = mu[order[i]];
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(res.multipliers[i] - 1.0);
    if (d < best) best = d, res.trivial = i;
  }
  if (with_vectors) {
    const CMat V = ges.eigenvectors();
    const CVec f = flow->cast<Complex>() / flow->norm();
    double align = -1.0;
    for (int i = 0; i < n; ++i) {
      const Complex z = res.multipliers[i];
      if (std::abs(z - 1.0) > 0.05) continue;
      const CVec v = V.col(order[i]);
      const double c = std::abs(v.dot(f)) / std::max(1e-300, v.norm());
      if (c > align) align = c, res.trivial = i;
    }
  }
  res.trivial_error = std::abs(res.multipliers[res.trivial] - 1.0);
  res.ok = true;
  return res;
}

int count_unstable_multipliers(const FloquetResult& f, double tol) {
  int k = 0;
  for (int i = 0; i < f.multipliers.size(); ++i)
    if (i != f.trivial && std::abs(f.multipliers[i]) > 1.0 + tol) ++k;
  return k;
}

}  // namespace cont::po
