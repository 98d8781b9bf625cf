// The Heavy Goland Wing reduced-order aeroelastic model (hgw-model.md): an inextensional
// cantilever with out-of-plane bending v, in-plane bending w and torsion φ, 4th-order strain and
// kinetic energies, Ritz reduction on clamped-free bending and sine torsion modes, quasi-steady
// strip aerodynamics with cubic stall and drag, optional trim and ISA atmosphere.
//
//   models::hgw::HgwModel wing({.preset = "hgw", .aero = "relative_wind"});
//   Eigen::VectorXd p = wing.default_params(), x = Eigen::VectorXd::Zero(wing.dim()), f(wing.dim());
//   p[wing.param_index("V")] = 17.0;
//   wing.rhs(x, p, f);                                   // ẋ = f(x, p), x = [q; q̇]
//
// State x = [q; q̇], q = (q_v1..q_vNv, q_w1..q_wNw, q_phi1..q_phiNphi) in m, m, rad; the modal
// coordinate multiplies a mode whose tip value is ±2 (bending) or ±1 (torsion).
// Thread safety: NOT thread-safe (parameter cache and scratch are mutable members); use one
// instance per thread. Copies are independent.
#pragma once
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "models/common/taylor.hpp"
#include "models/hgw/aerodynamics.hpp"
#include "models/hgw/basis.hpp"
#include "models/hgw/dual.hpp"
#include "models/hgw/equations.hpp"

namespace models::hgw {

/// `[model.options]` (not continuable).
///
/// Default mode counts from the convergence study of hgw-model.md §b (tests/hgw/test_convergence.cpp):
/// in the paper's configurations (L = 100 ft and AR 40, β_η = 144 … 4, α0 = 0 and 2.8°, both
/// relative-wind variants, ζ = 0 and 0.003) adding one mode to any field from 4 + 4 + 4 moves the
/// Hopf speed by ≤ 6.6e-4 (relative) and never flips the sign of l1; from 3 + 3 + 3 it moves it by
/// up to 2.4e-3 at α0 = 2.8° (one more in-plane mode), and 2 + 2 + 2 flips the criticality there.
/// 24 quadrature points: doubling them changes the Hopf speed by < 1e-10 up to 10 modes per field.
struct Options {
  std::string preset = "hgw";  ///< "hgw" (L = 100 ft), "hgw20" (L = 20 ft), "goland"
  int modes_v = 4;             ///< out-of-plane bending modes (≥ 0)
  int modes_w = 4;             ///< in-plane bending modes (≥ 0)
  int modes_phi = 4;           ///< torsion modes (≥ 0); at least one mode in total
  int quadrature_points = 24;  ///< spanwise Gauss–Legendre points (> largest mode count)
  std::string aero = "quasi_steady_theodorsen";  ///< or "relative_wind", "qs0" (§c)
  bool trim = false;           ///< α0(V) = W_eff/(ρV²bC_Lα L) instead of alpha0_deg (§d)
  std::string atmosphere = "fixed";  ///< "fixed" (ρ = rho) or "isa" (ρ from altitude)
};

/// Norms of the modal-coordinate blocks of an eigenvector (its q part): how much of a mode is
/// out-of-plane (v), in-plane (w) and torsion (φ). Blocks in their own SI units (m, m, rad).
struct Participation {
  double v = 0, w = 0, phi = 0;                   ///< Euclidean norms |q_v|, |q_w|, |q_φ|
  double share_v = 0, share_w = 0, share_phi = 0; ///< squared norms over their sum (sum = 1)
};

/// In-vacuo linear modes: K Φ = M₀ Φ diag(ω²), Φᵀ M₀ Φ = I (mass-normalised), ascending ω.
struct LinearModes {
  Eigen::VectorXd omega;  ///< rad/s
  Eigen::MatrixXd shapes; ///< columns: modal-coordinate vectors
};

class HgwModel {
 public:
  /// Throws std::invalid_argument("model.options.<name>: <reason>") for bad options.
  explicit HgwModel(const Options& options);

  int dim() const { return 2 * nq_; }          ///< state dimension 2(Nv + Nw + Nphi)
  int n_q() const { return nq_; }              ///< number of modal coordinates
  int modes_v() const { return basis_.nv; }
  int modes_w() const { return basis_.nw; }
  int modes_phi() const { return basis_.nphi; }
  const Options& options() const { return options_; }
  AeroVariant aero_variant() const { return aero_; }
  const ModalBasis& basis() const { return basis_; }

  const std::vector<std::string>& param_names() const;   ///< V, beta_eta, L, alpha0_deg, ...
  const std::vector<std::string>& param_units() const;   ///< "m/s", "-", "m", "deg", ...
  /// Index of a parameter name in p, or −1.
  int param_index(std::string_view name) const;
  Eigen::VectorXd default_params() const;                ///< the preset's values
  /// "" if p is valid, else "<name>: <reason>" (e.g. "V: must be > 0").
  std::string check_params(const Eigen::Ref<const Eigen::VectorXd>& p) const;

