#include "cont/branch_switch.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace cont {

BranchSwitch switch_direction(const EquilibriumProblem& prob, const Vec& y_bp,
                              const Vec& t_known) {
  const int n = prob.n();
  BranchSwitch out;
  Mat Fy;
  prob.extended_jacobian(y_bp, Fy);
  Eigen::JacobiSVD<Mat> svd(Fy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec sv = svd.singularValues();
  // Two-dimensional null space: the last right singular vector (n+1 columns, n values) plus the
  // one of the smallest singular value.
  Mat N(n + 1, 2);
  N.col(0) = svd.matrixV().col(n);
  N.col(1) = svd.matrixV().col(n - 1);
  const Vec psi = svd.matrixU().col(n - 1);
  const double smax = std::max(1e-300, sv[0]);
  if (sv[n - 1] > 1e-5 * smax) {
    out.reason = "the null space of [f_u f_p] is not two-dimensional here";
  }
  // Basis {φ1, φ2}: φ1 = known tangent projected on the null space, φ2 its complement.
  Vec phi1 = N * (N.transpose() * t_known);
  if (phi1.norm() < 1e-8) phi1 = N.col(0);
  phi1.normalize();
  Vec phi2 = N.col(0) - phi1 * phi1.dot(N.col(0));
  if (phi2.norm() < 0.5) phi2 = N.col(1) - phi1 * phi1.dot(N.col(1));
  phi2.normalize();
  out.null_space.resize(n + 1, 2);
  out.null_space << phi1, phi2;

  // Second derivatives of f in y along the null vectors, by central differences of f_y.
  const double h = 1e-4 * std::max(1.0, y_bp.lpNorm<Eigen::Infinity>());
  auto d2 = [&](const Vec& a, const Vec& b) {
    Mat Fp, Fm;
    prob.extended_jacobian(y_bp + h * b, Fp);
    prob.extended_jacobian(y_bp - h * b, Fm);
    return Vec((Fp - Fm) * a / (2.0 * h));
  };
  const double c11 = psi.dot(d2(phi1, phi1));
  const double c12 = 0.5 * (psi.dot(d2(phi1, phi2)) + psi.dot(d2(phi2, phi1)));
  const double c22 = psi.dot(d2(phi2, phi2));
  const double cmax = std::max({std::abs(c11), std::abs(c12), std::abs(c22)});
  if (cmax == 0.0) {
    out.reason = "degenerate branch point: the algebraic bifurcation equation vanishes";
    return out;
  }
  out.residual_c11 = std::abs(c11) / cmax;
  // Roots of c11 α² + 2c12 αβ + c22 β² = 0 as directions (α, β); take the one farthest from φ1.
  Vec best;
  double best_cos = 2.0;
  const double disc = c12 * c12 - c11 * c22;
  auto consider = [&](double a, double b) {
    Vec t = a * phi1 + b * phi2;
    if (t.norm() == 0.0) return;
    t.normalize();
    const double c = std::abs(t.dot(phi1));
    if (c < best_cos) best_cos = c, best = t;
  };
  if (disc >= 0) {
    const double r = std::sqrt(disc);
    if (std::abs(c22) > 1e-12 * cmax) {  // β = 1: c22 + 2c12 α + c11 α² ... solve for β/α
      consider(c22, -c12 + r);
      consider(c22, -c12 - r);
    }
    if (std::abs(c11) > 1e-12 * cmax) {
      consider(-c12 + r, c11);
      consider(-c12 - r, c11);
    }
    if (std::abs(c11) <= 1e-12 * cmax && std::abs(c22) <= 1e-12 * cmax) consider(0.0, 1.0);
  } else {
    out.reason = "isolated point: the algebraic bifurcation equation has no real root";
    return out;
  }
  if (best.size() == 0 || best_cos > 0.999) {
    out.reason = "no second branch direction found";
    return out;
  }
  out.new_tangent = best;
  out.ok = true;
  return out;
}

}  // namespace cont
