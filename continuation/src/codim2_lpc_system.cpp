#include "cont/codim2/lpc_system.hpp"

#include <Eigen/SparseLU>
#include <cmath>
#include <limits>

#include "cont/po/periodic_problem.hpp"

namespace cont {

using Triplet = Eigen::Triplet<double>;

/// Factorisations whose sparsity pattern never changes along a curve: analysed once.
struct LpcSystem::Cache {
  // The transposed system gets its own factorisation: Eigen 3.4.0's SparseLU::transpose()
  // solve corrupts memory on matrices with supernodes (seen here as a crash in release builds).
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> bordered, bordered_t;
  bool analysed = false;
};

LpcSystem::LpcSystem(std::shared_ptr<const System> sys, Vec params, int pa, int pb,
                     const po::Orbit& shape)
    : sys_(std::move(sys)),
      params_(std::move(params)),
      pa_(pa),
      pb_(pb),
      n_(shape.n()),
      nodes_(shape.nodes()),
      shape_(shape),
      scheme_(shape.m),
      cache_(std::make_unique<Cache>()) {
  const int K = r_rows();
  b_ = Vec::Ones(K).normalized();
  c_ = Vec::Ones(K).normalized();
}

LpcSystem::~LpcSystem() = default;

Vec LpcSystem::unknowns(const po::Orbit& o, double pb) const {
  Vec Z(size());
  Z.head(n_ * nodes_) = Eigen::Map<const Vec>(o.U.data(), n_ * nodes_);
  Z[n_ * nodes_] = o.T;
  Z[n_ * nodes_ + 1] = o.p;
  Z[n_ * nodes_ + 2] = pb;
  return Z;
}

po::Orbit LpcSystem::orbit(const Vec& Z) const {
  po::Orbit o = shape_;
  o.U = Eigen::Map<const Mat>(Z.data(), n_, nodes_);
  o.T = Z[n_ * nodes_];
  o.p = Z[n_ * nodes_ + 1];
  return o;
}

void LpcSystem::residual_jacobian(const Vec& Z, const po::Orbit& reference, Vec* R,
                                  SpMat* JR) const {
  const po::Orbit o = orbit(Z);
  Vec par = params_;
  par[pb_] = pb(Z);
  const po::PeriodicProblem prob(sys_, par, pa_, o.m);
  const auto blocks = prob.linearize(o);
  const int m = o.m, N = o.intervals(), n = n_;
  const int colT = n * nodes_, colPa = colT + 1, colPb = colT + 2;
  const int rowPer = N * m * n, rowPhase = rowPer + n;
  const Mat W = po::integral_weights(o, scheme_, po::derivative_at_gauss_points(reference, scheme_));
  if (R) {
    R->resize(r_rows());
    for (int j = 0; j < N; ++j) R->segment(j * m * n, m * n) = -blocks[j].r;
    R->segment(rowPer, n) = o.U.col(0) - o.U.col(nodes_ - 1);
    (*R)[rowPhase] = (W.array() * o.U.array()).sum();
  }
  if (!JR) return;
  // ∂/∂p_b of the collocation equations ℓ'/h·u − T f(u, p): −T f_pb at the Gauss points.
  par[pa_] = o.p;
  const Mat X = po::at_gauss_points(o, scheme_);
  Vec fpb(n);
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(N) * m * n * ((m + 1) * n + 3) + 3 * n + n * nodes_);
  for (int j = 0; j < N; ++j) {
    const auto& b = blocks[j];
    for (int i = 0; i < m; ++i) {
      sys_->param_derivative(X.col(j * m + i), par, pb_, fpb);
      for (int r = 0; r < n; ++r) {
        const int row = (j * m + i) * n + r;
        for (int k = 0; k <= m; ++k) {
          const int node = j * m + k;
          for (int q = 0; q < n; ++q) {
            const double v = k == 0 ? b.Ja(i * n + r, q)
                             : k == m ? b.Jb(i * n + r, q)
                                      : b.Jc(i * n + r, (k - 1) * n + q);
            trip.emplace_back(row, node * n + q, v);
          }
        }
        trip.emplace_back(row, colT, b.JT[i * n + r]);
        trip.emplace_back(row, colPa, b.Jp[i * n + r]);
        trip.emplace_back(row, colPb, -o.T * fpb[r]);
      }
    }
  }
  for (int r = 0; r < n; ++r) {
    trip.emplace_back(rowPer + r, r, 1.0);
    trip.emplace_back(rowPer + r, (nodes_ - 1) * n + r, -1.0);
  }
  for (int c = 0; c < nodes_; ++c)
    for (int r = 0; r < n; ++r) trip.emplace_back(rowPhase, c * n + r, W(r, c));
  JR->resize(r_rows(), size());
  JR->setFromTriplets(trip.begin(), trip.end());
}

