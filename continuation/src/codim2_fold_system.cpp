#include "cont/codim2/fold_system.hpp"

#include <stdexcept>

#include "cont/codim2/jacobian_derivatives.hpp"

namespace cont {

FoldSystem::FoldSystem(std::shared_ptr<const System> sys, Vec params, std::vector<int> free)
    : sys_(std::move(sys)), params_(std::move(params)), free_(std::move(free)) {
  if (!sys_) throw std::invalid_argument("FoldSystem: no system");
  if (params_.size() != sys_->n_params())
    throw std::invalid_argument("FoldSystem: parameter vector has the wrong size");
  if (free_.empty() || free_.size() > 2)
    throw std::invalid_argument("FoldSystem: one or two free parameters");
  for (int k : free_)
    if (k < 0 || k >= params_.size()) throw std::invalid_argument("FoldSystem: bad parameter index");
  n_ = sys_->dim();
  v_ref_ = Vec::Zero(n_);
  scratch_ = params_;
}

const Vec& FoldSystem::params_at(const Vec& z) const {
  scratch_ = params_;
  for (std::size_t i = 0; i < free_.size(); ++i) scratch_[free_[i]] = free_value(z, static_cast<int>(i));
  return scratch_;
}

Vec FoldSystem::make_unknowns(const Vec& u, const Vec& p_free, const Vec& v) {
  if (p_free.size() != static_cast<int>(free_.size()))
    throw std::invalid_argument("FoldSystem: wrong number of free parameter values");
  Vec z(size());
  z.head(n_) = u;
  z.segment(n_, n_) = v.normalized();
  z.tail(free_.size()) = p_free;
  set_reference(z);
  return z;
}

void FoldSystem::set_reference(const Vec& z) {
  const Vec v = z.segment(n_, n_);
  v_ref_ = v / v.squaredNorm();  // ⟨v, v_ref⟩ = 1 holds at the reference point itself
}

void FoldSystem::residual(const Vec& z, Vec& G) const {
  G.resize(equations());
  const Vec& p = params_at(z);
  const auto u = z.head(n_);
  const Vec v = z.segment(n_, n_);
  Vec f(n_);
  sys_->rhs(u, p, f);
  Mat A(n_, n_);
  sys_->jacobian(u, p, A);
  G.head(n_) = f;
  G.segment(n_, n_) = A * v;
  G[2 * n_] = v.dot(v_ref_) - 1.0;
}

void FoldSystem::jacobian(const Vec& z, Mat& Gz) const {
  Gz.setZero(equations(), size());
  const Vec p = params_at(z);
  const Vec u = z.head(n_);
  const Vec v = z.segment(n_, n_);
  Mat A(n_, n_);
  sys_->jacobian(u, p, A);
  Gz.block(0, 0, n_, n_) = A;
  Gz.block(n_, 0, n_, n_) = jacobian_along(*sys_, u, p, v);
  Gz.block(n_, n_, n_, n_) = A;
  Gz.block(2 * n_, n_, 1, n_) = v_ref_.transpose();
  Vec df(n_);
  for (std::size_t i = 0; i < free_.size(); ++i) {
    const int c = 2 * n_ + static_cast<int>(i);
    sys_->param_derivative(u, p, free_[i], df);
    Gz.block(0, c, n_, 1) = df;
    Gz.block(n_, c, n_, 1) = jacobian_param_derivative(*sys_, u, p, free_[i]) * v;
  }
}

}  // namespace cont
