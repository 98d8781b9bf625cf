// Standard augmented defining system of Hopf points (Kuznetsov, "Elements of Applied
// Bifurcation Theory", §10.2.2, eq. (10.41)):
//   f(u, p) = 0,   (A² + κ I) v = 0,   ⟨v, v⟩ = 1,   ⟨v, L⟩ = 0,
// A = ∂f/∂u, κ = ω². The real 2-D kernel of A² + κI is the critical eigenspace; ⟨v, L⟩ = 0 picks
// one direction in it, with L = Av − ⟨Av, v⟩v refreshed from the last accepted point so the
// condition never degenerates as the eigenspace turns. κ passes through 0 at a Bogdanov–Takens
// point, where the complex form (A q = iωq) becomes singular.
// Unknowns z = (u [n], v [n], κ, p_free [m]); 2n + 2 equations. With m = 1 the system is square
// (a Hopf point), with m = 2 it defines a Hopf curve.
#pragma once
#include <memory>
#include <vector>

#include "cont/system.hpp"

namespace cont {

class HopfSystem {
 public:
  HopfSystem(std::shared_ptr<const System> sys, Vec params, std::vector<int> free);

  int n() const { return n_; }
  int size() const { return 2 * n_ + 1 + static_cast<int>(free_.size()); }
  int equations() const { return 2 * n_ + 2; }
  const System& system() const { return *sys_; }
  const std::vector<int>& free() const { return free_; }
  /// All parameters with the free ones taken from z.
  const Vec& params_at(const Vec& z) const;
  /// Changes a fixed parameter (design studies); the free ones always come from z.
  void set_param(int k, double value) { params_[k] = value; }

  /// z from a Hopf point: state, parameter values of the free parameters, ω, eigenvector q
  /// (A q = iωq); sets L from it.
  Vec make_unknowns(const Vec& u, const Vec& p_free, double omega, const CVec& q);
  void residual(const Vec& z, Vec& G) const;
  /// ∂G/∂z ((2n+2) × size()).
  void jacobian(const Vec& z, Mat& Gz) const;
  /// ∂G/∂p_k for any parameter k (free or fixed).
  Vec param_column(const Vec& z, int k) const;
  /// Refreshes L from the point z.
  void set_reference(const Vec& z);

  Vec state(const Vec& z) const { return z.head(n_); }
  Vec vector(const Vec& z) const { return z.segment(n_, n_); }
  double kappa(const Vec& z) const { return z[2 * n_]; }
  double free_value(const Vec& z, int i) const { return z[2 * n_ + 1 + i]; }
  /// The complex critical eigenvector q = v − iAv/ω (A q = iωq) of a point with κ > 0.
  CVec eigenvector(const Vec& z) const;

 private:
  std::shared_ptr<const System> sys_;
  Vec params_;
  std::vector<int> free_;
  int n_;
  Vec L_;
  mutable Vec scratch_;
};

}  // namespace cont
