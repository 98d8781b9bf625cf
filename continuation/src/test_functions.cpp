#include "cont/test_functions.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <optional>

namespace cont {
namespace {
Mat branch_matrix(const EquilibriumProblem& prob, const Vec& y, const Vec& t) {
  const int n = prob.n();
  Mat Fy, A(n + 1, n + 1);
  prob.extended_jacobian(y, Fy);
  A.topRows(n) = Fy;
  A.row(n) = t.transpose();
  return A;
}
}  // namespace

int branch_determinant_sign(const EquilibriumProblem& prob, const Vec& y, const Vec& t) {
  Eigen::PartialPivLU<Mat> lu(branch_matrix(prob, y, t));
  double sign = lu.permutationP().determinant();
  const auto d = lu.matrixLU().diagonal();
  for (int i = 0; i < d.size(); ++i) {
    if (d[i] == 0.0) return 0;
    if (d[i] < 0) sign = -sign;
  }
  return sign > 0 ? 1 : -1;
}

BranchPointTest::BranchPointTest(const EquilibriumProblem& prob, const Vec& y_ref,
                                 const Vec& t_ref)
    : prob_(prob) {
  const Mat A = branch_matrix(prob, y_ref, t_ref);
  Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const int m = static_cast<int>(A.rows());
  b_ = svd.matrixU().col(m - 1);
  c_ = svd.matrixV().col(m - 1);
}

double BranchPointTest::operator()(const Vec& y, const Vec& t) const {
  const Mat A = branch_matrix(prob_, y, t);
  const int m = static_cast<int>(A.rows());
  Mat M = Mat::Zero(m + 1, m + 1);
  M.topLeftCorner(m, m) = A;
  M.topRightCorner(m, 1) = b_;
  M.bottomLeftCorner(1, m) = c_.transpose();
  Vec rhs = Vec::Zero(m + 1);
  rhs[m] = 1.0;
  const Vec sol = Eigen::PartialPivLU<Mat>(M).solve(rhs);
  return sol[m];
}

}  // namespace cont
