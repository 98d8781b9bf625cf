#include "cont/po/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cont/po/periodic_schur.hpp"

namespace cont::po {

namespace {

/// The chain collapsed to P u_0 + S u_N = 0 by successive orthogonal eliminations of
/// u_1 … u_{N−1} (Fairgrieve & Jepson).
struct Pencil {
  Mat P, S;
};

Pencil collapse(const std::vector<CondensedInterval>& cond, int n) {
  const int N = static_cast<int>(cond.size());
  Pencil pen{cond[0].A, cond[0].B};  // P u_0 + S u_1 = 0
  Mat stacked(2 * n, n), left(2 * n, n), right(2 * n, n);
  for (int j = 1; j < N; ++j) {
    // [P S 0; 0 A_j B_j] in (u_0, u_j, u_{j+1}): eliminate u_j orthogonally.
    stacked << pen.S, cond[j].A;
    left << pen.P, Mat::Zero(n, n);
    right << Mat::Zero(n, n), cond[j].B;
    Eigen::HouseholderQR<Mat> qr(stacked);
    const auto Qt = qr.householderQ().transpose();
    left.applyOnTheLeft(Qt);
    right.applyOnTheLeft(Qt);
    pen.P = left.bottomRows(n);
    pen.S = right.bottomRows(n);
    // Multipliers are invariant under row scaling: this keeps a long chain in floating-point range.
    const double scale = std::max(pen.P.cwiseAbs().maxCoeff(), pen.S.cwiseAbs().maxCoeff());
    if (scale > 0) {
      pen.P /= scale;
      pen.S /= scale;
    }
  }
  return pen;
}

/// Powers of 2 s_i (Parlett & Reinsch balancing of Σ_j |Φ_j − I|, the transitions' coupling) such
/// that S⁻¹Φ_j S have comparable row and column sizes. One diagonal change of variables at every
/// mesh point leaves the multipliers exactly unchanged; without it a model whose states have very
/// different scales (structural displacements and velocities) has transition matrices that look
/// ill conditioned, and no two intervals could be multiplied out.
Vec balancing(const std::vector<Mat>& phi, int n) {
  Mat B = Mat::Zero(n, n);
  for (const Mat& p : phi) B += (p - Mat::Identity(n, n)).cwiseAbs();
  Vec scale = Vec::Ones(n);
  constexpr double kRadix = 2.0;  // exact scaling in binary floating point
  constexpr int kMaxPasses = 100;  // converges in a few passes; a guard, not a tolerance
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool done = true;
    for (int i = 0; i < n; ++i) {
      const double c = B.col(i).cwiseAbs().sum() - std::abs(B(i, i));
      const double r = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0, cs = c;
      while (cs < r / kRadix) f *= kRadix, cs *= kRadix * kRadix;
      while (cs > r * kRadix) f /= kRadix, cs /= kRadix * kRadix;
      // LAPACK's and Parlett–Reinsch's test: rescale only for a 5 % decrease of the norm.
      if ((c * f + r / f) < 0.95 * (c + r)) {
        done = false;
        scale[i] *= f;
        B.row(i) /= f;
        B.col(i) *= f;
      }
    }
    if (done) break;
  }
  return scale;
}

/// The factors handed to the periodic QZ, E_g u_{g+1} = A_g u_g in balanced variables: runs of
/// intervals whose transition matrices Φ_j = −B_j⁻¹A_j are well conditioned multiplied out
/// (E_g = I), every other interval kept as its own pencil (−A_j, B_j) without an inverse.
void grouped_chain(const std::vector<CondensedInterval>& cond, int n, const FloquetSettings& s,
                   std::vector<Mat>& A, std::vector<Mat>& E) {
  const int N = static_cast<int>(cond.size());
  std::vector<Mat> phi(N);
  for (int j = 0; j < N; ++j) phi[j] = -Eigen::PartialPivLU<Mat>(cond[j].B).solve(cond[j].A);
  const Vec S = balancing(phi, n);
  const Vec S_inv = S.cwiseInverse();
  for (Mat& p : phi) p = S_inv.asDiagonal() * p * S.asDiagonal();  // S⁻¹ Φ_j S
  Mat product;
  int run = 0;  // intervals in `product`
  int first = 0;
  double run_phi = 1.0;  // Π κ₂(Φ_j) over the run
  auto flush = [&]() {
    if (run == 1) {  // a single interval: its own pencil (columns scaled by S), no inverse formed
      A.push_back(-cond[first].A * S.asDiagonal());
      E.push_back(cond[first].B * S.asDiagonal());
    } else if (run > 1) {
      A.push_back(product);
      E.push_back(Mat::Identity(n, n));
    }
    run = 0;
    run_phi = 1.0;
  };
  for (int j = 0; j < N; ++j) {
    // κ₂(Φ_j) from the eigenvalues of ΦᵀΦ (only whether it is below the bound matters, far
    // from the square-root loss). The product's rounding is a multiplicative perturbation
    // (I + Δ) with ‖Δ‖ ≲ eps·Πκ₂(Φ_j) to first order. Forming Φ_j by the solve costs eps·κ(B_j),
    // no more than the periodic QZ's own backward error in the pencil (−A_j, B_j) does.
    const Eigen::SelfAdjointEigenSolver<Mat> es(phi[j].transpose() * phi[j], Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues()[0], hi = es.eigenvalues()[n - 1];
    const double k_phi = lo > 0.0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
    if (!phi[j].allFinite() || !std::isfinite(k_phi) || k_phi > s.group_condition) {
      flush();
      first = j, run = 1;
      flush();
      continue;
    }
    if (run > 0 && run_phi * k_phi > s.group_condition) flush();
    if (run == 0) first = j, product = phi[j];
    else product = phi[j] * product;
    ++run;
    run_phi *= k_phi;
  }
  flush();
}

/// |cos| of the angle between the flow and u_0 of the eigenfunction of the real multiplier mu,
/// from inverse iteration on the periodic chain (floquet_eigenfunction); −1 if that fails. Not
/// the null vector of the collapsed pencil P + μS: with a strongly damped state (a multiplier
/// e^−36, a Rössler cycle) both P and S are numerically rank deficient after the elimination, so
/// P + μS has a null space of rounding noise for every μ and its "eigenvector" is arbitrary.
double flow_alignment(const std::vector<CondensedInterval>& cond, int n, double mu, const Vec& flow) {
  const Mat U = floquet_eigenfunction(cond, n, mu);
  if (U.size() == 0 || !U.allFinite()) return -1.0;
  return std::abs(U.col(0).dot(flow)) / (U.col(0).norm() * flow.norm());
}

/// The trivial multiplier's index in the sorted list. Its eigenvector is the flow; the nearest
/// to 1 is not enough near a Hopf point (the amplitude direction's multiplier e^{σT} → 1) or a
/// fold or branch point of cycles, where a second multiplier passes within the trivial one's
/// error of 1. The trivial one is real, so only real multipliers within trivial_window of 1 are
/// compared by their eigenvectors; with no flow, one candidate, or no eigenvector computed
/// (e.g. a double 1 split into a complex pair at the Hopf point itself), the one nearest 1.
int trivial_index(const CVec& mu, const std::vector<CondensedInterval>& cond, int n, const Vec* flow,
                  const FloquetSettings& s) {
  int nearest = 0;
  std::vector<int> candidates;
  for (int i = 0; i < mu.size(); ++i) {
    const double d = std::abs(mu[i] - 1.0);
    if (d < std::abs(mu[nearest] - 1.0)) nearest = i;
    if (d <= s.trivial_window && mu[i].imag() == 0.0) candidates.push_back(i);
  }
  if (!flow || !(flow->norm() > 0.0) || candidates.size() < 2) return nearest;
  int best = -1;
  double align = -1.0;
  for (int i : candidates) {
    const double c = flow_alignment(cond, n, mu[i].real(), *flow);
    if (c > align) align = c, best = i;
  }
  return best >= 0 ? best : nearest;
}

/// Sorted by decreasing modulus, the trivial multiplier marked and its error recorded.
FloquetResult finish(const CVec& mu, const std::vector<CondensedInterval>& cond, int n, const Vec* flow,
                     const FloquetSettings& s) {
  FloquetResult res;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(mu[a]) > std::abs(mu[b]); });
  res.multipliers.resize(n);
  for (int i = 0; i < n; ++i) res.multipliers[i] = mu[order[i]];
  res.trivial = trivial_index(res.multipliers, cond, n, flow, s);
  res.trivial_error = std::abs(res.multipliers[res.trivial] - 1.0);
  res.ok = true;
  return res;
}