  const std::vector<std::string>& state_names() const;   ///< q_v1.., q_w1.., q_phi1.., dq_v1..
  const std::vector<std::string>& state_units() const;   ///< "m", "rad", "m/s", "rad/s"
  const std::vector<std::string>& monitor_names() const; ///< v_mid, v_tip, w_tip, phi_tip_deg
  const std::vector<std::string>& monitor_units() const; ///< m, m, m, deg
  /// v(L/2), v(L), w(L) in m and φ(L) in deg.
  void monitors(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::VectorXd> out) const;

  /// ẋ = f(x, p) = [q̇; M(q)⁻¹(Q − h − ∂U/∂q − Cq̇)].
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
           Eigen::Ref<Eigen::VectorXd> f) const;
  /// J = ∂f/∂x (dim × dim), exact: forward-mode AD (Dual<12>, 12 columns per pass).
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::MatrixXd> J) const;
  /// D²_x f(x)[a, b], exact: Taylor<2> along a ± b, B(a,b) = (D²f[a+b] − D²f[a−b])/4.
  void second_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out) const;
  /// D³_x f(x)[a, b, c], exact: Taylor<3>, C = (1/24) Σ_{s,t=±1} s t D³f[a + s b + t c].
  void third_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& p,
                        const Eigen::Ref<const Eigen::VectorXd>& a,
                        const Eigen::Ref<const Eigen::VectorXd>& b,
                        const Eigen::Ref<const Eigen::VectorXd>& c, Eigen::Ref<Eigen::VectorXd> out) const;

  // ---- Linear analysis and diagnostics -------------------------------------------------------
  /// Structural (in-vacuo) mass M₀ = M(0) without air, n_q × n_q (kg, kg·m, kg·m² per coordinate).
  Eigen::MatrixXd structural_mass(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Aerodynamic added mass of the variant (zero unless quasi_steady_theodorsen).
  Eigen::MatrixXd added_mass(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Full M(q) at the state x (structure + added mass + nonlinear inertia).
  Eigen::MatrixXd mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Linear stiffness K = ∂²U/∂q² at q = 0.
  Eigen::MatrixXd stiffness(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Modal damping C = M₀ Φ diag(2ζω_k) Φᵀ M₀ over all in-vacuo modes (hgw-model.md §b).
  Eigen::MatrixXd damping_matrix(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Coupled in-vacuo modes of (M₀, K).
  LinearModes in_vacuo_modes(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Field participation of a (state-space or modal) eigenvector: uses its first n_q entries.
  Participation participation(const Eigen::Ref<const Eigen::VectorXcd>& eigenvector) const;
  /// Structural kinetic energy T (J) from its definition (§a), without aerodynamic added mass.
  double kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Strain energy U (J), §a.
  double strain_energy(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Air density used (kg/m³): p[rho], or ISA at p[altitude].
  double density(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Root angle of attack used (rad): alpha0_deg, or the trim value.
  double alpha0_rad(const Eigen::Ref<const Eigen::VectorXd>& p) const;

 private:
  static constexpr int kDualWidth = 12;
  using DualJ = Dual<kDualWidth>;

  const ParamCache& cache(const Eigen::Ref<const Eigen::VectorXd>& p) const;
  template <class S>
  Workspace<S>& workspace() const;
  template <int N>
  void taylor_direction(const Eigen::Ref<const Eigen::VectorXd>& x, const ParamCache& pc,
                        const Eigen::VectorXd& d, Eigen::VectorXd& coeff) const;
  void fill_structural_mass(const Resolved& R, Eigen::MatrixXd& M) const;
  void fill_added_mass(const Resolved& R, Eigen::MatrixXd& M) const;
  LinearModes modes_of(const Resolved& R) const;

  Options options_;
  AeroVariant aero_ = AeroVariant::quasi_steady_theodorsen;
  ModalBasis basis_;
  int nq_ = 0;
  std::vector<std::string> state_names_, state_units_;

  mutable ParamCache cache_;
  mutable bool cache_valid_ = false;
  /// Second-level cache: structural mass and damping, keyed on the structural parameters only.
  mutable Eigen::VectorXd structure_key_;
  mutable Eigen::MatrixXd structure_mass_;
  mutable bool structure_valid_ = false;
  mutable std::tuple<Workspace<double>, Workspace<DualJ>, Workspace<Taylor<2>>, Workspace<Taylor<3>>>
      workspaces_;
  mutable std::vector<DualJ> dual_x_, dual_out_;
};

}  // namespace models::hgw
