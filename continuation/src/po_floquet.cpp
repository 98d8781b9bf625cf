#include "cont/po/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <numeric>

namespace cont::po {

namespace {
FloquetResult from_chain(const std::vector<CondensedInterval>& cond, int n, const Vec* flow, bool naive);
}  // namespace

FloquetResult floquet_multipliers(const std::vector<CondensedInterval>& cond, int n, const Vec* flow) {
  // The trivial multiplier is exactly 1 in theory: its computed distance from 1 measures the
  // accuracy. The orthogonal chain reduction is the stable route; where it has lost accuracy
  // (the reduced pencil can become nearly singular for large, strongly damped systems: measured
  // for n = 100 with multipliers down to 1e-17), the forward product of the interval transition
  // matrices, accurate for the multipliers of largest modulus, is computed too and the result
  // with the more accurate trivial multiplier is kept.
  FloquetResult chain = from_chain(cond, n, flow, false);
  if (chain.ok && chain.trivial_error <= 1e-6) return chain;
  FloquetResult product = from_chain(cond, n, flow, true);
  if (!chain.ok) return product;
  return product.ok && product.trivial_error < chain.trivial_error ? product : chain;
}

namespace {
FloquetResult from_chain(const std::vector<CondensedInterval>& cond, int n, const Vec* flow, bool naive) {
  FloquetResult res;
  const int N = static_cast<int>(cond.size());
  if (N == 0) return res;
  Mat P = cond[0].A, S = cond[0].B;  // P u_0 + S u_1 = 0
  Mat stacked(2 * n, n), left(2 * n, n), right(2 * n, n);
  if (naive) {  // u_N = M u_0 with M = Π_j (−B_j⁻¹ A_j): then P = −M, S = I
    Mat M = Mat::Identity(n, n);
    for (int j = 0; j < N; ++j) M = (-Eigen::PartialPivLU<Mat>(cond[j].B).solve(cond[j].A)) * M;
    P = -M;
    S = Mat::Identity(n, n);
  }
  for (int j = 1; j < N && !naive; ++j) {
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
  // The reduced relation P u_0 + S u_N = 0 leaves S well conditioned in practice (cond ~ 10 on
  // the test problems, n up to 100): then μ are the eigenvalues of M = −S⁻¹P (Hessenberg QR).
  // Eigen's real QZ, used only when S is nearly singular, loses accuracy on badly scaled
  // pencils (measured: wrong leading multipliers for n = 100 with multipliers down to 1e-17).
  CVec mu(n);
  CMat vectors;
  Eigen::PartialPivLU<Mat> lu(S);
  Eigen::PartialPivLU<Mat> luP;
  if (lu.rcond() > 1e-10) {
    const Mat M = -lu.solve(P);
    Eigen::EigenSolver<Mat> es(M, with_vectors);
    if (es.info() != Eigen::Success) return res;
    mu = es.eigenvalues();
    if (with_vectors) vectors = es.eigenvectors();
  } else if (luP.compute(P), luP.rcond() > 1e-10) {
    // S singular but P not: the reciprocal multipliers ν = 1/μ are the eigenvalues of −P⁻¹S
    // (the same eigenvectors); ν = 0 is a multiplier at infinity.
    const Mat Minv = -luP.solve(S);
    Eigen::EigenSolver<Mat> es(Minv, with_vectors);
    if (es.info() != Eigen::Success) return res;
    for (int i = 0; i < n; ++i) {
      const Complex nu = es.eigenvalues()[i];
      mu[i] = std::abs(nu) == 0.0 ? Complex(std::numeric_limits<double>::infinity(), 0.0) : 1.0 / nu;
    }
    if (with_vectors) vectors = es.eigenvectors();
  } else {
    Eigen::GeneralizedEigenSolver<Mat> ges(P, Mat(-S), with_vectors);
    if (ges.info() != Eigen::Success) return res;
    const CVec alphas = ges.alphas();
    const Vec betas = ges.betas();
    for (int i = 0; i < n; ++i) {
      if (betas[i] == 0.0) mu[i] = Complex(std::numeric_limits<double>::infinity(), 0.0);
      else mu[i] = alphas[i] / betas[i];
    }
    if (with_vectors) vectors = ges.eigenvectors();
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
    const CMat& V = vectors;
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

}  // namespace

int count_unstable_multipliers(const FloquetResult& f, double tol) {
  int k = 0;
  for (int i = 0; i < f.multipliers.size(); ++i)
    if (i != f.trivial && std::abs(f.multipliers[i]) > 1.0 + tol) ++k;
  return k;
}

}  // namespace cont::po
