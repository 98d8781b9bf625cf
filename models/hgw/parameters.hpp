// The HGW model's continuable parameters: names, units, preset values, validation, and the
// derived quantities (D_η, e, a, C_L3, ρ, α0 in rad) every evaluation needs.
// Names and units as hgw-model.md, "Parameters and options"; SI throughout.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace models::hgw {

/// Index of each parameter in the parameter vector p (the order of param_names()).
enum Param : int {
  kV, kBetaEta, kL, kAlpha0Deg, kRho, kAltitude, kB, kM, kDZeta, kDXi, kIXi, kIEta, kIZeta,
  kXEa, kXCg, kCLa, kAlphaSDeg, kCD0, kCD2, kZeta, kWEff, kNumParams
};

/// "V", "beta_eta", "L", "alpha0_deg", "rho", "altitude", "b", "m", "D_zeta", "D_xi", "I_xi",
/// "I_eta", "I_zeta", "x_ea", "x_cg", "CLa", "alpha_s_deg", "CD0", "CD2", "zeta", "W_eff".
const std::vector<std::string>& parameter_names();
/// ASCII units: "m/s", "-", "m", "deg", "kg/m^3", "m", "m", "kg/m", "N*m^2", ...
const std::vector<std::string>& parameter_units();

/// Preset values: "hgw" ([C07] Table 1, L = 100 ft), "hgw20" (L = 20 ft), "goland" (Goland 1945,
/// hgw-model.md §e). Throws std::invalid_argument("model.options.preset: ...") for others.
Eigen::VectorXd preset_parameters(const std::string& preset);

/// Everything an evaluation needs, derived from p once (SI, angles in rad).
struct Resolved {
  double V, L, b, m, rho;
  double D_zeta, D_eta, D_xi;  ///< N·m²; D_η = β_η D_ζ
  double I_xi, I_eta, I_zeta;  ///< kg·m
  double a;                    ///< x_ea/b − 1 (Theodorsen's elastic-axis parameter)
  double e;                    ///< x_cg − x_ea, CG aft of the EA (m)
  double CLa, CL3;             ///< C_L(α) = CLa α − CL3 α³, CL3 = CLa/(3 α_s²)
  double CD0, CD2;
  double alpha0;               ///< root angle of attack (rad), from alpha0_deg or from trim
  double zeta;
};

/// "" if p is admissible, else "<name>: <reason>" for the first offending parameter.
std::string check_parameters(const Eigen::Ref<const Eigen::VectorXd>& p, bool trim, bool isa);

/// Derived quantities. ρ = isa_density(altitude) when isa, else p[rho]; with trim,
/// α0 = W_eff/(ρ V² b CLa L) (hgw-model.md §d) replaces alpha0_deg.
Resolved resolve(const Eigen::Ref<const Eigen::VectorXd>& p, bool trim, bool isa);

}  // namespace models::hgw
