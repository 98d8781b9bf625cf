#include "cont/po/condensed_solver.hpp"

#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace cont::po {

std::vector<CondensedInterval> condense(const std::vector<IntervalBlocks>& blocks, int n, int m) {
  const int k = (m - 1) * n;
  std::vector<CondensedInterval> out(blocks.size());
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    const IntervalBlocks& b = blocks[j];
    CondensedInterval& c = out[j];
    // Right-hand sides transformed together: [Ja Jb JT Jp r].
    Mat rhs(m * n, 2 * n + 3);
    rhs << b.Ja, b.Jb, b.JT, b.Jp, b.r;
    if (k > 0) {
      Eigen::HouseholderQR<Mat> qr(b.Jc);
      rhs.applyOnTheLeft(qr.householderQ().transpose());
      const auto R = qr.matrixQR().topLeftCorner(k, k).triangularView<Eigen::Upper>();
      const Mat top = R.solve(rhs.topRows(k));  // R⁻¹[Ta Tb tT tp tr]
      c.Ca = -top.leftCols(n);
      c.Cb = -top.middleCols(n, n);
      c.cT = -top.col(2 * n);
      c.cp = -top.col(2 * n + 1);
      c.c0 = top.col(2 * n + 2);
    } else {
      c.Ca.resize(0, n);
      c.Cb.resize(0, n);
      c.cT.resize(0);
      c.cp.resize(0);
      c.c0.resize(0);
    }
    const auto bottom = rhs.bottomRows(n);
    c.A = bottom.leftCols(n);
    c.B = bottom.middleCols(n, n);
    c.gT = bottom.col(2 * n);
    c.gp = bottom.col(2 * n + 1);
    c.br = bottom.col(2 * n + 2);
  }
  return out;
}

namespace {
/// A border row with the interior-node terms substituted by the condensation.
struct ReducedRow {
  Mat W;  ///< n × (N + 1): coefficients on the mesh values
  double wT, wp, rhs;
};

ReducedRow reduce_row(const BorderRow& row, const std::vector<CondensedInterval>& cond, int n,
                      int m) {
  const int N = static_cast<int>(cond.size());
  ReducedRow r{Mat::Zero(n, N + 1), row.wT, row.wp, row.rhs};
  for (int j = 0; j <= N; ++j) r.W.col(j) = row.W.col(j * m);
  for (int j = 0; j < N; ++j) {
    if (m == 1) break;
    // Interior coefficients of interval j, flattened like c: nodes j·m + 1 … j·m + m − 1.
    const Eigen::Map<const Vec> wc(row.W.col(j * m + 1).data(), (m - 1) * n);
    const CondensedInterval& c = cond[j];
    r.W.col(j) += c.Ca.transpose() * wc;
    r.W.col(j + 1) += c.Cb.transpose() * wc;
    r.wT += wc.dot(c.cT);
    r.wp += wc.dot(c.cp);
    r.rhs -= wc.dot(c.c0);
  }
  return r;
}
}  // namespace

struct CondensedSolver::Impl {
  int N = -1, n = -1;
  Eigen::SparseMatrix<double> A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  std::vector<Eigen::Triplet<double>> trip;
};

CondensedSolver::CondensedSolver() : impl_(std::make_unique<Impl>()) {}
CondensedSolver::~CondensedSolver() = default;
CondensedSolver::CondensedSolver(CondensedSolver&&) noexcept = default;
CondensedSolver& CondensedSolver::operator=(CondensedSolver&&) noexcept = default;

Vec solve_condensed(const std::vector<CondensedInterval>& cond, const Vec& per_rhs,
                    const BorderRow& row1, const BorderRow& row2, int n, int m) {
  CondensedSolver solver;
  return solver.solve(cond, per_rhs, row1, row2, n, m);
}

Vec CondensedSolver::solve(const std::vector<CondensedInterval>& cond, const Vec& per_rhs,
                           const BorderRow& row1, const BorderRow& row2, int n, int m) {
  Impl& I = *impl_;
  const int N = static_cast<int>(cond.size());
  const int size = n * (N + 1) + 2, iT = n * (N + 1), ip = iT + 1;
  std::vector<Eigen::Triplet<double>>& trip = I.trip;
  trip.clear();
  trip.reserve(static_cast<std::size_t>(N) * (2 * n * n + 2 * n) + 2 * n + 2 * size);
  Vec rhs(size);
  for (int j = 0; j < N; ++j) {
    const CondensedInterval& c = cond[j];
    for (int r = 0; r < n; ++r) {
      const int row = j * n + r;
      for (int q = 0; q < n; ++q) {
        trip.emplace_back(row, j * n + q, c.A(r, q));
        trip.emplace_back(row, (j + 1) * n + q, c.B(r, q));
      }
      trip.emplace_back(row, iT, c.gT[r]);
      trip.emplace_back(row, ip, c.gp[r]);
      rhs[row] = c.br[r];
    }
  }
  for (int r = 0; r < n; ++r) {
    trip.emplace_back(N * n + r, r, 1.0);
    trip.emplace_back(N * n + r, N * n + r, -1.0);
    rhs[N * n + r] = per_rhs[r];
  }
  int row_index = iT;
  for (const BorderRow* br : {&row1, &row2}) {
    const ReducedRow rr = reduce_row(*br, cond, n, m);
    // Every entry, zeros included, so that the pattern never changes.
    for (int j = 0; j <= N; ++j)
      for (int q = 0; q < n; ++q) trip.emplace_back(row_index, j * n + q, rr.W(q, j));
    trip.emplace_back(row_index, iT, rr.wT);
    trip.emplace_back(row_index, ip, rr.wp);
    rhs[row_index] = rr.rhs;
    ++row_index;
  }
  I.A.resize(size, size);
  I.A.setFromTriplets(trip.begin(), trip.end());
  if (I.N != N || I.n != n) {
    I.lu.analyzePattern(I.A);
    I.N = N;
    I.n = n;
  }
  I.lu.factorize(I.A);
  if (I.lu.info() != Eigen::Success) return Vec();
  const Vec mesh_sol = I.lu.solve(rhs);
  if (I.lu.info() != Eigen::Success || !mesh_sol.allFinite()) return Vec();

  // Back-substitute the interior node values.
  const int nodes = N * m + 1;
  Vec out(n * nodes + 2);
  const double dT = mesh_sol[iT], dp = mesh_sol[ip];
  for (int j = 0; j <= N; ++j) out.segment((j * m) * n, n) = mesh_sol.segment(j * n, n);
  for (int j = 0; j < N && m > 1; ++j) {
    const CondensedInterval& c = cond[j];
    const Vec dc = c.c0 + c.Ca * mesh_sol.segment(j * n, n) + c.Cb * mesh_sol.segment((j + 1) * n, n) +
                   c.cT * dT + c.cp * dp;
    out.segment((j * m + 1) * n, (m - 1) * n) = dc;
  }
  out[n * nodes] = dT;
  out[n * nodes + 1] = dp;
  return out;
}

}  // namespace cont::po
