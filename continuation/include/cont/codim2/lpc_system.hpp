// Minimally augmented defining system of folds of cycles (LPC) in two parameters, on the
// collocation discretisation of continuation/po:
//   R(Z) = [collocation; periodicity; phase] = 0,   g(Z) = 0,
// Z = (vec U, T, p_a, p_b). g is the last component of the solution of the bordered system
//   [A b; cᵀ 0] [v; g] = [0; 1],   A = ∂R/∂(U, T),
// singular exactly where the cycle has a double multiplier +1 with ∂R/∂p_a outside A's range (a
// fold of cycles). b and c are the left and right null vectors of the last accepted point
// (MatCont's LPC continuation). The gradient uses g_Z = −wᵀ(∂A/∂Z)v, w from the transposed
// bordered system; wᵀ(∂A/∂Z)v is the gradient of wᵀ D R(Z)[v], taken by a central difference
// of ∂R/∂Z along v (two more Jacobian assemblies, no second derivatives of the model).
// The sparse matrices are factorised by SparseLU (COLAMD); patterns are analysed once.
#pragma once
#include <Eigen/SparseCore>
#include <memory>

#include "cont/po/collocation.hpp"
#include "cont/system.hpp"

namespace cont {

class LpcSystem {
 public:
  using SpMat = Eigen::SparseMatrix<double>;

  /// `shape`: an orbit fixing the mesh and NCOL (the LPC the curve starts from).
  LpcSystem(std::shared_ptr<const System> sys, Vec params, int pa, int pb, const po::Orbit& shape);
  ~LpcSystem();

  int n() const { return n_; }
  int size() const { return n_ * nodes_ + 3; }
  /// Rows of R: collocation + periodicity + phase.
  int r_rows() const { return n_ * nodes_ + 1; }

  Vec unknowns(const po::Orbit& o, double pb) const;
  /// The orbit part of Z (p = p_a).
  po::Orbit orbit(const Vec& Z) const;
  double pa(const Vec& Z) const { return Z[n_ * nodes_ + 1]; }
  double pb(const Vec& Z) const { return Z[n_ * nodes_ + 2]; }
  const po::CollocationScheme& scheme() const { return scheme_; }

  /// R(Z) and ∂R/∂Z ((r_rows) × size()), with the phase against `reference`.
  void residual_jacobian(const Vec& Z, const po::Orbit& reference, Vec* R, SpMat* JR) const;

  struct Test {
    double g = 0.0;
    Vec grad;  ///< ∂g/∂Z
    Vec v, w;  ///< right and left null vectors (approximate away from the curve)
    bool ok = false;
  };
  /// g, its gradient and the null vectors at Z. With gradient = false only g, v, w. `JR_at_Z`, when
  /// given, is ∂R/∂Z at Z already assembled (by the caller's Newton step): it is reused, and the
  /// gradient is then a one-sided difference, so one model Jacobian sweep is added instead of three.
  Test test(const Vec& Z, const po::Orbit& reference, bool gradient = true, const SpMat* JR_at_Z = nullptr) const;
  /// Bordering vectors from the null vectors of an accepted point.
  void set_borders(const Vec& v, const Vec& w);
  /// First borders at a start point: two rounds of the bordered solve from generic vectors.
  void init_borders(const Vec& Z, const po::Orbit& reference);

  /// Weighted inner product of two Z-shaped vectors: ∫ u·v dt + T·T' + p_a·p_a' + p_b·p_b'.
  double dot(const Vec& a, const Vec& b) const;
  /// The integral weights of `t`'s U part (for an arclength row).
  Vec dot_row(const Vec& t) const;

 private:
  struct Cache;
  std::shared_ptr<const System> sys_;
  Vec params_;
  int pa_, pb_, n_, nodes_;
  po::Orbit shape_;
  po::CollocationScheme scheme_;
  Vec b_, c_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace cont