/// The previous route, kept as the fallback if the periodic QZ fails: the eigenvalues of the
/// collapsed pencil, as −S⁻¹P (or of the explicit product M with `naive`). Accurate only to
/// eps·|μ_max| in absolute terms.
bool collapsed_eigenvalues(const Pencil& pen, int n, CVec& mu) {
  mu.resize(n);
  Eigen::PartialPivLU<Mat> lu(pen.S);
  Eigen::PartialPivLU<Mat> luP;
  // Reciprocal condition below which S (or P) is treated as singular and the QZ used instead.
  constexpr double kSingular = 1e-10;
  if (lu.rcond() > kSingular) {
    Eigen::EigenSolver<Mat> es(Mat(-lu.solve(pen.P)), false);
    if (es.info() != Eigen::Success) return false;
    mu = es.eigenvalues();
  } else if (luP.compute(pen.P), luP.rcond() > kSingular) {
    // The reciprocal multipliers ν = 1/μ are the eigenvalues of −P⁻¹S; ν = 0 is μ = ∞.
    Eigen::EigenSolver<Mat> es(Mat(-luP.solve(pen.S)), false);
    if (es.info() != Eigen::Success) return false;
    for (int i = 0; i < n; ++i) {
      const Complex nu = es.eigenvalues()[i];
      mu[i] = std::abs(nu) == 0.0 ? Complex(std::numeric_limits<double>::infinity(), 0.0) : 1.0 / nu;
    }
  } else {
    Eigen::GeneralizedEigenSolver<Mat> ges(pen.P, Mat(-pen.S), false);
    if (ges.info() != Eigen::Success) return false;
    for (int i = 0; i < n; ++i)
      mu[i] = ges.betas()[i] == 0.0 ? Complex(std::numeric_limits<double>::infinity(), 0.0)
                                    : ges.alphas()[i] / ges.betas()[i];
  }
  return true;
}

