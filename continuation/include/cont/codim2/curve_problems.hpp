// Fold and Hopf curves as CurveProblems: the defining systems plus their stability and
// codimension-2 test functions.
//   Hopf curve: BT (κ = 0; the curve ends), GH (l1 = 0), ZH (a real eigenvalue crosses 0),
//               HH (another complex pair crosses the imaginary axis).
//   Fold curve: BT (⟨w, v⟩ = 0, w the left null vector), CP (⟨w, B(v, v)⟩ = 0),
//               ZH (a complex pair crosses the imaginary axis).
#pragma once
#include "cont/codim2/curve_problem.hpp"
#include "cont/codim2/fold_system.hpp"
#include "cont/codim2/hopf_system.hpp"

namespace cont {

/// Numerical-zero thresholds of the spectral counts (relative to max(1, max|λ|)).
struct SpectrumTolerances {
  double real = 1e-9;   ///< |Re λ| below this is on the axis
  double imag = 1e-7;   ///< |Im λ| below this is a real eigenvalue
};

class HopfCurveProblem final : public CurveProblem {
 public:
  /// params: all parameters; pa, pb: the two free ones. Start from make_start().
  HopfCurveProblem(std::shared_ptr<const System> sys, const Vec& params, int pa, int pb,
                   bool with_l1 = true, SpectrumTolerances tol = {});
  /// z of a Hopf point at (u, p) with frequency ω and eigenvector q.
  Vec make_start(const Vec& u, double pa_value, double pb_value, double omega, const CVec& q);
  /// Newton on the curve at fixed p_b (the start of a curve from a one-parameter HB).
  bool correct_at_fixed_pb(Vec& z, double tol, int max_iterations) const;

  int size() const override { return hs_.size(); }
  void residual(const Vec& z, Vec& G) const override { hs_.residual(z, G); }
  void jacobian(const Vec& z, Mat& Gz) const override { hs_.jacobian(z, Gz); }
  void accept(const Vec& z) override { hs_.set_reference(z); }
  std::pair<double, double> parameters(const Vec& z) const override;
  Vec state(const Vec& z) const override { return hs_.state(z); }
  CurvePointData evaluate(const Vec& z) const override;
  PointType curve_type() const override { return PointType::HB; }
  const HopfSystem& system() const { return hs_; }

 private:
  HopfSystem hs_;
  bool with_l1_;
  SpectrumTolerances tol_;
};

class FoldCurveProblem final : public CurveProblem {
 public:
  FoldCurveProblem(std::shared_ptr<const System> sys, const Vec& params, int pa, int pb,
                   SpectrumTolerances tol = {});
  /// z of a fold at (u, p) with null vector v of ∂f/∂u.
  Vec make_start(const Vec& u, double pa_value, double pb_value, const Vec& v);
  bool correct_at_fixed_pb(Vec& z, double tol, int max_iterations) const;

  int size() const override { return fs_.size(); }
  void residual(const Vec& z, Vec& G) const override { fs_.residual(z, G); }
  void jacobian(const Vec& z, Mat& Gz) const override { fs_.jacobian(z, Gz); }
  void accept(const Vec& z) override;
  std::pair<double, double> parameters(const Vec& z) const override;
  Vec state(const Vec& z) const override { return fs_.state(z); }
  CurvePointData evaluate(const Vec& z) const override;
  PointType curve_type() const override { return PointType::LP; }
  const FoldSystem& system() const { return fs_; }

 private:
  /// Left null vector of ∂f/∂u, |w| = 1, oriented like the last accepted point's.
  Vec left_null_vector(const Vec& z) const;

  FoldSystem fs_;
  SpectrumTolerances tol_;
  Vec w_ref_;
};

}  // namespace cont