LpcSystem::Test LpcSystem::test(const Vec& Z, const po::Orbit& reference, bool gradient,
                                const SpMat* JR_at_Z) const {
  Test t;
  const int K = r_rows();
  SpMat JR_own;
  if (!JR_at_Z) residual_jacobian(Z, reference, nullptr, &JR_own);
  const SpMat& JR = JR_at_Z ? *JR_at_Z : JR_own;
  // [A b; cᵀ 0], A = the (U, T) columns of ∂R/∂Z.
  std::vector<Triplet> trip;
  trip.reserve(JR.nonZeros() + 2 * K);
  for (int col = 0; col < K; ++col)
    for (SpMat::InnerIterator it(JR, col); it; ++it) trip.emplace_back(it.row(), col, it.value());
  for (int i = 0; i < K; ++i) {
    trip.emplace_back(i, K, b_[i]);
    trip.emplace_back(K, i, c_[i]);
  }
  SpMat M(K + 1, K + 1);
  M.setFromTriplets(trip.begin(), trip.end());
  const SpMat Mt = M.transpose();
  auto& lu = cache_->bordered;
  auto& lut = cache_->bordered_t;
  if (!cache_->analysed) {
    lu.analyzePattern(M);
    lut.analyzePattern(Mt);
    cache_->analysed = true;
  }
  lu.factorize(M);
  lut.factorize(Mt);
  if (lu.info() != Eigen::Success || lut.info() != Eigen::Success) return t;
  Vec e = Vec::Zero(K + 1);
  e[K] = 1.0;
  const Vec vg = lu.solve(e);
  const Vec wg = lut.solve(e);
  if (!vg.allFinite() || !wg.allFinite()) return t;
  t.v = vg.head(K);
  t.g = vg[K];
  t.w = wg.head(K);
  t.ok = true;
  if (!gradient) return t;
  const double vn = t.v.norm();
  if (!(vn > 0)) return t;
  Vec d = Vec::Zero(size());
  d.head(K) = t.v / vn;
  // The gradient only shapes the Newton matrix (g itself is exact), so a one-sided difference
  // (relative error ~1e-8) costs a little convergence rate and nothing of accuracy.
  const double eps = std::numeric_limits<double>::epsilon(), scale = std::max(1.0, Z.lpNorm<Eigen::Infinity>());
  SpMat Jp, Jm;
  if (JR_at_Z) {
    const double h = std::sqrt(eps) * scale;
    residual_jacobian(Z + h * d, reference, nullptr, &Jp);
    t.grad = -(Jp.transpose() * t.w - JR.transpose() * t.w) * (vn / h);
    return t;
  }
  const double h = std::cbrt(eps) * scale;
  residual_jacobian(Z + h * d, reference, nullptr, &Jp);
  residual_jacobian(Z - h * d, reference, nullptr, &Jm);
  t.grad = -(Jp.transpose() * t.w - Jm.transpose() * t.w) * (vn / (2.0 * h));
  return t;
}

void LpcSystem::set_borders(const Vec& v, const Vec& w) {
  if (v.allFinite() && v.norm() > 0) c_ = v.normalized();
  if (w.allFinite() && w.norm() > 0) b_ = w.normalized();
}

void LpcSystem::init_borders(const Vec& Z, const po::Orbit& reference) {
  for (int round = 0; round < 2; ++round) {
    const Test t = test(Z, reference, false);
    if (!t.ok) return;
    set_borders(t.v, t.w);
  }
}

Vec LpcSystem::dot_row(const Vec& t) const {
  const po::Orbit ot = orbit(t);
  const Mat W = po::integral_weights(ot, scheme_, po::at_gauss_points(ot, scheme_));
  Vec row(size());
  row.head(n_ * nodes_) = Eigen::Map<const Vec>(W.data(), n_ * nodes_);
  row.tail(3) = t.tail(3);
  return row;
}

double LpcSystem::dot(const Vec& a, const Vec& b) const { return dot_row(a).dot(b); }

}  // namespace cont
