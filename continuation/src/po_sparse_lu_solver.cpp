#include "cont/po/sparse_lu_solver.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace cont::po {

struct SparseLuSolver::Impl {
  int N = -1, n = -1, m = -1;
  /// Union of the nonzeros of every interval's [Ja Jc Jb] seen so far: (m n) × ((m + 1) n),
  /// column-major. One mask for all intervals: their patterns differ only by chance zeros.
  std::vector<char> mask;
  bool analysed = false;
  Eigen::SparseMatrix<double> A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  std::vector<Eigen::Triplet<double>> trip;
  /// Position in A's value array of every entry, in the order `assemble` emits them: while the
  /// pattern is unchanged the values are written in place (setFromTriplets costs a third of a
  /// factorisation here).
  std::vector<int> pos;
};

SparseLuSolver::SparseLuSolver() : impl_(std::make_unique<Impl>()) {}
SparseLuSolver::~SparseLuSolver() = default;
SparseLuSolver::SparseLuSolver(SparseLuSolver&&) noexcept = default;
SparseLuSolver& SparseLuSolver::operator=(SparseLuSolver&&) noexcept = default;

long SparseLuSolver::matrix_nonzeros() const { return impl_->A.nonZeros(); }
long SparseLuSolver::factor_nonzeros() const {
  return impl_->analysed ? static_cast<long>(impl_->lu.nnzL() + impl_->lu.nnzU()) : 0;
}

namespace {
/// Calls f(c0, M) for the three parts of an interval block [Ja Jc Jb], c0 = M's first column
/// in the block (node k of the interval owns columns k·n … k·n + n − 1).
template <class F>
void for_each_part(const IntervalBlocks& b, int n, int m, F&& f) {
  f(0, b.Ja);
  f(n, b.Jc);
  f(m * n, b.Jb);
}
}  // namespace

namespace {
/// Calls emit(row, col, value) for every entry of the matrix, always in the same order for a
/// given mask, and fills rhs.
template <class Emit>
void assemble(const std::vector<IntervalBlocks>& blocks, const Vec& per_rhs, const BorderRow& row1,
              const BorderRow& row2, int n, int m, const std::vector<char>& mask, Vec& rhs, Emit&& emit) {
  const int N = static_cast<int>(blocks.size());
  const int nodes = N * m + 1, iT = n * nodes, ip = iT + 1, rows = m * n;
  for (int j = 0; j < N; ++j) {
    const IntervalBlocks& b = blocks[j];
    const int row0 = j * rows, col0 = j * m * n;  // node j·m is the interval's first
    for_each_part(b, n, m, [&](int c0, const Mat& M) {
      for (int c = 0; c < M.cols(); ++c) {
        const char* k = mask.data() + static_cast<std::size_t>(c0 + c) * rows;
        const double* v = M.col(c).data();
        for (int r = 0; r < rows; ++r)
          if (k[r]) emit(row0 + r, col0 + c0 + c, v[r]);
      }
    });
    for (int r = 0; r < rows; ++r) {
      emit(row0 + r, iT, b.JT[r]);
      emit(row0 + r, ip, b.Jp[r]);
    }
    rhs.segment(row0, rows) = b.r;
  }
  const int per_row = N * rows;  // = n·(nodes − 1)
  for (int r = 0; r < n; ++r) {
    emit(per_row + r, r, 1.0);
    emit(per_row + r, (nodes - 1) * n + r, -1.0);
    rhs[per_row + r] = per_rhs[r];
  }
  int row_index = iT;
  for (const BorderRow* br : {&row1, &row2}) {
    // Every entry, zeros included: the border rows are dense.
    for (int c = 0; c < nodes; ++c)
      for (int q = 0; q < n; ++q) emit(row_index, c * n + q, br->W(q, c));
    emit(row_index, iT, br->wT);
    emit(row_index, ip, br->wp);
    rhs[row_index] = br->rhs;
    ++row_index;
  }
}
}  // namespace

Vec SparseLuSolver::solve(const std::vector<IntervalBlocks>& blocks, const Vec& per_rhs,
                          const BorderRow& row1, const BorderRow& row2, int n, int m) {
  Impl& I = *impl_;
  const int N = static_cast<int>(blocks.size());
  const int size = n * (N * m + 1) + 2, rows = m * n, cols = (m + 1) * n;
  if (I.N != N || I.n != n || I.m != m) {
    I.N = N, I.n = n, I.m = m;
    I.mask.assign(static_cast<std::size_t>(rows) * cols, 0);
    I.analysed = false;
  }
  // Grow the pattern by the entries that are nonzero now.
  bool grown = false;
  for (const IntervalBlocks& b : blocks)
    for_each_part(b, n, m, [&](int c0, const Mat& M) {
      for (int c = 0; c < M.cols(); ++c) {
        char* k = I.mask.data() + static_cast<std::size_t>(c0 + c) * rows;
        const double* v = M.col(c).data();
        for (int r = 0; r < rows; ++r)
          if (!k[r] && v[r] != 0.0) k[r] = 1, grown = true;
      }
    });

  Vec rhs(size);
  if (!I.analysed || grown) {
    I.trip.clear();
    assemble(blocks, per_rhs, row1, row2, n, m, I.mask, rhs,
             [&](int r, int c, double v) { I.trip.emplace_back(r, c, v); });
    I.A.resize(size, size);
    I.A.setFromTriplets(I.trip.begin(), I.trip.end());  // no duplicates: every (r, c) once
    I.pos.resize(I.trip.size());
    for (std::size_t t = 0; t < I.trip.size(); ++t)
      I.pos[t] = static_cast<int>(&I.A.coeffRef(I.trip[t].row(), I.trip[t].col()) - I.A.valuePtr());
    I.lu.analyzePattern(I.A);
    I.analysed = true;
  } else {
    double* values = I.A.valuePtr();
    std::size_t t = 0;
    assemble(blocks, per_rhs, row1, row2, n, m, I.mask, rhs,
             [&](int, int, double v) { values[I.pos[t++]] = v; });
  }
  I.lu.factorize(I.A);
  if (I.lu.info() != Eigen::Success) return Vec();
  Vec out = I.lu.solve(rhs);
  if (I.lu.info() != Eigen::Success || !out.allFinite()) return Vec();
  return out;
}

}  // namespace cont::po