FloquetResult fallback(const std::vector<CondensedInterval>& cond, int n, const Vec* flow,
                       const FloquetSettings& s) {
  const Pencil pen = collapse(cond, n);
  CVec mu;
  FloquetResult chain;
  if (collapsed_eigenvalues(pen, n, mu)) chain = finish(mu, cond, n, flow, s);
  // The explicit product is accurate for the largest multipliers: where the collapsed pencil has
  // lost even the trivial one, keep whichever is better.
  Mat M = Mat::Identity(n, n);
  for (const auto& c : cond) M = (-Eigen::PartialPivLU<Mat>(c.B).solve(c.A)) * M;
  const Pencil naive{-M, Mat::Identity(n, n)};
  FloquetResult product;
  if (collapsed_eigenvalues(naive, n, mu)) product = finish(mu, cond, n, flow, s);
  if (!chain.ok) return product;
  return product.ok && product.trivial_error < chain.trivial_error ? product : chain;
}

}  // namespace

FloquetResult floquet_multipliers(const std::vector<CondensedInterval>& cond, int n, const Vec* flow,
                                  const FloquetSettings& s) {
  if (cond.empty() || n <= 0) return {};
  std::vector<Mat> A, E;
  grouped_chain(cond, n, s, A, E);
  const PeriodicEigenvalues pe = periodic_eigenvalues(std::move(A), std::move(E));
  if (!pe.ok) return fallback(cond, n, flow, s);
  FloquetResult res = finish(pe.values, cond, n, flow, s);
  res.periodic_schur = true;
  return res;
}

int count_unstable_multipliers(const FloquetResult& f, double tol) {
  int k = 0;
  for (int i = 0; i < f.multipliers.size(); ++i)
    if (i != f.trivial && std::abs(f.multipliers[i]) > 1.0 + tol) ++k;
  return k;
}

Mat floquet_eigenfunction(const std::vector<CondensedInterval>& cond, int n, double mu) {
  const int N = static_cast<int>(cond.size());
  if (N == 0) return Mat();
  // The periodic chain A_j u_j + B_j u_{j+1} = 0, u_N = μ u_0, in (u_0 … u_{N−1}): singular at
  // an exact multiplier, so a solve with any right-hand side is dominated by the eigenfunction.
  auto factor = [&](double m, Eigen::SparseLU<Eigen::SparseMatrix<double>>& lu) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<std::size_t>(2) * N * n * n);
    for (int j = 0; j < N; ++j) {
      const int next = (j + 1) % N;
      const double w = j + 1 == N ? m : 1.0;
      for (int r = 0; r < n; ++r)
        for (int q = 0; q < n; ++q) {
          trip.emplace_back(j * n + r, j * n + q, cond[j].A(r, q));
          trip.emplace_back(j * n + r, next * n + q, w * cond[j].B(r, q));
        }
    }
    Eigen::SparseMatrix<double> K(N * n, N * n);
    K.setFromTriplets(trip.begin(), trip.end());
    lu.compute(K);
    return lu.info() == Eigen::Success;
  };
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  // An exactly singular factorisation: the multiplier moved off by √eps relative, still far
  // closer than any other multiplier of a located PD/BP point.
  if (!factor(mu, lu) && !factor(mu * (1.0 + std::sqrt(std::numeric_limits<double>::epsilon())), lu))
    return Mat();
  Vec x(N * n);
  for (int i = 0; i < x.size(); ++i) x[i] = 1.0 + std::sin(1.0 + i);  // no special direction
  // Two steps of inverse iteration: the error of μ is ~eps, the gap to the next singular value O(1).
  for (int it = 0; it < 2; ++it) {
    x = lu.solve(x);
    if (lu.info() != Eigen::Success || !x.allFinite() || x.norm() == 0.0) return Mat();
    x /= x.norm();
  }
  Mat U(n, N + 1);
  for (int j = 0; j < N; ++j) U.col(j) = x.segment(j * n, n);
  U.col(N) = mu * U.col(0);
  const double u0 = U.col(0).norm();
  if (u0 == 0.0) return Mat();
  return U / u0;
}

}  // namespace cont::po
