#include "cont/codim2/hopf_system.hpp"

#include <stdexcept>

#include "cont/codim2/jacobian_derivatives.hpp"

namespace cont {

HopfSystem::HopfSystem(std::shared_ptr<const System> sys, Vec params, std::vector<int> free)
    : sys_(std::move(sys)), params_(std::move(params)), free_(std::move(free)) {
  if (!sys_) throw std::invalid_argument("HopfSystem: no system");
  if (params_.size() != sys_->n_params())
    throw std::invalid_argument("HopfSystem: parameter vector has the wrong size");
  if (free_.empty() || free_.size() > 2)
    throw std::invalid_argument("HopfSystem: one or two free parameters");
  for (int k : free_)
    if (k < 0 || k >= params_.size()) throw std::invalid_argument("HopfSystem: bad parameter index");
  n_ = sys_->dim();
  L_ = Vec::Zero(n_);
  scratch_ = params_;
}

const Vec& HopfSystem::params_at(const Vec& z) const {
  scratch_ = params_;
  for (std::size_t i = 0; i < free_.size(); ++i) scratch_[free_[i]] = free_value(z, static_cast<int>(i));
  return scratch_;
}

Vec HopfSystem::make_unknowns(const Vec& u, const Vec& p_free, double omega, const CVec& q) {
  if (p_free.size() != static_cast<int>(free_.size()))
    throw std::invalid_argument("HopfSystem: wrong number of free parameter values");
  Vec z(size());
  z.head(n_) = u;
  // Any real vector of the eigenspace will do; the real part of q, unless q is nearly imaginary.
  Vec v = q.real().norm() >= q.imag().norm() ? Vec(q.real()) : Vec(q.imag());
  v.normalize();
  z.segment(n_, n_) = v;
  z[2 * n_] = omega * omega;
  z.tail(free_.size()) = p_free;
  set_reference(z);
  return z;
}

void HopfSystem::set_reference(const Vec& z) {
  const Vec p = params_at(z);
  Mat A(n_, n_);
  sys_->jacobian(z.head(n_), p, A);
  const Vec v = z.segment(n_, n_);
  Vec L = A * v;
  L -= L.dot(v) / v.squaredNorm() * v;
  // At κ → 0 (BT) Av may vanish: keep the previous L then.
  if (L.norm() > 1e-12 * std::max(1.0, A.norm())) L_ = L.normalized();
  else if (L_.norm() == 0.0) {
    // Any vector orthogonal to v.
    Vec e = Vec::Zero(n_);
    Eigen::Index i;
    v.cwiseAbs().minCoeff(&i);
    e[i] = 1.0;
    L_ = (e - e.dot(v) * v).normalized();
  }
}

void HopfSystem::residual(const Vec& z, Vec& G) const {
  G.resize(equations());
  const Vec p = params_at(z);
  const auto u = z.head(n_);
  const Vec v = z.segment(n_, n_);
  Vec f(n_);
  sys_->rhs(u, p, f);
  Mat A(n_, n_);
  sys_->jacobian(u, p, A);
  G.head(n_) = f;
  G.segment(n_, n_) = A * (A * v) + kappa(z) * v;
  G[2 * n_] = v.dot(v) - 1.0;
  G[2 * n_ + 1] = v.dot(L_);
}

Vec HopfSystem::param_column(const Vec& z, int k) const {
  const Vec p = params_at(z);
  const Vec u = z.head(n_);
  const Vec v = z.segment(n_, n_);
  Vec col = Vec::Zero(equations());
  Vec df(n_);
  sys_->param_derivative(u, p, k, df);
  col.head(n_) = df;
  Mat A(n_, n_);
  sys_->jacobian(u, p, A);
  const Mat Ap = jacobian_param_derivative(*sys_, u, p, k);
  col.segment(n_, n_) = Ap * (A * v) + A * (Ap * v);
  return col;
}

void HopfSystem::jacobian(const Vec& z, Mat& Gz) const {
  const int N = size();
  Gz.setZero(equations(), N);
  const Vec p = params_at(z);
  const Vec u = z.head(n_);
  const Vec v = z.segment(n_, n_);
  Mat A(n_, n_);
  sys_->jacobian(u, p, A);
  const Vec Av = A * v;
  // d/du (A²v) = (D_u A)[·] A v + A (D_u A)[·] v.
  const Mat DAv = jacobian_along(*sys_, u, p, Av);
  const Mat Dv = jacobian_along(*sys_, u, p, v);
  Gz.block(0, 0, n_, n_) = A;
  Gz.block(n_, 0, n_, n_) = DAv + A * Dv;
  Mat M = A * A;
  M.diagonal().array() += kappa(z);
  Gz.block(n_, n_, n_, n_) = M;
  Gz.block(n_, 2 * n_, n_, 1) = v;
  Gz.block(2 * n_, n_, 1, n_) = 2.0 * v.transpose();
  Gz.block(2 * n_ + 1, n_, 1, n_) = L_.transpose();
  for (std::size_t i = 0; i < free_.size(); ++i) {
    // params_at's scratch is shared: param_column recomputes it from z.
    Gz.col(2 * n_ + 1 + static_cast<int>(i)) = param_column(z, free_[i]);
  }
}

CVec HopfSystem::eigenvector(const Vec& z) const {
  const Vec p = params_at(z);
  Mat A(n_, n_);
  sys_->jacobian(z.head(n_), p, A);
  const Vec v = z.segment(n_, n_);
  const double omega = std::sqrt(std::max(kappa(z), 0.0));
  CVec q(n_);
  if (omega > 0.0) q = v.cast<Complex>() - Complex(0.0, 1.0 / omega) * (A * v).cast<Complex>();
  else q = v.cast<Complex>();
  return q / q.norm();
}

}  // namespace cont
