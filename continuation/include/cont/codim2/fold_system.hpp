// Standard augmented defining system of folds (limit points) of equilibria:
//   f(u, p) = 0,   A v = 0,   ⟨v, v_ref⟩ = 1,
// A = ∂f/∂u, v_ref the null vector of the last accepted point (so the normalisation never
// degenerates as the null vector turns). Unknowns z = (u [n], v [n], p_free [m]); 2n + 1
// equations: m = 2 defines a fold curve.
#pragma once
#include <memory>
#include <vector>

#include "cont/system.hpp"

namespace cont {

class FoldSystem {
 public:
  FoldSystem(std::shared_ptr<const System> sys, Vec params, std::vector<int> free);

  int n() const { return n_; }
  int size() const { return 2 * n_ + static_cast<int>(free_.size()); }
  int equations() const { return 2 * n_ + 1; }
  const System& system() const { return *sys_; }
  const std::vector<int>& free() const { return free_; }
  const Vec& params_at(const Vec& z) const;

  /// z from a fold point and its null vector (normalised here); sets v_ref.
  Vec make_unknowns(const Vec& u, const Vec& p_free, const Vec& v);
  void residual(const Vec& z, Vec& G) const;
  void jacobian(const Vec& z, Mat& Gz) const;
  void set_reference(const Vec& z);

  Vec state(const Vec& z) const { return z.head(n_); }
  Vec vector(const Vec& z) const { return z.segment(n_, n_); }
  double free_value(const Vec& z, int i) const { return z[2 * n_ + i]; }

 private:
  std::shared_ptr<const System> sys_;
  Vec params_;
  std::vector<int> free_;
  int n_;
  Vec v_ref_;
  mutable Vec scratch_;
};

}  // namespace cont
